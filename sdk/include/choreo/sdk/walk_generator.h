// Procedural walks with exact foot plants by construction (digest 003 §8): the 20-joint biped of
// the digest, footprints first, quintic swings, the pelvis as specified, analytic two-bone legs,
// arm swing and chest counter-rotation. The path warper's tests and the plant detector's tests
// use these clips; the generator exports its ground-truth plant intervals as annotations.
//
// Every number of the digest is stated in its Y-up skeleton frame (facing +Z, +X = left). The
// generator works in that frame and writes the BVH channel values directly (metres, radians), so
// its model is exactly what BvhToCharacter builds from the BVH it writes: the root's frame is
// turned by Rx(+90°) into the Z-up world (docs/conventions.md), file (x, y, z) → world (x, −z, y),
// and the walker faces world −Y with +X to its left; heights are world z.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "choreo/sdk/bvh.h"
#include "choreo/sdk/export.h"
#include "choreo/sdk/motion.h"
#include "choreo/sdk/status.h"

namespace choreo::sdk {

/// The walks of digest 003 §8.6.
enum class WalkVariant : int {
  kForward,    ///< straight ahead (+Z of the skeleton frame), 6 s
  kSidestep,   ///< facing +Z, travelling +X (left): step out 0.35 m, close; cycle 1.2 s, 8.4 s
  kBackward,   ///< facing +Z, travelling −Z: step 0.45 m, cycle 1.1 s, 6.6 s
  kStopAndGo,  ///< walk 2 s, stand 1 s in double support, walk 2 s
  kWeave,      ///< the centreline zig-zags ±0.3 m with a period of 2 strides, 6 s; steps of
               ///< 0.55 m, as 0.6 m would overreach the legs in the turns
  kCircle,     ///< footprints on circles of radius R ± 0.09 m (R = 3 m, turning left), one lap
  kCyclic,     ///< exactly 2 strides: the last pose is the first moved by the root's advance
};

/// "forward", "sidestep", "backward", "stop_and_go", "weave", "circle", "cyclic".
CHOREO_SDK_API std::string_view WalkVariantName(WalkVariant variant);
/// Every variant, in the order of the enum.
CHOREO_SDK_API std::vector<WalkVariant> WalkVariants();
/// The variant called `name` (the names above), or an error that lists them.
CHOREO_SDK_API Result<WalkVariant> ParseWalkVariant(std::string_view name);

/// How a walk is generated. A value of 0 takes the variant's default (digest 003 §8).
struct WalkOptions {
  double fps = 30.0;         ///< frames per second (the digest's clips are 30 Hz; 120 Hz works too)
  double duration = 0.0;     ///< s; 0 = the variant's default; the cyclic clip is always 2 strides
  double step_length = 0.0;  ///< m: a step (half a stride; forward 0.6, backward 0.45); sidestep:
                             ///< how far each foot moves per cycle (0.35)
  double cycle = 0.0;        ///< s, one stride (1.0; backward 1.1; sidestep 1.2)
  double duty = 0.6;         ///< stance fraction of a cycle, in (0.5, 1): (duty − 0.5)·cycle of
                             ///< double support at each transition
  double radius = 3.0;       ///< m, circle walk: the centreline's radius
  bool heel_rise = false;    ///< the heel lifts (the foot pivots about the toe joint) in the last
                             ///< 30% of each stance; the toe stays planted
  double noise = 0.0;        ///< m, standard deviation of Gaussian noise added to the root's
                             ///< position after the legs are solved (the digest's 1 mm = 0.001),
                             ///< so the planted feet move with it
  uint64_t seed = 1;         ///< the noise's seed (std::mt19937_64)
  bool quaternions = true;   ///< ball joints and a free root (as ReadMotion gives by default);
                             ///< false keeps the BVH's euler3 joints and free_euler root
};

/// One footprint: a foot's pose while it is planted.
struct Footprint {
  int side = 0;       ///< 0 = left, 1 = right
  int first = 0;      ///< first frame of the stance (inclusive; clipped to the clip)
  int last = 0;       ///< last frame of the stance (inclusive; clipped to the clip)
  int heel_last = 0;  ///< last frame the heel is planted (= last without heel rise)
  Eigen::Vector3d heel = Eigen::Vector3d::Zero();  ///< world position of the virtual heel, m
  Eigen::Vector3d toe = Eigen::Vector3d::Zero();   ///< world position of the toe joint, m
  double yaw = 0.0;  ///< rad, the foot's heading about world +Z (0 = facing world −Y)
};

/// A generated walk: the motion (with the ground-truth plants as annotations), its footprints and
/// what the digest's asserts measured.
struct Walk {
  /// The walk on WalkSkeleton() (converted to quaternion joints unless told not to). Annotations:
  /// per foot point, kind "plant", note "ground truth", effector "heel_l", "toe_l", "heel_r" or
  /// "toe_r" (the heel: WalkHeelOffset() in the foot body; the toe: the toe joint, which its End
  /// Site tip stays beside).
  Motion motion;
  std::vector<Footprint> footprints;  ///< in the order the feet land
  double max_reach = 0.0;  ///< m, the largest hip-to-ankle distance of any frame (≤ 0.99·0.90)
  double max_footprint_error = 0.0;  ///< m, FK of every planted frame against its footprint
};

/// The skeleton of digest 003 §8 as a BVH hierarchy in metres (no frames): ROOT Hips (six
/// channels), Spine, Chest, Neck, Head, and per side (Left…, Right…) UpLeg, Leg, Foot, ToeBase, and
/// Shoulder, Arm, ForeArm, Hand from the Chest: 21 joints, the root and 20 below it. Rotation
/// channels are Zrotation Xrotation Yrotation. End Sites: the toes' (0, 0, 0.06) of the digest,
/// and, which the digest leaves open, the head's top (0, 0.15, 0) and the hands' (±0.08, 0, 0).
/// Neutral pose: a T-pose with straight legs, the ankles 0.07 m and the Hips 1.03 m up.
CHOREO_SDK_API BvhFile WalkSkeletonBvh();
/// The character BvhToCharacter builds from WalkSkeletonBvh() at scale 1 (Y-up): euler3 joints
/// and a free_euler root, masses from the BVH bone capsules.
CHOREO_SDK_API CharacterModel WalkSkeleton();
/// The virtual heel in the Foot body's frame: ankle + (0, −0.07, −0.05) m (digest 003 §8), at
/// ground level when the foot is flat.
CHOREO_SDK_API Eigen::Vector3d WalkHeelOffset();

/// Generates a walk. Errors name the option, its value and what is allowed (fps ≤ 0, duty
/// outside (0.5, 1), a cyclic clip whose 2 strides are not a whole number of frames), or, should
/// the options ask for a leg longer than the digest allows, the frame and the reach.
CHOREO_SDK_API Result<Walk> GenerateWalk(WalkVariant variant, const WalkOptions& options = {});

}  // namespace choreo::sdk
