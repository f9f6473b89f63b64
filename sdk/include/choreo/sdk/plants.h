// Foot-plant detection (digest 003 §4.3) and ground/flight stages (digest 001 §3.3).
//
// A point is planted on a frame when it is less than `height` above the ground and slower than
// `speed`; runs of planted frames are closed over gaps of up to `hysteresis` frames, and runs
// shorter than `min_duration` are dropped. An effector (a foot) merges its points' plants (heel and
// toe) into one interval list. Frames with any planted effector are ground, the others flight.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "choreo/sdk/character.h"
#include "choreo/sdk/export.h"
#include "choreo/sdk/motion.h"
#include "choreo/sdk/status.h"

namespace choreo::sdk {

/// An interval of frames, both ends inclusive: (first, last).
using PlantInterval = std::pair<int, int>;

/// A point fixed in a body whose contact with the ground is tracked.
struct PlantPoint {
  std::string name;  ///< "heel_l", "toe_l", "LeftToe_end", a body's name, "contact3"
  int body = -1;     ///< index into the model's bodies
  Eigen::Vector3d local = Eigen::Vector3d::Zero();  ///< in the body's frame, m
};

/// One or more points whose plants merge into the effector's plants (a foot: heel and toe).
struct PlantEffector {
  std::string name;  ///< the key of the result: the foot's body ("LeftFoot") or the point's name
  std::vector<PlantPoint> points;
};

/// The detector's thresholds: digest 003 §4.3 by default.
struct PlantOptions {
  double height = 0.04;  ///< m: a point is low when less than this above the ground
  double speed = 0.2;    ///< m/s: and slow when its speed is below this
  /// s: the speed at frame i is the distance between frames i ± h over their time apart, with
  /// h = max(1, round(speed_window·fps / 2)) (one-sided within h of the ends): ±1 frame at
  /// 30 Hz, as the digest's 0.67 cm per frame reads, and ±4 at 120 Hz, so a capture's jitter and
  /// a foot's slow approach count the same at any rate.
  double speed_window = 1.0 / 15.0;
  double min_duration = 0.1;   ///< s: a plant lasts at least this (its frame count / fps)
  int hysteresis = 1;          ///< frames: gaps of up to this many frames inside a plant are closed
  double ground_height = 0.0;  ///< m: world z of the ground
};

/// What the detector found.
struct Plants {
  /// Merged plants per effector, keyed by the effector's name, in frame order.
  std::map<std::string, std::vector<PlantInterval>> effectors;
  /// The plants of every point on its own, keyed by the point's name.
  std::map<std::string, std::vector<PlantInterval>> points;
  size_t frame_count = 0;  ///< the motion's frames
};

/// The feet of a character, left then right, each with its heel and toe points named "heel_l",
/// "toe_l" ("heel_r", "toe_r"), and "toe_tip_l" where the toe has an End Site. The foot is the
/// ankle's body, found by name: "foot" (else "ankle", never "toe") with a side written Left/Right,
/// L/R before a capital, or _l/_r: LeftFoot (digest 003 §8), LeftAnkle (the CMU conversion),
/// foot_l (the built-in human). The toe is the origin of the foot's child body (LeftToeBase,
/// LeftToe) and its End Site the farthest contact point of that child; a foot without a toe body
/// takes the midpoint of its contact points ahead of the ankle as its toe. The heel is the
/// midpoint of the foot's contact points behind the ankle, or where there are none a virtual heel:
/// the ankle + 0.07 m down and 0.05 m back (digest 003 §8), back being away from the toe,
/// horizontally, at the neutral pose. An error names the model and the side it cannot find.
CHOREO_SDK_API Result<std::vector<PlantEffector>> DefaultFeet(const CharacterModel& model);

/// Effectors by name: "heel_l", "toe_l", "toe_tip_l" (and _r) are the DefaultFeet points; a
/// default foot's name is that foot (heel and toe merged); "<body>_end" is the body's End Site
/// (its farthest contact point); "contact<i>" is the model's i-th contact point; any other body
/// name is that body's origin. An unknown name is an error that names it and what is allowed.
CHOREO_SDK_API Result<std::vector<PlantEffector>> PlantEffectors(
    const CharacterModel& model, const std::vector<std::string>& names);

/// Detects plants over a motion. `effectors` empty = DefaultFeet. A motion without a model, fps or
/// whole frames is an error; frames with coordinates that are not finite are never planted.
CHOREO_SDK_API Result<Plants> DetectPlants(const Motion& motion,
                                           const std::vector<PlantEffector>& effectors = {},
                                           const PlantOptions& options = {});
/// The same, effectors by name (PlantEffectors); empty = the feet.
CHOREO_SDK_API Result<Plants> DetectPlants(const Motion& motion,
                                           const std::vector<std::string>& effectors,
                                           const PlantOptions& options = {});

/// The plants as annotations: kind "plant", effector the effector's name (and, with
/// `with_points`, one per point plant as well), note `note`.
CHOREO_SDK_API std::vector<MotionAnnotation> PlantAnnotations(const Plants& plants,
                                                              bool with_points = false,
                                                              const std::string& note = "detected");

/// Maximal runs of ground frames (some effector planted) and flight frames (none), and the support
/// per frame (0 = flight, 1 = single, 2 = double, … planted effectors), digest 001 §3.3.
struct Stages {
  struct Run {
    bool ground = true;
    int first = 0, last = 0;  ///< inclusive
  };
  std::vector<Run> runs;     ///< ground and flight, alternating, covering every frame
  std::vector<int> support;  ///< per frame: how many effectors are planted
  std::vector<Run> single, double_support;  ///< ground frames refined: runs of 1 and of ≥ 2
};
/// Stages from detected plants. A flight run shorter than `min_flight` frames between two ground
/// runs is merged into the ground (the digest's 3: the ballistic constraint needs 3 frames).
CHOREO_SDK_API Stages DetectStages(const Plants& plants, int min_flight = 3);

}  // namespace choreo::sdk
