// Spring chain: forces against closed forms, the Jacobian against finite differences, and the
// ground projection's invariants.
#include "spring_chain.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace choreo::particles {
namespace {

struct State {
  std::vector<double> q, v, aux;
  sdk::StateView View() { return {q, v, aux}; }
  sdk::ConstStateView Const() const { return sdk::ConstStateView(q, v, aux); }
};

State Initial(const SpringChain& chain) {
  State s;
  auto layout = chain.Layout();
  s.q.assign(layout.nq, 0.0);
  s.v.assign(layout.nv, 0.0);
  chain.InitState(s.View());
  return s;
}

TEST(SpringChain, TwoMassesOscillateAtTheClosedFormFrequency) {
  // relative coordinate of two equal masses: x'' = −(2k/m)·x, so ω = √(2k/m) = 4√2 rad/s here
  SpringChainSettings settings;
  settings.masses = 2;
  settings.mass = 0.5;
  settings.stiffness = 8.0;
  settings.damping = 0.0;
  settings.ground_contact = false;
  SpringChain chain(settings);
  State s = Initial(chain);
  const double rest = s.q[3] - s.q[0];
  s.q[3] += 0.01;  // stretch by 1 cm along x
  std::vector<double> a(6), commands(6, 0.0);
  sdk::StepContext ctx;
  ctx.gravity = {0, 0, 0};
  chain.Accelerations(ctx, s.Const(), commands, a);
  EXPECT_NEAR(a[0], 8.0 * 0.01 / 0.5, 1e-12);
  EXPECT_NEAR(a[3], -8.0 * 0.01 / 0.5, 1e-12);

  // The frequency itself: integrate (symplectic Euler, whose period error is O(h²), about 1e-8
  // here) and time the stretch's downward zero crossings, interpolated linearly.
  const double h = 1e-4;
  std::vector<double> crossings;
  double previous = s.q[3] - s.q[0] - rest;
  for (int k = 1; k <= 40000 && crossings.size() < 4; ++k) {
    chain.Accelerations(ctx, s.Const(), commands, a);
    for (int i = 0; i < 6; ++i) s.v[i] += h * a[i];
    for (int i = 0; i < 6; ++i) s.q[i] += h * s.v[i];
    const double stretch = s.q[3] - s.q[0] - rest;
    if (previous > 0.0 && stretch <= 0.0) {
      crossings.push_back(h * (k - 1 + previous / (previous - stretch)));
    }
    previous = stretch;
  }
  ASSERT_EQ(crossings.size(), 4u);
  const double period = (crossings[3] - crossings[0]) / 3.0;
  EXPECT_NEAR(period, 2.0 * M_PI / std::sqrt(2.0 * 8.0 / 0.5), 1e-5);
}

TEST(SpringChain, GravityAndExternalForceAddUp) {
  SpringChainSettings settings;
  settings.masses = 3;
  settings.mass = 2.0;
  SpringChain chain(settings);
  State s = Initial(chain);
  std::vector<double> a(9), commands(9, 0.0);
  commands[4] = 6.0;  // y force on the middle mass
  commands[5] = 6.0;  // and z: 6 N / 2 kg against gravity on the same axis
  sdk::StepContext ctx;
  chain.Accelerations(ctx, s.Const(), commands, a);
  EXPECT_DOUBLE_EQ(a[2], -9.81);        // gravity alone
  EXPECT_DOUBLE_EQ(a[4], 3.0);          // the force alone
  EXPECT_DOUBLE_EQ(a[5], -9.81 + 3.0);  // both on one axis: they add
}

TEST(SpringChain, JacobianMatchesFiniteDifferences) {
  SpringChainSettings settings;
  settings.masses = 4;
  settings.stiffness = 50.0;
  settings.damping = 0.7;
  settings.pinned = {0};
  SpringChain chain(settings);
  State s = Initial(chain);
  // a generic, non-degenerate state
  for (size_t i = 0; i < s.q.size(); ++i) {
    s.q[i] += 0.013 * std::sin(1.7 * i + 0.3);
    s.v[i] = 0.2 * std::cos(0.9 * i);
  }
  const int n = static_cast<int>(s.v.size());
  std::vector<double> commands(n, 0.0), a0(n), a1(n), a2(n);
  sdk::StepContext ctx;
  sdk::SparseTriplets dq, dv;
  ASSERT_TRUE(chain.Jacobian(ctx, s.Const(), commands, dq, dv));
  std::vector<double> Jq(n * n, 0.0), Jv(n * n, 0.0);
  for (size_t k = 0; k < dq.value.size(); ++k) Jq[dq.row[k] * n + dq.col[k]] += dq.value[k];
  for (size_t k = 0; k < dv.value.size(); ++k) Jv[dv.row[k] * n + dv.col[k]] += dv.value[k];
  const double h = 1e-6;
  for (int j = 0; j < n; ++j) {
    for (int wrt = 0; wrt < 2; ++wrt) {
      std::vector<double>& x = wrt == 0 ? s.q : s.v;
      const double keep = x[j];
      x[j] = keep + h;
      chain.Accelerations(ctx, s.Const(), commands, a1);
      x[j] = keep - h;
      chain.Accelerations(ctx, s.Const(), commands, a2);
      x[j] = keep;
      for (int i = 0; i < n; ++i) {
        const double fd = (a1[i] - a2[i]) / (2 * h);
        const double analytic = (wrt == 0 ? Jq : Jv)[i * n + j];
        EXPECT_NEAR(analytic, fd, 1e-5 * std::max(1.0, std::fabs(fd)))
            << (wrt == 0 ? "da/dq" : "da/dv") << " row " << i << " col " << j;
      }
    }
  }
}

// The message names the parameter, its value and what is wrong with it.
std::string ConstructionError(const SpringChainSettings& settings) {
  try {
    SpringChain chain(settings);
  } catch (const sdk::Error& e) {
    return e.what();
  }
  return "";
}

TEST(SpringChain, RejectsBadPinnedIndexAndZeroDirection) {
  SpringChainSettings settings;
  settings.masses = 3;
  settings.pinned = {0, 3};
  const std::string pinned = ConstructionError(settings);
  EXPECT_NE(pinned.find("parameter 'pinned'"), std::string::npos) << pinned;
  EXPECT_NE(pinned.find("is not a mass index in [0, 2]"), std::string::npos) << pinned;
  settings.pinned = {1.5};
  EXPECT_NE(ConstructionError(settings).find("parameter 'pinned'"), std::string::npos);
  settings.pinned = {0, 2};
  EXPECT_EQ(ConstructionError(settings), "");
  settings.direction = {0, 0, 0};
  const std::string direction = ConstructionError(settings);
  EXPECT_NE(direction.find("parameter 'direction'"), std::string::npos) << direction;
  EXPECT_NE(direction.find("must be a non-zero vector"), std::string::npos) << direction;
}

}  // namespace
}  // namespace choreo::particles
