// Integrators against the exact discrete behaviour of each method on a harmonic oscillator:
// explicit Euler's energy grows by (1 + h²ω²) per step, backward Euler's shrinks by the same
// factor, symplectic Euler conserves v² + ω²x² − hω²xv exactly; implicit Euler's finite-difference
// path agrees with its Jacobian path and refuses systems that are too large.
#include "integrators.h"

#include <cmath>

#include <gtest/gtest.h>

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

TEST(Orders, AreDeclaredAsTheMethodsAre) {
  NullHost host;
  EXPECT_EQ(ExplicitEuler({}, host).Order(), 1);
  EXPECT_EQ(SemiImplicitEuler({}, host).Order(), 1);
  EXPECT_TRUE(SemiImplicitEuler({}, host).Symplectic());
  EXPECT_EQ(VelocityVerlet({}, host).Order(), 2);
  EXPECT_TRUE(VelocityVerlet({}, host).Symplectic());
  EXPECT_EQ(Rk4({}, host).Order(), 4);
  EXPECT_FALSE(Rk4({}, host).Symplectic());
}

}  // namespace
}  // namespace choreo::integrators
