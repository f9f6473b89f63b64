// Footplant cleanup after a path edit (digest 003 §4.4, recipe step 5): per-frame limb IK plus
// a hierarchical B-spline displacement fit (PFIK+F, after Lee & Shin 1999, "A hierarchical
// approach to interactive motion editing for human-like figures"), with plain per-frame IK kept
// as the documented negative control.
//
// Only the root's height (world z) and the leg coordinates (hip, knee and ankle joints of a leg
// with targets) change; every other coordinate is copied bit for bit. The path is never touched.
#pragma once

#include <string>
#include <vector>

#include "choreo/sdk/motion.h"
#include "choreo/sdk/path.h"
#include "choreo/sdk/status.h"

namespace choreo::path_warper {

/// Which solver restores the plants.
enum class CleanupMethod : int {
  kNone,        ///< the edited motion as it is (the report still measures it)
  kPerFrameIk,  ///< root lowering and per-frame leg IK, no smoothing: snaps at plant edges
  kPfikFilter,  ///< per-frame IK + hierarchical B-spline displacement fit (the default)
};

/// Settings of Cleanup; the defaults are the digest's (A12). Knot spacings are stated at 30 Hz
/// and scale with the motion's frame rate.
struct CleanupOptions {
  CleanupMethod method = CleanupMethod::kPfikFilter;
  /// m: the hierarchical fit stops once every constrained point is this close to its target.
  double tolerance = 0.5e-3;
  /// Levels of the fit: knot spacing 16 frames at 30 Hz on the first, halved on each next one,
  /// never below 2 frames. Three (16, 8, 4) leave about 1 mm for the final pass; a fourth level
  /// (2-frame knots) gets to 0.2 mm without it but puts frame-scale wiggles into the plant edges
  /// (README.md, "Cleanup").
  int max_levels = 3;
  /// Per-frame IK at the constrained frames after the fit, eased in over 3 frames at 30 Hz on
  /// either side (C¹), so every reachable point ends on its target.
  bool final_pass = true;
  /// The fraction of a leg's length (hip–knee + knee–ankle) an ankle target may lie from the hip
  /// before the root is lowered (recipe step 1), in (0, 1].
  double reach = 0.995;
};

/// What Cleanup measured on its result.
struct CleanupReport {
  /// m: the largest distance of a constrained point from its target.
  double max_target_error = 0.0;
  /// m: in-plant motion of constrained points beyond the original's slip,
  /// max_k |(w_k − w_t*) − (target_k − target_t*)|, with t* the plant's instant clamped into
  /// the point's own interval.
  double max_plant_drift = 0.0;
  /// m: the largest downward move of the root (recipe step 1); 0 when no leg overreached.
  double max_root_lowering = 0.0;
  /// Levels of the hierarchical fit that ran (0 when the input already met the tolerance).
  int levels = 0;
  /// Per target, in the order given: its largest distance from its target, m.
  std::vector<double> constraint_error;
  /// Targets the leg cannot reach even with the root lowered, naming the point, the frames and
  /// the distance left.
  std::vector<std::string> warnings;
};

/// Measures how far the constrained points of `motion` are from their targets, writing
/// max_target_error, max_plant_drift and constraint_error (the rest of `report` is left alone).
/// The targets must have passed Cleanup's checks.
void MeasureTargets(const sdk::Motion& motion, const std::vector<sdk::PlantTarget>& targets,
                    CleanupReport& report);

/// Restores the plant targets on an edited motion (recipe step 5). Errors name the target, the
/// point, the frame and the value: a point on a body that is not a foot of the model (nor below
/// one), a non-finite target, frames outside the motion, a target count that does not match its
/// interval; and a motion whose root is not a free joint to the world, or whose feet DefaultFeet
/// cannot find.
sdk::Result<sdk::Motion> Cleanup(const sdk::Motion& edited,
                                 const std::vector<sdk::PlantTarget>& targets,
                                 const CleanupOptions& options, CleanupReport& report);

}  // namespace choreo::path_warper
