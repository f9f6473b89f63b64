// Time integrators for any simulator: explicit Euler, semi-implicit (symplectic) Euler, velocity
// Verlet, classical RK4 and implicit (backward) Euler with Newton iterations.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "choreo/sdk/integrator.h"
#include "choreo/sdk/settings.h"

namespace choreo::integrators {

/// q ← q ⊕ v·h, v ← v + a(q, v)·h: first order, energy grows on oscillators. FilterVelocity
/// acts on the new velocity after the position update, so it shapes the next step's motion.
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
/// through the simulator's retraction. FilterVelocity is applied to every stage velocity before
/// it becomes that stage's position slope, and to the final velocity (at the start-of-step
/// positions, as the split integrators do), so a velocity filter such as the snake's
/// directional friction holds for the positions and the velocity the step produces. The
/// filter is not smooth, so the step is then first order where the filter acts.
class Rk4 final : public sdk::Integrator {
 public:
  Rk4(const sdk::Params&, sdk::Host&) {}
  int Order() const override { return 4; }
  sdk::Status Advance(const sdk::StepContext& ctx, sdk::Simulator& sim, sdk::StateView s,
                      std::span<const double> commands, double dt) override;

 private:
  std::vector<double> q0_, v0_, qs_, vs_, kv_[4], ka_[4], vsum_;
};

/// The parameters of implicit Euler (Fields() names, bounds and docs).
struct ImplicitEulerSettings {
  int newton_iterations = 8;  ///< Newton iterations per step at most
  double tolerance = 1e-12;   ///< m/s, stop when every velocity residual is below
  int max_fd_size = 64;       ///< largest system solved with a finite-difference Jacobian

  /// The field table of the `implicit_euler` factory.
  static sdk::FieldList<ImplicitEulerSettings> Fields();
};

/// Backward Euler: solves v₁ = v₀ + h·a(q₀ ⊕ h·v₁, v₁) by Newton iterations using the
/// simulator's sparse Jacobian, or finite differences for systems of at most `max_fd_size`
/// velocities. First order, unconditionally stable on linear springs (numerically damped).
/// FilterVelocity acts on the solved v₁ before the position update q₁ = q₀ ⊕ h·v₁.
///
/// A step whose residual max|v₁ − v₀ − h·a| is still above `tolerance` after
/// `newton_iterations` solves is taken with the last iterate and reported through
/// StepContext::report (StepReport::kNotConverged, iterations, residual, tolerance).
///
/// Allocation-free after the first step of a given sparsity pattern: the Newton matrix is
/// assembled into compressed columns kept as members, factorised once with KLU (SuiteSparse) and
/// refactorised in place with the same pivot order afterwards (a fresh factorisation only when
/// the pattern changes or the kept pivots become poor); the finite-difference path keeps its
/// dense matrix and LU as members.
class ImplicitEuler final : public sdk::Integrator {
 public:
  using Settings = ImplicitEulerSettings;
  ImplicitEuler(const ImplicitEulerSettings& settings, sdk::Host& host);
  ~ImplicitEuler() override;
  int Order() const override { return 1; }
  sdk::Status Advance(const sdk::StepContext& ctx, sdk::Simulator& sim, sdk::StateView s,
                      std::span<const double> commands, double dt) override;

 private:
  struct SparseSolver;  // KLU state, kept out of this header
  // Newton step delta_ = −J⁻¹r from the simulator's Jacobian; out_solved is false when the
  // simulator offers none
  sdk::Status SolveSparse(const sdk::StepContext& end, sdk::Simulator& sim, sdk::ConstStateView s,
                          std::span<const double> commands, double dt, bool& out_solved);
  // Newton step from a finite-difference Jacobian of the residual
  void SolveDense(const sdk::StepContext& end, sdk::Simulator& sim, sdk::ConstStateView s,
                  std::span<const double> commands, double dt);

  int iterations_;
  double tolerance_;
  int max_fd_size_;
  std::vector<double> q0_, v0_, a_, r_, a2_, qtmp_, vtmp_, delta_;
  sdk::SparseTriplets dadq_, dadv_;
  std::unique_ptr<SparseSolver> sparse_;
  Eigen::MatrixXd dense_j_;
  Eigen::PartialPivLU<Eigen::MatrixXd> dense_lu_;
};

}  // namespace choreo::integrators
