// Segment masses, centres of mass and inertias for skeletons that have none (a BVH capture), from
// de Leva (1996), "Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters", J. Biomech.
// 29(9):1223-1230, Table 4 (shared/data/anthropometry.md lists the sources and the checks run on
// them).
//
// Each body of the skeleton is assigned to one of de Leva's segments (head, the three trunk parts
// or the whole trunk, and per side upper arm, forearm, hand, thigh, shank, foot). The segment's
// length is measured on the skeleton in its neutral pose between the landmarks of its Table 4 row
// (thigh: hip joint → knee joint), its mass is its percentage of the total, its centre of mass
// lies on the landmark line at the row's percentage, and its inertia comes from the row's radii
// of gyration about its long, sagittal (front–back) and transverse (left–right) axes.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "choreo/sdk/character.h"
#include "choreo/sdk/export.h"
#include "choreo/sdk/motion.h"
#include "choreo/sdk/status.h"

namespace choreo::sdk {

/// Which half of de Leva's Table 4.
enum class DeLevaSex : int { kMale, kFemale };

/// How ApplyDeLevaBodies assigns and splits the masses.
struct DeLevaOptions {
  double total_mass = 75.0;  ///< kg; the bodies' masses add up to exactly this
  DeLevaSex sex = DeLevaSex::kMale;
  /// Segment → bodies, the first of which carries the segment's mass; the others are folded into
  /// it (below). Empty: the built-in mapping whose names the model uses (the CMU conversion of
  /// the capture in data/mocap, the built-in human, the digest 003 §8 skeleton). Segment names are
  /// those of DeLevaSegmentNames(); give either "trunk" or its three parts.
  std::vector<std::pair<std::string, std::vector<std::string>>> mapping;
  /// The share of its segment's mass each folded body gets (0 < share, total per segment < 0.5):
  /// a skeleton's extra joints inside one de Leva segment (toes, fingers, clavicles, a neck,
  /// zero-length joints) still move, so each needs some mass and inertia to be simulated, and a
  /// massless ball link cannot be written to MuJoCo. The carrier's centre of mass and inertia
  /// are corrected so the segment as a whole keeps de Leva's exactly.
  double folded_share = 0.05;
};

/// One segment as applied.
struct DeLevaSegment {
  std::string name;         ///< "thigh_l"
  std::string row;          ///< the Table 4 row's landmarks, "HJC → KJC"
  std::vector<int> bodies;  ///< the carrier first
  double mass = 0.0;        ///< kg (the sum over its bodies)
  double length = 0.0;      ///< m, measured on the skeleton between the row's landmarks
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  ///< world, neutral pose, m
};

/// What ApplyDeLevaBodies did.
struct DeLevaReport {
  std::string mapping;  ///< "cmu", "human", "digest003" or "explicit"
  std::vector<DeLevaSegment> segments;
};

/// The segment names: head, trunk, upper_trunk, mid_trunk, lower_trunk, and upper_arm, forearm,
/// hand, thigh, shank, foot with _l and _r.
CHOREO_SDK_API std::vector<std::string> DeLevaSegmentNames();

/// The built-in mapping (segment → bodies, carrier first) called `name` ("cmu", "human",
/// "digest003"), or an empty list for another name.
CHOREO_SDK_API std::vector<std::pair<std::string, std::vector<std::string>>> DeLevaMapping(
    const std::string& name);

/// Replaces the mass, centre of mass and inertia of every body of a validated, Z-up model with de
/// Leva's (the model's neutral pose gives the lengths and axes; left is where the left thigh
/// is). Errors, all at once: bodies that no segment lists (named, with the segments left without
/// a body), unknown segment or body names, a body in two segments, a segment whose corrected
/// carrier inertia is not physical (a hint to lower folded_share), a mass that is not positive.
/// On error the model is unchanged.
CHOREO_SDK_API Result<DeLevaReport> ApplyDeLevaBodies(CharacterModel& model,
                                                      const DeLevaOptions& options = {});

/// The same motion on a copy of its model with de Leva bodies (what read_bvh(..., body="de_leva")
/// needs: the coordinates are unchanged, the model is new, the motion's source names the errors).
/// `report`, when given, receives what ApplyDeLevaBodies did.
CHOREO_SDK_API Result<Motion> WithDeLevaBodies(const Motion& motion,
                                               const DeLevaOptions& options = {},
                                               DeLevaReport* report = nullptr);

}  // namespace choreo::sdk
