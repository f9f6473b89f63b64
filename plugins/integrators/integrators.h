// Time integrators for any simulator: explicit Euler, semi-implicit (symplectic) Euler, velocity
// Verlet, classical RK4 and implicit (backward) Euler with Newton iterations.
#pragma once

#include <vector>

#include "choreo/sdk/integrator.h"
#include "choreo/sdk/settings.h"

namespace choreo::integrators {

/// q ← q ⊕ v·h, v ← v + a(q, v)·h: first order, energy grows on oscillators.
class ExplicitEuler final : public sdk::Integrator {
 public:
  ExplicitEuler(const sdk::Params&, sdk::Host&) {}
  int Order() const override { return 1; }
  sdk::Status Advance(const sdk::StepContext& ctx, sdk::Simulator& sim, sdk::StateView s,
                      std::span<const double> commands, double dt) override;

 private:
  std::vector<double> a_, v0_;
};

/// v ← v + a(q, v)·h, then q ← q ⊕ v·h: first order, symplectic.
class SemiImplicitEuler final : public sdk::Integrator {
 public:
  SemiImplicitEuler(const sdk::Params&, sdk::Host&) {}
  int Order() const override { return 1; }
  bool Symplectic() const override { return true; }
  sdk::Status Advance(const sdk::StepContext& ctx, sdk::Simulator& sim, sdk::StateView s,
                      std::span<const double> commands, double dt) override;

 private:
  std::vector<double> a_;
};

/// Kick–drift–kick velocity Verlet: second order, symplectic; two force evaluations per step.
class VelocityVerlet final : public sdk::Integrator {
 public:
  VelocityVerlet(const sdk::Params&, sdk::Host&) {}
  int Order() const override { return 2; }
  bool Symplectic() const override { return true; }
  sdk::Status Advance(const sdk::StepContext& ctx, sdk::Simulator& sim, sdk::StateView s,
                      std::span<const double> commands, double dt) override;

 private:
  std::vector<double> a_;
};

/// Classical fourth-order Runge–Kutta on (q, v) as one first-order system, positions advanced
/// through the simulator's retraction.
class Rk4 final : public sdk::Integrator {
 public:
  Rk4(const sdk::Params&, sdk::Host&) {}
  int Order() const override { return 4; }
  sdk::Status Advance(const sdk::StepContext& ctx, sdk::Simulator& sim, sdk::StateView s,
                      std::span<const double> commands, double dt) override;

 private:
  std::vector<double> q0_, v0_, qs_, vs_, kv_[4], ka_[4], vsum_;
};

/// Backward Euler: solves v₁ = v₀ + h·a(q₀ ⊕ h·v₁, v₁) by Newton iterations using the
/// simulator's sparse Jacobian, or finite differences for systems of at most `max_fd_size`
/// velocities. First order, unconditionally stable on linear springs (numerically damped).
/// The parameters of implicit Euler (Fields() names, bounds and docs).
struct ImplicitEulerSettings {
  int newton_iterations = 8;  ///< Newton iterations per step at most
  double tolerance = 1e-12;   ///< m/s, stop when every velocity residual is below
  int max_fd_size = 64;       ///< largest system solved with a finite-difference Jacobian

  /// The field table of the `implicit_euler` factory.
  static sdk::FieldList<ImplicitEulerSettings> Fields();
};

class ImplicitEuler final : public sdk::Integrator {
 public:
  using Settings = ImplicitEulerSettings;
  ImplicitEuler(const ImplicitEulerSettings& settings, sdk::Host& host);
  int Order() const override { return 1; }
  sdk::Status Advance(const sdk::StepContext& ctx, sdk::Simulator& sim, sdk::StateView s,
                      std::span<const double> commands, double dt) override;

 private:
  int iterations_;
  double tolerance_;
  int max_fd_size_;
  std::vector<double> q0_, v0_, a_, r_, a2_, qtmp_, vtmp_;
  sdk::SparseTriplets dadq_, dadv_;
};

}  // namespace choreo::integrators
