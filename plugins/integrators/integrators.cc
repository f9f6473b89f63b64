// Time integrators (see integrators.h). All buffers are members, sized on the first call.
#include "integrators.h"

#include <cmath>
#include <string>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseLU>

namespace choreo::integrators {

namespace {

sdk::ConstStateView Const(std::span<const double> q, std::span<const double> v,
                          std::span<const double> aux) {
  return sdk::ConstStateView(q, v, aux);
}

void Resize(std::vector<double>& v, size_t n) {
  if (v.size() != n) v.assign(n, 0.0);
}

}  // namespace

sdk::Status ExplicitEuler::Advance(const sdk::StepContext& ctx, sdk::Simulator& sim,
                                   sdk::StateView s, std::span<const double> commands, double dt) {
  Resize(a_, s.v.size());
  sim.Accelerations(ctx, s, commands, a_);
  // positions move with the velocity at the start of the step
  v0_.assign(s.v.begin(), s.v.end());
  for (size_t i = 0; i < s.v.size(); ++i) s.v[i] += a_[i] * dt;
  sim.Integrate(s.q, v0_, dt);
  // velocity filters (directional friction) act on the new velocity, which moves the next step
  sim.FilterVelocity(ctx, s.q, s.v);
  return sdk::Status::Ok();
}

sdk::Status SemiImplicitEuler::Advance(const sdk::StepContext& ctx, sdk::Simulator& sim,
                                       sdk::StateView s, std::span<const double> commands,
                                       double dt) {
  Resize(a_, s.v.size());
  sim.Accelerations(ctx, s, commands, a_);
  for (size_t i = 0; i < s.v.size(); ++i) s.v[i] += a_[i] * dt;
  sim.FilterVelocity(ctx, s.q, s.v);
  sim.Integrate(s.q, s.v, dt);
  return sdk::Status::Ok();
}

sdk::Status VelocityVerlet::Advance(const sdk::StepContext& ctx, sdk::Simulator& sim,
                                    sdk::StateView s, std::span<const double> commands,
                                    double dt) {
  Resize(a_, s.v.size());
  const double half = 0.5 * dt;
  // kick
  sim.Accelerations(ctx, s, commands, a_);
  for (size_t i = 0; i < s.v.size(); ++i) s.v[i] += a_[i] * half;
  sim.FilterVelocity(ctx, s.q, s.v);
  // drift
  sim.Integrate(s.q, s.v, dt);
  // kick with the force at the new positions
  sdk::StepContext later = ctx;
  later.time = ctx.time + dt;
  sim.Accelerations(later, s, commands, a_);
  for (size_t i = 0; i < s.v.size(); ++i) s.v[i] += a_[i] * half;
  return sdk::Status::Ok();
}

sdk::Status Rk4::Advance(const sdk::StepContext& ctx, sdk::Simulator& sim, sdk::StateView s,
                         std::span<const double> commands, double dt) {
  const size_t nq = s.q.size(), nv = s.v.size();
  q0_.assign(s.q.begin(), s.q.end());
  v0_.assign(s.v.begin(), s.v.end());
  Resize(qs_, nq);
  Resize(vs_, nv);
  Resize(vsum_, nv);
  for (int k = 0; k < 4; ++k) {
    Resize(kv_[k], nv);
    Resize(ka_[k], nv);
  }
  const double c[4] = {0.0, 0.5, 0.5, 1.0};
  for (int k = 0; k < 4; ++k) {
    // stage state: q0 ⊕ c·h·kv[k-1], v0 + c·h·ka[k-1]
    qs_ = q0_;
    if (k == 0) {
      vs_ = v0_;
    } else {
      sim.Integrate(qs_, kv_[k - 1], c[k] * dt);
      for (size_t i = 0; i < nv; ++i) vs_[i] = v0_[i] + c[k] * dt * ka_[k - 1][i];
    }
    kv_[k] = vs_;
    sdk::StepContext stage = ctx;
    stage.time = ctx.time + c[k] * dt;
    sim.Accelerations(stage, Const(qs_, vs_, s.aux), commands, ka_[k]);
  }
  for (size_t i = 0; i < nv; ++i) {
    vsum_[i] = (kv_[0][i] + 2.0 * kv_[1][i] + 2.0 * kv_[2][i] + kv_[3][i]) / 6.0;
    s.v[i] = v0_[i] + dt * (ka_[0][i] + 2.0 * ka_[1][i] + 2.0 * ka_[2][i] + ka_[3][i]) / 6.0;
  }
  std::copy(q0_.begin(), q0_.end(), s.q.begin());
  sim.Integrate(s.q, vsum_, dt);
  return sdk::Status::Ok();
}

sdk::FieldList<ImplicitEulerSettings> ImplicitEulerSettings::Fields() {
  using S = ImplicitEulerSettings;
  return sdk::Fields<S>(
      sdk::Field("newton_iterations", &S::newton_iterations, {1, 100},
                 "Newton iterations per step at most."),
      sdk::Field("tolerance", &S::tolerance, "m/s", {0.0, 1.0},
                 "Stop iterating when every velocity residual is below this."),
      sdk::Field("max_fd_size", &S::max_fd_size, {1, 4096},
                 "Largest system (velocities) solved with a finite-difference Jacobian when the "
                 "simulator offers none."));
}

ImplicitEuler::ImplicitEuler(const ImplicitEulerSettings& settings, sdk::Host&)
    : iterations_(settings.newton_iterations),
      tolerance_(settings.tolerance),
      max_fd_size_(settings.max_fd_size) {}

sdk::Status ImplicitEuler::Advance(const sdk::StepContext& ctx, sdk::Simulator& sim,
                                   sdk::StateView s, std::span<const double> commands, double dt) {
  const int nv = static_cast<int>(s.v.size());
  const size_t nq = s.q.size();
  q0_.assign(s.q.begin(), s.q.end());
  v0_.assign(s.v.begin(), s.v.end());
  Resize(a_, nv);
  Resize(r_, nv);
  sdk::StepContext end = ctx;
  end.time = ctx.time + dt;
  // the unknown is v1 (held in s.v); q1 = q0 ⊕ h·v1 (held in s.q)
  for (int it = 0; it < iterations_; ++it) {
    std::copy(q0_.begin(), q0_.end(), s.q.begin());
    sim.Integrate(s.q, s.v, dt);
    sim.Accelerations(end, s, commands, a_);
    double norm = 0.0;
    for (int i = 0; i < nv; ++i) {
      r_[i] = s.v[i] - v0_[i] - dt * a_[i];
      norm = std::max(norm, std::fabs(r_[i]));
    }
    if (norm <= tolerance_) break;
    // Newton matrix J = I − h·(∂a/∂v + h·∂a/∂q)
    Eigen::VectorXd delta;
    if (sim.Jacobian(end, s, commands, dadq_, dadv_)) {
      std::vector<Eigen::Triplet<double>> trips;
      trips.reserve(dadq_.value.size() + dadv_.value.size() + nv);
      for (int i = 0; i < nv; ++i) trips.emplace_back(i, i, 1.0);
      for (size_t k = 0; k < dadv_.value.size(); ++k) {
        trips.emplace_back(dadv_.row[k], dadv_.col[k], -dt * dadv_.value[k]);
      }
      for (size_t k = 0; k < dadq_.value.size(); ++k) {
        trips.emplace_back(dadq_.row[k], dadq_.col[k], -dt * dt * dadq_.value[k]);
      }
      Eigen::SparseMatrix<double> J(nv, nv);
      J.setFromTriplets(trips.begin(), trips.end());
      Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
      lu.compute(J);
      if (lu.info() != Eigen::Success) {
        return sdk::Status::Error("implicit_euler: the Newton matrix is singular at t = " +
                                  std::to_string(ctx.time) + " s; reduce dt");
      }
      delta = lu.solve(-Eigen::Map<Eigen::VectorXd>(r_.data(), nv));
    } else {
      if (nv > max_fd_size_) {
        return sdk::Status::Error(
            "implicit_euler: the simulator has " + std::to_string(nv) +
            " velocities and offers no Jacobian; finite differences are used up to max_fd_size = " +
            std::to_string(max_fd_size_) +
            ". Implement Simulator::Jacobian, or use semi_implicit_euler or rk4");
      }
      // finite-difference columns of J through the same residual
      Eigen::MatrixXd J(nv, nv);
      const double eps = 1e-7;
      Resize(a2_, nv);
      qtmp_.resize(nq);
      vtmp_.assign(s.v.begin(), s.v.end());
      for (int j = 0; j < nv; ++j) {
        const double h = eps * std::max(1.0, std::fabs(vtmp_[j]));
        vtmp_[j] += h;
        std::copy(q0_.begin(), q0_.end(), qtmp_.begin());
        sim.Integrate(qtmp_, vtmp_, dt);
        sim.Accelerations(end, Const(qtmp_, vtmp_, s.aux), commands, a2_);
        for (int i = 0; i < nv; ++i) {
          const double r2 = vtmp_[i] - v0_[i] - dt * a2_[i];
          J(i, j) = (r2 - r_[i]) / h;
        }
        vtmp_[j] -= h;
      }
      delta = J.partialPivLu().solve(-Eigen::Map<Eigen::VectorXd>(r_.data(), nv));
    }
    for (int i = 0; i < nv; ++i) s.v[i] += delta[i];
  }
  sim.FilterVelocity(ctx, q0_, s.v);
  std::copy(q0_.begin(), q0_.end(), s.q.begin());
  sim.Integrate(s.q, s.v, dt);
  return sdk::Status::Ok();
}

}  // namespace choreo::integrators
