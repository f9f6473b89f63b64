// sdk::StepReport: numerical trouble during one step, as flags and counters (STYLE.md §5: never
// throw mid-step).
#pragma once

#include <algorithm>
#include <cstdint>

namespace choreo::sdk {

/// What an integrator (or a self-integrating simulator) found while advancing one simulator by
/// one world step. The world hands each simulator a zeroed report in StepContext::report, merges
/// the reports after the parallel simulator phase in scene order and keeps run totals (see
/// choreo::core::SimulatorReport). Written from the simulator's worker thread only; plain data,
/// so filling it never allocates.
struct StepReport {
  /// Bits of `flags`.
  enum Flag : uint32_t {
    /// A Newton (or other iterative) solve stopped at its iteration limit with the residual above
    /// its tolerance; the step was taken with the last iterate.
    kNotConverged = 1u << 0,
  };
  /// Bitwise OR of Flag values; 0 when the step went as designed.
  uint32_t flags = 0;
  /// Newton iterations taken in this step (solves of the Newton matrix), summed over sub-steps.
  int32_t newton_iterations = 0;
  /// The largest final residual of this step's solves, in the solver's units (m/s for implicit
  /// Euler's velocity residual); 0 when nothing was solved.
  double max_residual = 0.0;
  /// The tolerance `max_residual` is measured against, same units; 0 when nothing was solved.
  double tolerance = 0.0;
  /// The iteration limit of the solver that reported, 0 when nothing was solved.
  int32_t max_iterations = 0;

  /// Adds one solve: its iterations, its final residual, its tolerance and iteration limit, and
  /// whether it met the tolerance.
  void AddSolve(int32_t iterations, double residual, double tol, int32_t limit, bool converged) {
    newton_iterations += iterations;
    max_residual = std::max(max_residual, residual);
    tolerance = tol;
    max_iterations = limit;
    if (!converged) flags |= kNotConverged;
  }
};

}  // namespace choreo::sdk
