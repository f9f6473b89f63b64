// BVH motion files: an exact reader and writer, and conversions between a BVH skeleton and a
// Motion whose model has Euler joints, and between Euler and quaternion joints.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "choreo/sdk/character.h"
#include "choreo/sdk/export.h"
#include "choreo/sdk/motion.h"
#include "choreo/sdk/status.h"

namespace choreo::sdk {

class Host;

/// One BVH channel.
enum class BvhChannel : int { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

/// A ROOT, JOINT or End Site of the hierarchy, in file order (parents first).
struct BvhJoint {
  std::string name;  ///< End Sites are named "<parent>_end" (they have no name in the file)
  int parent = -1;
  bool end_site = false;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< in the file's units
  std::vector<BvhChannel> channels;                  ///< in file order; empty for End Sites
};

/// A BVH file as read: the hierarchy and the channel values exactly as written.
struct CHOREO_SDK_API BvhFile {
  std::vector<BvhJoint> joints;
  double frame_time = 1.0 / 30.0;  ///< s
  std::vector<double> values;      ///< frame_count × channel_count, row-major, degrees / file units
  size_t channel_count() const;
  size_t frame_count() const;
};

/// Parses BVH text. Errors name `source_name`, the line, what was expected and what was found (a
/// truncated file, a channel count that disagrees with the hierarchy, a bad number).
CHOREO_SDK_API Result<BvhFile> ParseBvh(std::string_view text, std::string_view source_name);
/// Reads a BVH file (ParseBvh on its contents; a missing file is an error naming it).
CHOREO_SDK_API Result<BvhFile> ReadBvh(const std::string& path);
/// Writes BVH text. Every number is written with the fewest digits that read back to the same
/// double, so ParseBvh(WriteBvhText(f)) reproduces every channel value exactly.
CHOREO_SDK_API std::string WriteBvhText(const BvhFile& file);
CHOREO_SDK_API Status WriteBvh(const BvhFile& file, const std::string& path);

/// How a BVH skeleton becomes a character.
struct BvhImportOptions {
  double scale = 0.01;      ///< file units to metres (BVH files are usually in centimetres)
  bool y_up = true;         ///< the file is Y-up; the root frame is turned so that +Y maps to +Z
  double density = 1000.0;  ///< kg/m³ of the capsules that give each bone its mass
  double radius_ratio = 0.12;  ///< capsule radius as a fraction of the bone length (≥ 0.02 m)
};

/// The ROOT (three position and three rotation channels) becomes a free_euler joint; a JOINT with
/// three rotation channels an euler3 joint in its channel order, with one a revolute joint, with
/// none a fixed joint. Other channel sets (positions below the root, two rotations) are refused
/// with a message naming the joint and its channels. Bodies and joints take the BVH joint names;
/// each body's frame sits at its joint, offset = OFFSET × scale. With y_up the root's orientation
/// (and OFFSET) is turned by Rx(90°), so every coordinate is the file's number (scaled, degrees →
/// radians); the root's translation coordinates are x, y, z whatever the file's channel order.
/// Each body's mass comes from solid capsules along its bones (to its children and End Sites;
/// radius max(0.02 m, radius_ratio × length)), or a 0.02 m sphere when it has no bone of any
/// length; the capsules are also its shapes. Contact points sit at every End Site tip and at the
/// origin of each body that has an End Site. The model is validated. The result is the file's
/// motion (radians, metres) on that character.
CHOREO_SDK_API Result<Motion> BvhToCharacter(const BvhFile& file,
                                             const BvhImportOptions& options = {});
/// The inverse: a character with only fixed, revolute (axis exactly x, y or z), euler3 and
/// free_euler joints (axes exactly x, y or z), and its motion, as a BVH file (degrees, file units =
/// metres / options.scale, frame time 1 / fps). Every body without children gets an End Site at
/// its farthest contact point (else the farthest end of its shapes, else its origin). An euler3
/// joint whose body orientation is not the identity (the Y-up turn for a root) has its rotation
/// folded into the angles; a fixed, revolute or free_euler one is refused, as are other joints.
CHOREO_SDK_API Result<BvhFile> CharacterToBvh(const Motion& motion,
                                              const BvhImportOptions& options = {});

/// Any character's motion as BVH: ball joints, and hinges that are not about +x, +y or +z of an
/// unrotated frame, become three-channel joints with the same rotation, in the order the ball
/// joint's `axes` name when they are x, y, z in some order (a BVH joint read with
/// ToQuaternionJoints keeps its channel order) and Z, X, Y otherwise; a free root becomes the BVH
/// root (turned for a Y-up file). Prismatic joints are refused.
CHOREO_SDK_API Result<BvhFile> MotionToBvh(const Motion& motion,
                                           const BvhImportOptions& options = {});

/// Replaces every euler3 joint by a ball joint and every free_euler by a free joint, converting
/// the motion frame by frame: ball q = the quaternion of the Euler rotation alone (the body keeps
/// its orientation); free q = (offset + orientation·t, orientation·R(euler)), the body keeping its
/// offset and orientation as the neutral pose. Forward kinematics is unchanged; each joint's
/// quaternions stay on one hemisphere from frame to frame. Limits of converted joints are dropped.
/// The joints keep their `axes`, so MotionToBvh writes the channels in the same order. The result
/// has a model of its own; annotations and source are kept.
CHOREO_SDK_API Motion ToQuaternionJoints(const Motion& motion);
/// The inverse of ToQuaternionJoints: `euler_model` says which joints were Euler and in which
/// order; the first frame's angles are the principal solution (QuaternionToEulerPrincipal), each
/// later frame's the solution nearest the previous frame's, so continuous motions stay continuous.
CHOREO_SDK_API Motion ToEulerJoints(const Motion& motion,
                                    std::shared_ptr<const CharacterModel> euler_model);

/// Euler angles (axes applied intrinsically in order) ↔ quaternion (w, x, y, z).
CHOREO_SDK_API Eigen::Quaterniond EulerToQuaternion(const std::array<Eigen::Vector3d, 3>& axes,
                                                    const Eigen::Vector3d& angles);
/// The angles nearest `hint` that give `q`, for orthonormal axes (a permutation of x, y, z, signs
/// allowed): of the two solution branches (q1 and π − q1), each angle wrapped by 2π nearest the
/// hint's, the one at the smaller Euclidean distance. At gimbal lock (|q1| = π/2) q0 is the
/// hint's. Axes that are not orthonormal (ZXZ and other proper Euler orders) give NaN.
CHOREO_SDK_API Eigen::Vector3d QuaternionToEuler(const std::array<Eigen::Vector3d, 3>& axes,
                                                 const Eigen::Quaterniond& q,
                                                 const Eigen::Vector3d& hint);
/// The principal angles that give `q`: |q1| ≤ π/2 and q0, q2 in [−π, π] (q0 = 0 at gimbal lock).
/// Not orthonormal axes give NaN.
CHOREO_SDK_API Eigen::Vector3d QuaternionToEulerPrincipal(const std::array<Eigen::Vector3d, 3>& axes,
                                                          const Eigen::Quaterniond& q);

/// Loads the character a `model=` parameter names: a built-in name, a .bvh file (its first
/// frame's pose is not applied; the motion is dropped) or an MJCF .xml file (through
/// host.ImportCharacter). Errors name the parameter's value and what is allowed.
CHOREO_SDK_API Result<CharacterModel> LoadCharacter(Host& host, std::string_view model);

}  // namespace choreo::sdk
