// Time integrators (see integrators.h). All buffers are members, sized on the first call.
#include "integrators.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <klu.h>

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
    std::copy(q0_.begin(), q0_.end(), qs_.begin());
    if (k == 0) {
      std::copy(v0_.begin(), v0_.end(), vs_.begin());
    } else {
      sim.Integrate(qs_, kv_[k - 1], c[k] * dt);
      for (size_t i = 0; i < nv; ++i) vs_[i] = v0_[i] + c[k] * dt * ka_[k - 1][i];
    }
    sdk::StepContext stage = ctx;
    stage.time = ctx.time + c[k] * dt;
    // the stage velocity is filtered before it becomes the stage's position slope, so positions
    // move only with admissible velocities (no contact node slides backward), as in the split
    // integrators where the filter sits between the velocity and the position update
    sim.FilterVelocity(stage, qs_, vs_);
    std::copy(vs_.begin(), vs_.end(), kv_[k].begin());
    sim.Accelerations(stage, Const(qs_, vs_, s.aux), commands, ka_[k]);
  }
  for (size_t i = 0; i < nv; ++i) {
    vsum_[i] = (kv_[0][i] + 2.0 * kv_[1][i] + 2.0 * kv_[2][i] + kv_[3][i]) / 6.0;
    s.v[i] = v0_[i] + dt * (ka_[0][i] + 2.0 * ka_[1][i] + 2.0 * ka_[2][i] + ka_[3][i]) / 6.0;
  }
  // the new velocity is filtered at the start-of-step positions, as semi-implicit Euler does
  sim.FilterVelocity(ctx, q0_, s.v);
  std::copy(q0_.begin(), q0_.end(), s.q.begin());
  sim.Integrate(s.q, vsum_, dt);
  return sdk::Status::Ok();
}

// ---- implicit Euler ----

// The Newton matrix J = I − h·∂a/∂v − h²·∂a/∂q in compressed columns, and its KLU factorisation.
// The pattern (identity, then the ∂a/∂v triplets, then the ∂a/∂q triplets, in the order the
// simulator wrote them) is kept, so a step whose Jacobian has the same pattern only scatters
// values into `ax` and refactorises in place: no allocation.
struct ImplicitEuler::SparseSolver {
  klu_common common;
  klu_symbolic* symbolic = nullptr;
  klu_numeric* numeric = nullptr;
  int n = -1;
  std::vector<int32_t> rows, cols;  // ∂a/∂v then ∂a/∂q triplet positions the columns came from
  std::vector<int> ap, ai, slot;    // column pointers, row indices, triplet → entry of ax
  std::vector<double> ax;
  double fresh_rcond = 0.0;  // KLU's reciprocal condition estimate after the last full factor

  SparseSolver() { klu_defaults(&common); }
  ~SparseSolver() { FreeFactors(); }
  SparseSolver(const SparseSolver&) = delete;
  SparseSolver& operator=(const SparseSolver&) = delete;

  void FreeFactors() {
    if (numeric) klu_free_numeric(&numeric, &common);
    if (symbolic) klu_free_symbolic(&symbolic, &common);
  }

  bool SamePattern(int size, const sdk::SparseTriplets& dv, const sdk::SparseTriplets& dq) const {
    if (size != n || rows.size() != dv.row.size() + dq.row.size()) return false;
    const size_t m = dv.row.size();
    return std::equal(dv.row.begin(), dv.row.end(), rows.begin()) &&
           std::equal(dv.col.begin(), dv.col.end(), cols.begin()) &&
           std::equal(dq.row.begin(), dq.row.end(), rows.begin() + static_cast<long>(m)) &&
           std::equal(dq.col.begin(), dq.col.end(), cols.begin() + static_cast<long>(m));
  }

  // compressed columns for a new pattern; duplicates share one entry (triplets are summed)
  void Build(int size, const sdk::SparseTriplets& dv, const sdk::SparseTriplets& dq) {
    FreeFactors();
    n = size;
    rows.assign(dv.row.begin(), dv.row.end());
    rows.insert(rows.end(), dq.row.begin(), dq.row.end());
    cols.assign(dv.col.begin(), dv.col.end());
    cols.insert(cols.end(), dq.col.begin(), dq.col.end());
    const size_t m = static_cast<size_t>(n) + rows.size();
    auto row_of = [&](size_t k) { return k < size_t(n) ? int(k) : rows[k - n]; };
    auto col_of = [&](size_t k) { return k < size_t(n) ? int(k) : cols[k - n]; };
    std::vector<size_t> order(m);
    for (size_t k = 0; k < m; ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return std::pair(col_of(a), row_of(a)) < std::pair(col_of(b), row_of(b));
    });
    ap.assign(static_cast<size_t>(n) + 1, 0);
    ai.clear();
    slot.assign(m, 0);
    for (size_t k = 0; k < m; ++k) {
      const size_t t = order[k];
      const bool repeat = k > 0 && col_of(order[k - 1]) == col_of(t) &&
                          row_of(order[k - 1]) == row_of(t);
      if (!repeat) {
        ai.push_back(row_of(t));
        ++ap[static_cast<size_t>(col_of(t)) + 1];
      }
      slot[t] = static_cast<int>(ai.size()) - 1;
    }
    for (int j = 0; j < n; ++j) ap[j + 1] += ap[j];
    ax.assign(ai.size(), 0.0);
  }

  // J's values for this iterate
  void Fill(const sdk::SparseTriplets& dv, const sdk::SparseTriplets& dq, double dt) {
    std::fill(ax.begin(), ax.end(), 0.0);
    for (int i = 0; i < n; ++i) ax[slot[i]] += 1.0;
    const size_t m = dv.value.size();
    for (size_t k = 0; k < m; ++k) ax[slot[n + k]] -= dt * dv.value[k];
    for (size_t k = 0; k < dq.value.size(); ++k) ax[slot[n + m + k]] -= dt * dt * dq.value[k];
  }

  // factorises J: in place with the kept pivot order when it is still good, else afresh
  bool Factor() {
    if (!symbolic) symbolic = klu_analyze(n, ap.data(), ai.data(), &common);
    if (!symbolic) return false;
    if (numeric && klu_refactor(ap.data(), ai.data(), ax.data(), symbolic, numeric, &common) &&
        klu_rcond(symbolic, numeric, &common) && common.rcond >= 1e-3 * fresh_rcond) {
      return true;
    }
    // the kept pivots went bad (or this is the first factorisation): pivot afresh
    if (numeric) klu_free_numeric(&numeric, &common);
    numeric = klu_factor(ap.data(), ai.data(), ax.data(), symbolic, &common);
    if (!numeric) return false;
    klu_rcond(symbolic, numeric, &common);
    fresh_rcond = common.rcond;
    return true;
  }

  // x ← J⁻¹x
  bool Solve(std::span<double> x) {
    return klu_solve(symbolic, numeric, n, 1, x.data(), &common) != 0;
  }
};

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

ImplicitEuler::~ImplicitEuler() = default;

sdk::Status ImplicitEuler::SolveSparse(const sdk::StepContext& end, sdk::Simulator& sim,
                                       sdk::ConstStateView s, std::span<const double> commands,
                                       double dt, bool& out_solved) {
  out_solved = sim.Jacobian(end, s, commands, dadq_, dadv_);
  if (!out_solved) return sdk::Status::Ok();
  const int nv = static_cast<int>(s.v.size());
  if (!sparse_) sparse_ = std::make_unique<SparseSolver>();
  if (!sparse_->SamePattern(nv, dadv_, dadq_)) sparse_->Build(nv, dadv_, dadq_);
  sparse_->Fill(dadv_, dadq_, dt);
  if (!sparse_->Factor()) {
    return sdk::Status::Error("implicit_euler: the Newton matrix I - h*da/dv - h^2*da/dq is "
                              "singular at t = " + std::to_string(end.time - dt) +
                              " s (KLU status " + std::to_string(sparse_->common.status) +
                              "); reduce dt");
  }
  for (int i = 0; i < nv; ++i) delta_[i] = -r_[i];
  if (!sparse_->Solve(delta_)) {
    return sdk::Status::Error("implicit_euler: the Newton solve failed at t = " +
                              std::to_string(end.time - dt) + " s (KLU status " +
                              std::to_string(sparse_->common.status) + "); reduce dt");
  }
  return sdk::Status::Ok();
}

void ImplicitEuler::SolveDense(const sdk::StepContext& end, sdk::Simulator& sim,
                               sdk::ConstStateView s, std::span<const double> commands,
                               double dt) {
  const int nv = static_cast<int>(s.v.size());
  const size_t nq = s.q.size();
  // finite-difference columns of J through the same residual
  dense_j_.resize(nv, nv);
  const double eps = 1e-7;
  Resize(a2_, nv);
  Resize(qtmp_, nq);
  Resize(vtmp_, nv);
  std::copy(s.v.begin(), s.v.end(), vtmp_.begin());
  for (int j = 0; j < nv; ++j) {
    const double h = eps * std::max(1.0, std::fabs(vtmp_[j]));
    vtmp_[j] += h;
    std::copy(q0_.begin(), q0_.end(), qtmp_.begin());
    sim.Integrate(qtmp_, vtmp_, dt);
    sim.Accelerations(end, Const(qtmp_, vtmp_, s.aux), commands, a2_);
    for (int i = 0; i < nv; ++i) {
      const double r2 = vtmp_[i] - v0_[i] - dt * a2_[i];
      dense_j_(i, j) = (r2 - r_[i]) / h;
    }
    vtmp_[j] -= h;
  }
  // PJ = LU; delta = U⁻¹ L⁻¹ P (−r), written out so no Eigen temporary is allocated
  dense_lu_.compute(dense_j_);
  const auto& perm = dense_lu_.permutationP().indices();
  for (int i = 0; i < nv; ++i) delta_[perm[i]] = -r_[i];
  Eigen::Map<Eigen::VectorXd> x(delta_.data(), nv);
  dense_lu_.matrixLU().triangularView<Eigen::UnitLower>().solveInPlace(x);
  dense_lu_.matrixLU().triangularView<Eigen::Upper>().solveInPlace(x);
}

sdk::Status ImplicitEuler::Advance(const sdk::StepContext& ctx, sdk::Simulator& sim,
                                   sdk::StateView s, std::span<const double> commands, double dt) {
  const int nv = static_cast<int>(s.v.size());
  q0_.assign(s.q.begin(), s.q.end());
  v0_.assign(s.v.begin(), s.v.end());
  Resize(a_, nv);
  Resize(r_, nv);
  Resize(delta_, nv);
  sdk::StepContext end = ctx;
  end.time = ctx.time + dt;
  // the unknown is v1 (held in s.v); q1 = q0 ⊕ h·v1 (held in s.q). The residual is evaluated
  // after every update, so convergence is judged on the iterate the step keeps.
  int solves = 0;
  double norm = 0.0;
  bool converged = false;
  for (;;) {
    std::copy(q0_.begin(), q0_.end(), s.q.begin());
    sim.Integrate(s.q, s.v, dt);
    sim.Accelerations(end, s, commands, a_);
    norm = 0.0;
    bool finite = true;
    for (int i = 0; i < nv; ++i) {
      r_[i] = s.v[i] - v0_[i] - dt * a_[i];
      norm = std::max(norm, std::fabs(r_[i]));
      finite &= std::isfinite(r_[i]);
    }
    // a non-finite residual is reported as infinite; the Newton update then carries the NaN into
    // the state, where the world's guard stops the run naming the simulator
    if (!finite) norm = std::numeric_limits<double>::infinity();
    if (norm <= tolerance_) {
      converged = true;
      break;
    }
    if (solves == iterations_) break;
    // Newton matrix J = I − h·(∂a/∂v + h·∂a/∂q)
    bool solved = false;
    sdk::Status ok = SolveSparse(end, sim, s, commands, dt, solved);
    if (!ok.ok()) return ok;
    if (!solved) {
      if (nv > max_fd_size_) {
        return sdk::Status::Error(
            "implicit_euler: the simulator has " + std::to_string(nv) +
            " velocities and offers no Jacobian; finite differences are used up to max_fd_size = " +
            std::to_string(max_fd_size_) +
            ". Implement Simulator::Jacobian, or use semi_implicit_euler or rk4");
      }
      SolveDense(end, sim, s, commands, dt);
    }
    for (int i = 0; i < nv; ++i) s.v[i] += delta_[i];
    ++solves;
  }
  if (ctx.report) ctx.report->AddSolve(solves, norm, tolerance_, iterations_, converged);
  sim.FilterVelocity(ctx, q0_, s.v);
  std::copy(q0_.begin(), q0_.end(), s.q.begin());
  sim.Integrate(s.q, s.v, dt);
  return sdk::Status::Ok();
}

}  // namespace choreo::integrators
