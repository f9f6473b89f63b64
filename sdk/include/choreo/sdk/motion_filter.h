// sdk::MotionFilter: an offline operator, Motion (+ parameters) in, Motion out, with a report, a
// progress callback and cancellation (DESIGN.md §3 "Motion filters").
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "choreo/sdk/motion.h"
#include "choreo/sdk/object.h"

namespace choreo::sdk {

/// A named array of a report: row-major `values` of `shape` (the fitted path's control points,
/// figures per plant). Python gets a numpy array.
struct FilterArray {
  std::string name;
  std::vector<size_t> shape;
  std::vector<double> values;
};

/// What a filter says about its run; Python gets it as a dict, the CLI prints it.
struct FilterReport {
  int iterations = 0;         ///< iterations (or passes) taken
  double residual = 0.0;      ///< the final residual, in `residual_unit`; 0 when none
  std::string residual_unit;  ///< "m", "kg·m/s", "1", ...
  bool converged = true;      ///< the filter met its own tolerance
  /// The run was stopped (cancelled, or out of its budget) and the result is the best found so
  /// far, not a finished one.
  bool best_so_far = false;
  std::string summary;  ///< one line for people ("12 plants fixed, max slip 0.4 mm")
  std::vector<std::pair<std::string, double>> values;  ///< further named figures
  std::vector<FilterArray> arrays;                     ///< further named arrays
  /// Frames or items as index intervals (inclusive), by name: the plants, an extrapolated range.
  std::vector<std::pair<std::string, std::vector<std::pair<int, int>>>> intervals;
};

/// The host's side of one Apply call.
class CHOREO_SDK_API FilterContext {
 public:
  virtual ~FilterContext();
  /// Reports progress: `fraction` done in [0, 1] (negative when unknown), the iteration and the
  /// current residual (in the report's unit). Cheap; call it once per iteration or pass. The host
  /// prints a progress line with the time left on long runs.
  virtual void Progress(double fraction, int iteration, double residual) = 0;
  /// True once the user asked to stop (Ctrl-C, KeyboardInterrupt). The filter then returns its
  /// best result so far with report.best_so_far set, rather than an error.
  virtual bool Cancelled() const = 0;
  /// Filled in by the filter; the host hands it to the caller.
  FilterReport report;
};

/// Transforms a motion.
class CHOREO_SDK_API MotionFilter : public Object {
 public:
  ~MotionFilter() override;
  /// Returns the filtered motion, or an error explaining why the input cannot be processed
  /// (naming the input's source, the frame or effector, the value and what is allowed).
  virtual Result<Motion> Apply(const Motion& input, FilterContext& context) = 0;
};

}  // namespace choreo::sdk
