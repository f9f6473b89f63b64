// Integrators against the exact discrete behaviour of each method on a harmonic oscillator:
// explicit Euler's energy grows by (1 + h²ω²) per step, backward Euler's shrinks by the same
// factor, symplectic Euler conserves v² + ω²x² − hω²xv exactly; implicit Euler's finite-difference
// path agrees with its Jacobian path and refuses systems that are too large. Implicit Euler
// reports a Newton solve that stops above its tolerance, and allocates nothing per iteration
// (malloc itself is counted); every integrator applies FilterVelocity.
#include "integrators.h"

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

// ---- allocation counter ----
// This executable interposes malloc and friends (ELF symbol preemption), so every heap
// allocation of the process is seen: operator new, Eigen's aligned_malloc and SuiteSparse's
// allocations alike. AddressSanitizer owns malloc, so its builds leave them alone.
#if !defined(__SANITIZE_ADDRESS__)
#define CHOREO_COUNTS_MALLOC 1
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t count, size_t size);
void* __libc_realloc(void* p, size_t size);
void* __libc_memalign(size_t alignment, size_t size);
void __libc_free(void* p);
}
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
void Count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace
extern "C" {
void* malloc(size_t size) {
  Count();
  return __libc_malloc(size);
}
void* calloc(size_t count, size_t size) {
  Count();
  return __libc_calloc(count, size);
}
void* realloc(void* p, size_t size) {
  Count();
  return __libc_realloc(p, size);
}
void* memalign(size_t alignment, size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(size_t alignment, size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, size_t alignment, size_t size) {
  Count();
  void* p = __libc_memalign(alignment, size);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) { __libc_free(p); }
}
#endif

namespace choreo::integrators {
namespace {

// x'' = −ω²x for `n` independent coordinates, with or without a Jacobian
class Oscillators final : public sdk::Simulator {
 public:
  Oscillators(int n, double omega, bool jacobian) : n_(n), omega_(omega), jacobian_(jacobian) {}
  sdk::StateLayout Layout() const override { return {n_, n_, 0}; }
  void Accelerations(const sdk::StepContext&, sdk::ConstStateView s, std::span<const double>,
                     std::span<double> a) override {
    for (int i = 0; i < n_; ++i) a[i] = -omega_ * omega_ * s.q[i];
  }
  bool Jacobian(const sdk::StepContext&, sdk::ConstStateView, std::span<const double>,
                sdk::SparseTriplets& dq, sdk::SparseTriplets& dv) override {
    if (!jacobian_) return false;
    dq.Clear(n_, n_);
    dv.Clear(n_, n_);
    for (int i = 0; i < n_; ++i) dq.Add(i, i, -omega_ * omega_);
    return true;
  }
  void Positions(sdk::ConstStateView, std::vector<glm::dvec3>& out) const override { out.clear(); }
  glm::dvec3 CenterOfMass(sdk::ConstStateView) const override { return {}; }

 private:
  int n_;
  double omega_;
  bool jacobian_;
};

class NullHost final : public sdk::Host {
 public:
  void Log(sdk::LogLevel, std::string_view) override {}
  sdk::GeometryService& Geometry() override { std::abort(); }
  uint64_t Seed() const override { return 0; }
  const std::string& Name() const override { return name_; }
  sdk::Object* Lookup(const sdk::ObjectRef&) override { return nullptr; }
  glm::dvec3 Gravity() const override { return {}; }
  double TimeStep() const override { return 0.0; }

 private:
  std::string name_ = "test";
};

ImplicitEulerSettings ImplicitParams(int max_fd) {
  ImplicitEulerSettings s;
  s.newton_iterations = 8;
  s.tolerance = 1e-13;
  s.max_fd_size = max_fd;
  return s;
}

struct OscState {
  std::vector<double> q{1.0}, v{0.0}, aux;
  sdk::StateView View() { return {q, v, aux}; }
};

constexpr double kOmega = 1.5;
constexpr double kH = 0.05;

double Energy(const OscState& r) { return r.v[0] * r.v[0] + kOmega * kOmega * r.q[0] * r.q[0]; }

TEST(ExplicitEuler, EnergyGrowsByExactlyOnePlusHSquaredOmegaSquaredPerStep) {
  NullHost host;
  ExplicitEuler euler({}, host);
  Oscillators sim(1, kOmega, false);
  OscState r;
  const double e0 = Energy(r);
  for (int n = 1; n <= 200; ++n) {
    ASSERT_TRUE(euler.Advance({}, sim, r.View(), {}, kH).ok());
    EXPECT_NEAR(Energy(r) / e0, std::pow(1 + kH * kH * kOmega * kOmega, n), 1e-11 * std::pow(1.03, n));
  }
  EXPECT_GT(Energy(r), 1.5 * e0);
}

TEST(SemiImplicitEuler, ConservesItsModifiedEnergyExactly) {
  NullHost host;
  SemiImplicitEuler euler({}, host);
  Oscillators sim(1, kOmega, false);
  OscState r;
  auto invariant = [&] { return Energy(r) - kH * kOmega * kOmega * r.q[0] * r.v[0]; };
  const double i0 = invariant();
  for (int n = 0; n < 10000; ++n) ASSERT_TRUE(euler.Advance({}, sim, r.View(), {}, kH).ok());
  EXPECT_NEAR(invariant(), i0, 1e-11);
}

TEST(ImplicitEuler, EnergyShrinksByExactlyOnePlusHSquaredOmegaSquaredPerStep) {
  NullHost host;
  ImplicitEuler euler(ImplicitParams(64), host);
  Oscillators sim(1, kOmega, true);
  OscState r;
  const double e0 = Energy(r);
  for (int n = 1; n <= 100; ++n) {
    ASSERT_TRUE(euler.Advance({}, sim, r.View(), {}, kH).ok());
    EXPECT_NEAR(Energy(r) / e0, std::pow(1 + kH * kH * kOmega * kOmega, -n), 1e-10);
  }
}

TEST(ImplicitEuler, FiniteDifferencesAgreeWithTheJacobian) {
  NullHost host;
  ImplicitEuler with_jacobian(ImplicitParams(64), host), with_fd(ImplicitParams(64), host);
  Oscillators analytic(3, kOmega, true), numeric(3, kOmega, false);
  OscState a, b;
  a.q = b.q = {1.0, -0.5, 0.25};
  a.v = b.v = {0.0, 0.3, -0.1};
  for (int n = 0; n < 50; ++n) {
    ASSERT_TRUE(with_jacobian.Advance({}, analytic, a.View(), {}, kH).ok());
    ASSERT_TRUE(with_fd.Advance({}, numeric, b.View(), {}, kH).ok());
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(a.q[i], b.q[i], 1e-8);
    EXPECT_NEAR(a.v[i], b.v[i], 1e-8);
  }
}

TEST(ImplicitEuler, RefusesLargeSystemsWithoutJacobian) {
  NullHost host;
  ImplicitEuler euler(ImplicitParams(8), host);
  Oscillators sim(9, kOmega, false);
  OscState r;
  r.q.assign(9, 1.0);
  r.v.assign(9, 0.0);
  sdk::Status s = euler.Advance({}, sim, r.View(), {}, kH);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("9 velocities and offers no Jacobian"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("Implement Simulator::Jacobian"), std::string::npos);
}

// ---- step reports and allocations ----

// a chain of n unit masses on linear anchor springs ω², joined by cubic springs κ·d³ (a
// Duffing chain): nonlinear for κ > 0, so one Newton iteration does not solve a stiff step. The
// Jacobian writes each diagonal entry in two parts (duplicates must be summed); `split` moves
// the anchor part to the end, which changes the triplet pattern.
class CubicChain final : public sdk::Simulator {
 public:
  CubicChain(int n, double omega, double kappa, bool jacobian)
      : n_(n), omega_(omega), kappa_(kappa), jacobian_(jacobian) {}
  bool split = false;
  sdk::StateLayout Layout() const override { return {n_, n_, 0}; }
  void Accelerations(const sdk::StepContext&, sdk::ConstStateView s, std::span<const double>,
                     std::span<double> a) override {
    for (int i = 0; i < n_; ++i) {
      const double left = i > 0 ? s.q[i] - s.q[i - 1] : 0.0;
      const double right = i + 1 < n_ ? s.q[i + 1] - s.q[i] : 0.0;
      a[i] = -omega_ * omega_ * s.q[i] - kappa_ * (left * left * left - right * right * right);
    }
  }
  bool Jacobian(const sdk::StepContext&, sdk::ConstStateView s, std::span<const double>,
                sdk::SparseTriplets& dq, sdk::SparseTriplets& dv) override {
    if (!jacobian_) return false;
    dq.Clear(n_, n_);
    dv.Clear(n_, n_);
    for (int i = 0; i < n_; ++i) {
      const double left = i > 0 ? s.q[i] - s.q[i - 1] : 0.0;
      const double right = i + 1 < n_ ? s.q[i + 1] - s.q[i] : 0.0;
      if (!split) dq.Add(i, i, -omega_ * omega_);
      dq.Add(i, i, -3.0 * kappa_ * (left * left + right * right));
      if (i > 0) dq.Add(i, i - 1, 3.0 * kappa_ * left * left);
      if (i + 1 < n_) dq.Add(i, i + 1, 3.0 * kappa_ * right * right);
    }
    if (split) {
      for (int i = 0; i < n_; ++i) dq.Add(i, i, -omega_ * omega_);
    }
    return true;
  }
  void Positions(sdk::ConstStateView, std::vector<glm::dvec3>& out) const override { out.clear(); }
  glm::dvec3 CenterOfMass(sdk::ConstStateView) const override { return {}; }

 private:
  int n_;
  double omega_, kappa_;
  bool jacobian_;
};

ImplicitEulerSettings ImplicitParams(int iterations, double tolerance) {
  ImplicitEulerSettings s = ImplicitParams(64);
  s.newton_iterations = iterations;
  s.tolerance = tolerance;
  return s;
}

struct ChainState {
  std::vector<double> q, v, aux;
  explicit ChainState(int n) : q(n), v(n, 0.0) {
    for (int i = 0; i < n; ++i) q[i] = std::sin(1.3 * i + 0.4);
  }
  sdk::StateView View() { return {q, v, aux}; }
};

TEST(ImplicitEuler, ReportsANewtonSolveThatStopsAboveItsTolerance) {
  NullHost host;
  // one iteration on a stiff nonlinear step cannot reach 1e-12
  ImplicitEuler euler(ImplicitParams(1, 1e-12), host);
  CubicChain sim(6, 2.0, 400.0, true);
  ChainState r(6);
  sdk::StepReport report;
  sdk::StepContext ctx;
  ctx.report = &report;
  ASSERT_TRUE(euler.Advance(ctx, sim, r.View(), {}, 0.05).ok());
  EXPECT_EQ(report.flags, sdk::StepReport::kNotConverged);
  EXPECT_EQ(report.newton_iterations, 1);
  EXPECT_EQ(report.max_iterations, 1);
  EXPECT_DOUBLE_EQ(report.tolerance, 1e-12);
  EXPECT_GT(report.max_residual, 1e-6) << "the residual after one iteration";
  // the same step with enough iterations converges, taking more than one
  ImplicitEuler patient(ImplicitParams(50, 1e-12), host);
  ChainState r2(6);
  sdk::StepReport ok_report;
  ctx.report = &ok_report;
  ASSERT_TRUE(patient.Advance(ctx, sim, r2.View(), {}, 0.05).ok());
  EXPECT_EQ(ok_report.flags, 0u);
  EXPECT_GT(ok_report.newton_iterations, 1);
  EXPECT_LE(ok_report.max_residual, 1e-12);
}

TEST(ImplicitEuler, ALinearStepConvergesInOneIterationWithItsJacobian) {
  NullHost host;
  for (bool jacobian : {true, false}) {
    ImplicitEuler euler(ImplicitParams(8, 1e-12), host);
    CubicChain sim(5, 3.0, 0.0, jacobian);
    ChainState r(5);
    for (int n = 0; n < 20; ++n) {
      sdk::StepReport report;
      sdk::StepContext ctx;
      ctx.report = &report;
      ASSERT_TRUE(euler.Advance(ctx, sim, r.View(), {}, kH).ok());
      EXPECT_EQ(report.flags, 0u) << "jacobian " << jacobian << " step " << n;
      // the exact Jacobian solves a linear step at once; a finite-difference one (relative
      // error ~1e-8) needs one more iteration to reach 1e-12
      EXPECT_EQ(report.newton_iterations, jacobian ? 1 : 2)
          << "jacobian " << jacobian << " step " << n;
      EXPECT_LE(report.max_residual, 1e-12);
    }
  }
}

TEST(ImplicitEuler, SparseSolveMatchesFiniteDifferencesAcrossAPatternChange) {
  NullHost host;
  ImplicitEuler sparse(ImplicitParams(30, 1e-13), host), dense(ImplicitParams(30, 1e-13), host);
  CubicChain analytic(8, 2.0, 5.0, true), numeric(8, 2.0, 5.0, false);
  ChainState a(8), b(8);
  for (int n = 0; n < 40; ++n) {
    analytic.split = n >= 20;  // same matrix, new triplet pattern
    ASSERT_TRUE(sparse.Advance({}, analytic, a.View(), {}, kH).ok());
    ASSERT_TRUE(dense.Advance({}, numeric, b.View(), {}, kH).ok());
  }
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(a.q[i], b.q[i], 1e-8);
    EXPECT_NEAR(a.v[i], b.v[i], 1e-8);
  }
}

#ifdef CHOREO_COUNTS_MALLOC
// heap allocations made by `steps` calls of Advance after three warm-up calls
long AllocationsPerSteps(ImplicitEuler& euler, sdk::Simulator& sim, ChainState& r, int steps) {
  for (int n = 0; n < 3; ++n) EXPECT_TRUE(euler.Advance({}, sim, r.View(), {}, kH).ok());
  g_allocations = 0;
  g_counting = true;
  for (int n = 0; n < steps; ++n) {
    if (!euler.Advance({}, sim, r.View(), {}, kH).ok()) break;
  }
  g_counting = false;
  return g_allocations.load();
}
#endif

TEST(ImplicitEuler, TheNewtonLoopAllocatesNothingAfterTheFirstSteps) {
#ifndef CHOREO_COUNTS_MALLOC
  GTEST_SKIP() << "AddressSanitizer owns malloc in this build; the release preset counts";
#else
  // the counter sees a plain allocation (so a zero below means something)
  g_allocations = 0;
  g_counting = true;
  auto* probe = new std::vector<double>(100);
  g_counting = false;
  delete probe;
  ASSERT_GE(g_allocations.load(), 2);
  NullHost host;
  // sparse path (KLU) and dense finite-difference path, several iterations per step
  ImplicitEuler sparse(ImplicitParams(20, 1e-13), host), dense(ImplicitParams(20, 1e-13), host);
  CubicChain analytic(40, 2.0, 50.0, true), numeric(12, 2.0, 50.0, false);
  ChainState a(40), b(12);
  EXPECT_EQ(AllocationsPerSteps(sparse, analytic, a, 50), 0);
  EXPECT_EQ(AllocationsPerSteps(dense, numeric, b, 50), 0);
#endif
}

// ---- velocity filters ----

// x'' = −1 on a ratchet: FilterVelocity clamps v ≥ 0, so x may never decrease
class Ratchet final : public sdk::Simulator {
 public:
  int filtered = 0;
  sdk::StateLayout Layout() const override { return {1, 1, 0}; }
  void Accelerations(const sdk::StepContext&, sdk::ConstStateView, std::span<const double>,
                     std::span<double> a) override {
    a[0] = -1.0;
  }
  void FilterVelocity(const sdk::StepContext&, std::span<const double>,
                      std::span<double> v) override {
    ++filtered;
    v[0] = std::max(v[0], 0.0);
  }
  void Positions(sdk::ConstStateView, std::vector<glm::dvec3>& out) const override { out.clear(); }
  glm::dvec3 CenterOfMass(sdk::ConstStateView) const override { return {}; }
};

template <class I>
void ExpectTheRatchetHolds(I&& integrator, const char* name) {
  Ratchet sim;
  OscState r;
  r.v = {0.2};
  double previous = r.q[0];
  for (int n = 0; n < 100; ++n) {
    ASSERT_TRUE(integrator.Advance({}, sim, r.View(), {}, kH).ok()) << name;
    ASSERT_GE(r.q[0], previous) << name << " moved backward at step " << n;
    previous = r.q[0];
  }
  EXPECT_GT(sim.filtered, 0) << name;
  EXPECT_GT(r.q[0], 1.0) << name << ": the forward motion is kept";
}

TEST(FilterVelocity, EveryIntegratorAppliesIt) {
  NullHost host;
  ExpectTheRatchetHolds(ExplicitEuler({}, host), "explicit_euler");
  ExpectTheRatchetHolds(SemiImplicitEuler({}, host), "semi_implicit_euler");
  ExpectTheRatchetHolds(VelocityVerlet({}, host), "velocity_verlet");
  ExpectTheRatchetHolds(Rk4({}, host), "rk4");
  ExpectTheRatchetHolds(ImplicitEuler(ImplicitParams(64), host), "implicit_euler");
}

TEST(FilterVelocity, Rk4FiltersEachStageAndTheResult) {
  NullHost host;
  Rk4 rk4({}, host);
  Ratchet sim;
  OscState r;
  r.v = {0.0};
  ASSERT_TRUE(rk4.Advance({}, sim, r.View(), {}, kH).ok());
  EXPECT_EQ(sim.filtered, 5);
  // every stage velocity is clamped to 0, so neither position nor velocity moves
  EXPECT_EQ(r.q[0], 1.0);
  EXPECT_EQ(r.v[0], 0.0);
}

// The global error of the oscillator at t = 1 s, measured against the exact solution
// x = cos ωt, v = −ω sin ωt, with the velocity error scaled by 1/ω so both terms are lengths.
double GlobalError(sdk::Integrator& integrator, double h) {
  Oscillators sim(1, kOmega, true);
  OscState r;
  const int steps = static_cast<int>(std::lround(1.0 / h));
  for (int n = 0; n < steps; ++n) {
    EXPECT_TRUE(integrator.Advance({}, sim, r.View(), {}, h).ok());
  }
  const double t = steps * h;
  return std::hypot(r.q[0] - std::cos(kOmega * t),
                    (r.v[0] + kOmega * std::sin(kOmega * t)) / kOmega);
}

// Halving the step divides a method of order p's global error by 2^p, so log2(e(h)/e(h/2))
// measures p. The steps are small enough for the leading term to dominate and large enough that
// RK4's error (~1e-9) stays well above rounding.
void ExpectMeasuredOrder(sdk::Integrator& integrator, const char* name) {
  constexpr double kCoarse = 0.02;
  const double coarse = GlobalError(integrator, kCoarse);
  const double fine = GlobalError(integrator, kCoarse / 2);
  const double measured = std::log2(coarse / fine);
  std::printf("%s: e(h) %.3e, e(h/2) %.3e, measured order %.3f\n", name, coarse, fine, measured);
  EXPECT_NEAR(measured, integrator.Order(), 0.3) << name << ": e(h) = " << coarse
                                                  << ", e(h/2) = " << fine;
  EXPECT_EQ(integrator.Order(), static_cast<int>(std::lround(measured))) << name;
}

TEST(Orders, MatchTheOrderMeasuredByHalvingTheStep) {
  NullHost host;
  ExplicitEuler explicit_euler({}, host);
  SemiImplicitEuler semi_implicit({}, host);
  VelocityVerlet verlet({}, host);
  Rk4 rk4({}, host);
  ImplicitEuler implicit_euler(ImplicitParams(64), host);
  ExpectMeasuredOrder(explicit_euler, "explicit_euler");
  ExpectMeasuredOrder(semi_implicit, "semi_implicit_euler");
  ExpectMeasuredOrder(verlet, "velocity_verlet");
  ExpectMeasuredOrder(rk4, "rk4");
  ExpectMeasuredOrder(implicit_euler, "implicit_euler");
  // symplecticity has its own measured test above (the modified energy is conserved exactly)
  EXPECT_TRUE(semi_implicit.Symplectic());
  EXPECT_TRUE(verlet.Symplectic());
  EXPECT_FALSE(rk4.Symplectic());
}

}  // namespace
}  // namespace choreo::integrators
