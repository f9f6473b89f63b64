// sdk::Integrator: advances any simulator's (q, v) by dt; knows nothing of bodies.
#pragma once

#include <span>

#include "choreo/sdk/simulator.h"

namespace choreo::sdk {

/// Advances one simulator. The world creates one integrator instance per simulator, so an
/// instance may keep scratch buffers as members (sized on the first call, reused after).
class CHOREO_SDK_API Integrator : public Object {
 public:
  ~Integrator() override;
  /// Declared order of accuracy (1 for Euler, 2 for Verlet, 4 for RK4); the conformance kit
  /// measures it on a harmonic oscillator.
  virtual int Order() const = 0;
  /// True when the method is symplectic (bounded energy error on Hamiltonian systems).
  virtual bool Symplectic() const { return false; }

  /// Advances `state` of `sim` by `dt` with the held `commands`. Called from worker threads.
  /// Calls sim.FilterVelocity where the method's velocity update ends (simulators such as the
  /// spring-mesh snake rely on it for directional friction). Returns an error only for
  /// conditions the user must fix (a system too large to finite-difference); numerical trouble
  /// goes into `ctx.report` when it is set (StepReport: a solve that did not converge) or shows
  /// up in the state, where the world's guard catches it.
  virtual Status Advance(const StepContext& ctx, Simulator& sim, StateView state,
                         std::span<const double> commands, double dt) = 0;
};

}  // namespace choreo::sdk
