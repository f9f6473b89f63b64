// The configuration manifold (manifold.h): Integrate and Difference are inverse on ball and free
// joints up to large angles, treat q and −q as one pose, agree with CharacterModel's methods, and
// carry ceres::Jet derivatives equal to finite differences (also at zero, where √ has none).
#include "choreo/sdk/manifold.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "choreo/sdk/character.h"
#include "test_characters.h"

#ifdef CHOREO_HAVE_CERES
#include <ceres/jet.h>
#endif

namespace choreo::sdk {
namespace {

using test_characters::Random;
using test_characters::State;
using test_characters::Step;
using test_characters::Tree;

// a free root, a ball joint under it and a hinge under that
CharacterModel BallAndFree() {
  CharacterModel m;
  m.name = "ball_and_free";
  const JointType types[] = {JointType::kFree, JointType::kBall, JointType::kRevolute};
  for (int b = 0; b < 3; ++b) {
    Body body;
    body.name = "b" + std::to_string(b);
    body.parent = b - 1;
    body.joint.type = types[b];
    body.joint.name = "j" + std::to_string(b);
    body.offset = Eigen::Vector3d(0.1, 0.0, 0.3);
    body.mass = 1.0;
    body.inertia = Eigen::Matrix3d::Identity() * 0.01;
    m.bodies.push_back(body);
  }
  EXPECT_TRUE(m.Validate().ok());
  return m;
}

TEST(ManifoldTest, IntegrateAndDifferenceAreInverseUpToLargeAngles) {
  const CharacterModel m = BallAndFree();
  ASSERT_EQ(m.nq, 12);
  ASSERT_EQ(m.nv, 10);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const State s = Random(m, static_cast<uint32_t>(trial) + 1);
    // rotations of up to 0.95 π per quaternion joint over dt
    std::vector<double> v(static_cast<size_t>(m.nv));
    for (double& x : v) x = u(rng);
    for (const int i0 : {3, 6}) {
      Eigen::Map<Eigen::Vector3d> w(v.data() + i0);
      w *= 0.95 * M_PI * std::abs(u(rng)) / w.norm() / 0.5;
    }
    const double dt = 0.5;
    std::vector<double> q1 = s.q, back(v.size());
    Integrate(m, q1.data(), v.data(), dt);
    Difference(m, s.q.data(), q1.data(), dt, back.data());
    for (size_t i = 0; i < v.size(); ++i)
      EXPECT_NEAR(back[i], v[i], 1e-10) << "trial " << trial << " velocity " << i;
    // the quaternions stay unit
    for (const int i0 : {3, 7}) {
      EXPECT_NEAR(Eigen::Map<const Eigen::Vector4d>(q1.data() + i0).norm(), 1.0, 1e-15);
    }
  }
}

TEST(ManifoldTest, DifferenceTakesTheShorterWayAndTreatsMinusQAsTheSamePose) {
  const CharacterModel m = BallAndFree();
  const State s0 = Random(m, 7), s1 = Random(m, 8);
  std::vector<double> v(static_cast<size_t>(m.nv)), v_neg(v.size());
  Difference(m, s0.q.data(), s1.q.data(), 1.0, v.data());
  std::vector<double> q1_neg = s1.q;
  for (const int i0 : {3, 7}) {
    for (int k = 0; k < 4; ++k) q1_neg[static_cast<size_t>(i0 + k)] *= -1.0;
  }
  Difference(m, s0.q.data(), q1_neg.data(), 1.0, v_neg.data());
  for (size_t i = 0; i < v.size(); ++i) EXPECT_NEAR(v[i], v_neg[i], 1e-14) << i;
  for (const int i0 : {3, 6}) {
    EXPECT_LE(Eigen::Map<const Eigen::Vector3d>(v.data() + i0).norm(), M_PI + 1e-12);
  }
  // ⊕ of the difference lands on q1's pose (a quaternion up to sign)
  std::vector<double> q = s0.q;
  Integrate(m, q.data(), v.data(), 1.0);
  for (const int i0 : {3, 7}) {
    const double dot = Eigen::Map<const Eigen::Vector4d>(q.data() + i0)
                           .dot(Eigen::Map<const Eigen::Vector4d>(s1.q.data() + i0));
    EXPECT_NEAR(std::abs(dot), 1.0, 1e-12);
  }
  for (const int i : {0, 1, 2, 11})
    EXPECT_NEAR(q[static_cast<size_t>(i)], s1.q[static_cast<size_t>(i)], 1e-14);
}

TEST(ManifoldTest, TheModelsMethodsAreTheDoubleInstantiation) {
  const CharacterModel m = Tree(JointType::kFree, 3);
  const State s = Random(m, 2), s1 = Random(m, 9);
  std::vector<double> a = s.q, b = s.q;
  Integrate(m, a.data(), s.v.data(), 0.01);
  m.Integrate(b.data(), s.v.data(), 0.01);
  EXPECT_EQ(a, b);
  std::vector<double> va(static_cast<size_t>(m.nv)), vb(va.size());
  Difference(m, s.q.data(), s1.q.data(), 0.01, va.data());
  m.Difference(s.q.data(), s1.q.data(), 0.01, vb.data());
  EXPECT_EQ(va, vb);
}

#ifdef CHOREO_HAVE_CERES
TEST(ManifoldTest, JetDerivativesOfIntegrateAndDifferenceMatchFiniteDifferences) {
  const CharacterModel m = Tree(JointType::kFree, 5);
  constexpr int N = 15;
  ASSERT_EQ(m.nv, N);
  using Jet = ceres::Jet<double, N>;
  const size_t nq = static_cast<size_t>(m.nq), nv = static_cast<size_t>(m.nv);
  const State s = Random(m, 6);
  const double dt = 0.3, h = 1e-6;
  // d(q ⊕ v·dt)/dv
  std::vector<Jet> q(nq), v(nv);
  for (size_t i = 0; i < nq; ++i) q[i] = Jet(s.q[i]);
  for (size_t i = 0; i < nv; ++i) v[i] = Jet(s.v[i], static_cast<int>(i));
  Integrate(m, q.data(), v.data(), dt);
  const std::vector<double> q1 = Step(m, s.q, s.v, dt);
  for (size_t c = 0; c < nv; ++c) {
    std::vector<double> vp = s.v, vm = s.v;
    vp[c] += h;
    vm[c] -= h;
    const std::vector<double> qp = Step(m, s.q, vp, dt), qm = Step(m, s.q, vm, dt);
    for (size_t r = 0; r < nq; ++r) {
      EXPECT_NEAR(q[r].a, q1[r], 1e-15);
      EXPECT_NEAR(q[r].v[static_cast<int>(c)], (qp[r] - qm[r]) / (2 * h), 1e-7)
          << "row " << r << " column " << c;
    }
  }
  // d(q1 ⊖ q0)/d(tangent of q1), with q1 ⊕ δ at δ = 0
  for (const bool same : {false, true}) {
    // same: q1 = q0, where both the exponential and the logarithm take their small-angle branch
    // and the derivative is exactly the identity
    const std::vector<double>& base = same ? s.q : q1;
    std::vector<Jet> qb(nq), d(nv), out(nv);
    std::vector<Jet> q0(nq);
    for (size_t i = 0; i < nq; ++i) {
      qb[i] = Jet(base[i]);
      q0[i] = Jet(s.q[i]);
    }
    for (size_t i = 0; i < nv; ++i) d[i] = Jet(0.0, static_cast<int>(i));
    Integrate(m, qb.data(), d.data(), 1.0);
    Difference(m, q0.data(), qb.data(), dt, out.data());
    for (size_t c = 0; c < nv; ++c) {
      std::vector<double> e(nv, 0.0), dp(nv), dm(nv);
      e[c] = 1.0;
      Difference(m, s.q.data(), Step(m, base, e, h).data(), dt, dp.data());
      Difference(m, s.q.data(), Step(m, base, e, -h).data(), dt, dm.data());
      for (size_t r = 0; r < nv; ++r) {
        const double jet = out[r].v[static_cast<int>(c)];
        ASSERT_TRUE(std::isfinite(jet));
        EXPECT_NEAR(jet, (dp[r] - dm[r]) / (2 * h), 1e-6) << "row " << r << " column " << c;
        if (same) {
          EXPECT_NEAR(jet, r == c ? 1.0 / dt : 0.0, 1e-12) << "row " << r << " column " << c;
        }
      }
    }
  }
}
#endif

}  // namespace
}  // namespace choreo::sdk
