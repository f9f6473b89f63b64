// The antagonistic actuator's algebra and shape functions against digest 002: CT-01 (torque law,
// gain solver, isoangle invariance, PD map), the root counts and isoangle crossing of CT-07, the
// straight-path closed forms of CT-08a and CT-09, CT-15 (Hermite and quaternion progress), and
// the ball-joint map of G5 (a torque on the rotation vector does the same work on ω).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../dofs.h"
#include "../gains.h"
#include "../shape.h"
#include "choreo/sdk/character.h"

namespace choreo::antagonistic {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kMgr = 5.0 * 9.81 * 0.3;  // rig P: 14.715 N·m
const SetPoints kRigP{-3.5, 3.5};

double Gravity(double phi) { return -kMgr * std::sin(phi); }

TEST(Algebra, CT01SolverIsoanglePdMap) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int infeasible_seen = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const SetPoints s{-4.0 + 2.0 * unit(rng), 2.0 + 2.0 * unit(rng)};
    const double target = s.low + (s.high - s.low) * (0.02 + 0.96 * unit(rng));
    const double external = -50.0 + 100.0 * unit(rng);
    const double kmin = MinimumTension(s, target, external);
    const double tension = kmin * (1.0 + 3.0 * unit(rng)) + 1e-3;
    const GainSolution sol = SolveGains(s, target, tension, external);
    // (a) K, (b) equilibrium at θ*, (c) positive quadrant
    EXPECT_NEAR(sol.gains.Tension(), tension, 1e-12 * tension);
    EXPECT_NEAR(SpringTorque(sol.gains, s, target), -external, 1e-9 * tension);
    ASSERT_TRUE(sol.feasible);
    EXPECT_GE(sol.gains.low, 0.0);
    EXPECT_GE(sol.gains.high, 0.0);
    if (kmin > 1e-6) {
      const GainSolution below = SolveGains(s, target, 0.9 * kmin, external);
      EXPECT_FALSE(below.feasible);
      EXPECT_NEAR(below.minimum_tension, kmin, 1e-12 * kmin);
      ++infeasible_seen;
    }
    // (d) along the isoangle line the torque at θ* does not change
    const double delta = 10.0 * unit(rng);
    const double sigma = IsoangleSlope(s, target);
    const Gains moved{sol.gains.low + delta, sol.gains.high + sigma * delta};
    EXPECT_NEAR(SpringTorque(moved, s, target), SpringTorque(sol.gains, s, target),
                1e-12 * moved.Tension() * (s.high - s.low));
    const Gains changed = ChangeTensionAtAngle(sol.gains, s, target, 3.0 * tension);
    EXPECT_NEAR(changed.Tension(), 3.0 * tension, 1e-12 * tension);
    EXPECT_NEAR(SpringTorque(changed, s, target), -external, 1e-9 * tension);
    // (e) PD ↔ antagonistic round trip, 0 < k_L, k_H < k_s for an interior set point
    const PdGains pd = ToPd(sol.gains, s);
    const Gains back = FromPd(s, pd.stiffness, pd.set_point);
    EXPECT_NEAR(back.low, sol.gains.low, 1e-12 * tension);
    EXPECT_NEAR(back.high, sol.gains.high, 1e-12 * tension);
    const Gains twin = FromPd(s, tension, target);
    EXPECT_GT(twin.low, 0.0);
    EXPECT_LT(twin.low, tension);
    EXPECT_GT(twin.high, 0.0);
    EXPECT_LT(twin.high, tension);
    // (f) E = 0: the equilibrium is the gain-weighted mean of the set points
    EXPECT_NEAR(Equilibrium(sol.gains, s, 0.0),
                (sol.gains.low * s.low + sol.gains.high * s.high) / tension, 1e-12);
    EXPECT_NEAR(Equilibrium(sol.gains, s, external), target, 1e-12 * (1.0 + std::abs(target)));
  }
  EXPECT_GT(infeasible_seen, 100);
  // the digest's example: rig P horizontal, set points ±3.5
  EXPECT_NEAR(MinimumTension(kRigP, 90.0 * kDeg, Gravity(90.0 * kDeg)), 7.63, 0.005);
}

TEST(Algebra, CT07RootsAndCrossing) {
  const double phi = 150.0 * kDeg;
  const double kstar = -kMgr * std::cos(phi);
  EXPECT_NEAR(kstar, 12.744, 0.001);
  const GainSolution low = SolveGains(kRigP, phi, 0.8 * kstar, Gravity(phi));
  EXPECT_NEAR(low.gains.low, 0.233, 0.001);
  EXPECT_NEAR(low.gains.high, 9.961, 0.001);
  const GainSolution high = SolveGains(kRigP, phi, 1.2 * kstar, Gravity(phi));
  EXPECT_EQ(CountEquilibria(low.gains, kRigP, Gravity, -M_PI, M_PI), 2);
  EXPECT_EQ(CountEquilibria(high.gains, kRigP, Gravity, -M_PI, M_PI), 1);
  // above m g r the spring line crosses the sine once, whatever the target
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (int i = 0; i < 200; ++i) {
    const double target = angle(rng);
    const GainSolution s = SolveGains(kRigP, target, 1.01 * kMgr, Gravity(target));
    ASSERT_TRUE(s.feasible);
    EXPECT_EQ(CountEquilibria(s.gains, kRigP, Gravity, -M_PI, M_PI), 1) << target;
  }
  // the isoangle lines of 120° and 170° cross where K = 11.68 < m g r
  const double a = 120.0 * kDeg, b = 170.0 * kDeg;
  const double sa = IsoangleSlope(kRigP, a), sb = IsoangleSlope(kRigP, b);
  const double ia = -Gravity(a) / (kRigP.high - a), ib = -Gravity(b) / (kRigP.high - b);
  // k_H = σ k_L − E/(θ_H − θ): equal at k_L = (ib − ia)/(sa − sb)
  const double kl = (ib - ia) / (sa - sb);
  const double kh = sa * kl + ia;
  EXPECT_NEAR(kl + kh, 11.68, 0.01);
  EXPECT_NEAR(kl, 0.52, 0.01);
  EXPECT_LT(kl + kh, kMgr);
}

TEST(Algebra, CT08aConstantStiffnessPathIsLinear) {
  // E = 0, slope −1 from (L1, H1): θ_eq is linear in the distance travelled (eq. 22)
  const Gains start{700.0, 300.0}, end{200.0, 800.0};
  const double t0 = Equilibrium(start, kRigP, 0.0), t1 = Equilibrium(end, kRigP, 0.0);
  double worst = 0.0;
  for (int i = 0; i <= 100; ++i) {
    const double u = i / 100.0;
    const Gains g{start.low + u * (end.low - start.low), start.high + u * (end.high - start.high)};
    worst = std::max(worst, std::abs(Equilibrium(g, kRigP, 0.0) - (t0 + u * (t1 - t0))));
  }
  EXPECT_LE(worst, 1e-12);
}

TEST(Algebra, CT09TensionWarpsTheStraightPath) {
  // (0°, K0) → (90°, K1) with E = 0, gains interpolated on the line between the two solutions
  const double expected_down[3] = {6.923, 18.000, 38.571},
               expected_up[3] = {51.429, 72.000, 83.077};
  for (int dir = 0; dir < 2; ++dir) {
    const double k0 = dir == 0 ? 2000.0 : 500.0, k1 = dir == 0 ? 500.0 : 2000.0;
    const Gains g0 = SolveGains(kRigP, 0.0, k0, 0.0).gains;
    const Gains g1 = SolveGains(kRigP, 90.0 * kDeg, k1, 0.0).gains;
    for (int i = 0; i < 3; ++i) {
      const double u = 0.25 * (i + 1);
      const Gains g{g0.low + u * (g1.low - g0.low), g0.high + u * (g1.high - g0.high)};
      const double theta = Equilibrium(g, kRigP, 0.0);
      EXPECT_NEAR(theta, StraightPathAngle(0.0, k0, 90.0 * kDeg, k1, u), 1e-9);
      EXPECT_NEAR(theta / kDeg, (dir == 0 ? expected_down : expected_up)[i], 5e-4);
    }
  }
}

TEST(Shape, CT15HermiteAndQuaternionProgress) {
  for (double m0 : {-2.0, 0.0, 0.5, 1.0, 3.0}) {
    for (double m1 : {-1.5, 0.0, 1.0, 2.0}) {
      EXPECT_EQ(Hermite(0.0, m0, m1), 0.0);
      EXPECT_NEAR(Hermite(1.0, m0, m1), 1.0, 1e-12);
      EXPECT_NEAR(HermiteSlope(0.0, m0, m1), m0, 1e-12);
      EXPECT_NEAR(HermiteSlope(1.0, m0, m1), m1, 1e-12);
      // the slope is the derivative of the value
      const double u = 0.37, h = 1e-6;
      EXPECT_NEAR(HermiteSlope(u, m0, m1),
                  (Hermite(u + h, m0, m1) - Hermite(u - h, m0, m1)) / (2 * h), 1e-8);
    }
  }
  for (double u = 0.0; u <= 1.0; u += 0.05) {
    EXPECT_NEAR(Hermite(u, 0.0, 0.0), 3 * u * u - 2 * u * u * u, 1e-12);
    EXPECT_NEAR(Hermite(u, 1.0, 1.0), u, 1e-12);
  }
  EXPECT_LT(Hermite(0.05, -2.0, 0.0), 0.0);  // recoil
  EXPECT_GT(Hermite(0.95, 0.0, -2.0), 1.0);  // overshoot
  EXPECT_EQ(Progress(Transition::kStep, 0, 0, TimeWarp::kNone, 0, 0.0), 1.0);
  EXPECT_NEAR(Progress(Transition::kLinear, 0, 0, TimeWarp::kExponential, 2.0, 0.5),
              std::expm1(1.0) / std::expm1(2.0), 1e-15);
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int tested = 0;
  while (tested < 300) {
    Eigen::Quaterniond q0(normal(rng), normal(rng), normal(rng), normal(rng));
    q0.normalize();
    const Eigen::Vector3d axis =
        Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    const double omega = 80.0 * kDeg * unit(rng);  // Ω ≤ 80°: the rotation between is 2Ω
    const Eigen::Quaterniond q1 = q0 * Eigen::Quaterniond(Eigen::AngleAxisd(2.0 * omega, axis));
    const double p = unit(rng);
    const double pp = QuaternionProgress(q0, q1, p);
    Eigen::Quaterniond blend;
    blend.coeffs() = (1.0 - pp) * q0.coeffs() + pp * q1.coeffs();
    blend.normalize();
    const Eigen::Quaterniond slerp = q0.slerp(p, q1);
    EXPECT_NEAR(std::abs(blend.coeffs().dot(slerp.coeffs())), 1.0, 1e-12);
    EXPECT_LT((blend.coeffs() - slerp.coeffs()).norm(), 1e-12);
    ++tested;
  }
}

TEST(Dofs, BallJointTorqueDoesTheWorkOfItsRotationVector) {
  // a ball joint's DOFs are the rotation-vector components: a torque τ_θ on φ applied as
  // J_r⁻ᵀτ_θ on ω does the power τ_θ·φ̇; a load E_ω seen on φ is J_rᵀE_ω
  sdk::CharacterModel m;
  m.name = "ball";
  sdk::Body b;
  b.name = "link";
  b.joint.name = "shoulder";
  b.joint.type = sdk::JointType::kBall;
  b.mass = 1.0;
  b.inertia = Eigen::Matrix3d::Identity() * 0.01;
  m.bodies.push_back(b);
  ASSERT_TRUE(m.Validate().ok());
  const DofMap map(m, "shoulder", "test");
  ASSERT_EQ(map.size(), 3u);
  EXPECT_EQ(map.dofs()[1].name, "shoulder:y");
  const Eigen::Vector3d phi(0.4, -0.7, 0.9);
  double theta[3] = {phi.x(), phi.y(), phi.z()}, q[4] = {1, 0, 0, 0};
  map.SetAngles(theta, q);
  double back[3], rate[3];
  const double w[3] = {0.3, -0.2, 0.5};
  map.Angles(q, w, back, rate);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], theta[k], 1e-12);
  // φ̇ from finite differences of log(q ⊕ ω h)
  double q2[4] = {q[0], q[1], q[2], q[3]};
  m.Integrate(q2, w, 1e-7);
  double ahead[3], unused[3];
  map.Angles(q2, nullptr, ahead, unused);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(rate[k], (ahead[k] - theta[k]) / 1e-7, 1e-5);
  const double torque[3] = {1.0, 2.0, -0.5};
  double tau[3] = {0, 0, 0};
  map.AddTorques(q, torque, tau);
  const double power_theta = torque[0] * rate[0] + torque[1] * rate[1] + torque[2] * rate[2];
  const double power_omega = tau[0] * w[0] + tau[1] * w[1] + tau[2] * w[2];
  EXPECT_NEAR(power_theta, power_omega, 1e-12);
  double e[3];
  map.LoadsOnDofs(q, tau, e);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(e[k], torque[k], 1e-12);
  // bad names name the joint and what is allowed
  try {
    DofMap bad(m, "shoulder:q", "actuator 'a'");
    FAIL();
  } catch (const sdk::Error& err) {
    EXPECT_NE(std::string(err.what()).find(":x, :y, :z"), std::string::npos) << err.what();
  }
  try {
    DofMap bad(m, "elbow", "actuator 'a'");
    FAIL();
  } catch (const sdk::Error& err) {
    EXPECT_NE(std::string(err.what()).find("'elbow' is not a joint"), std::string::npos);
    EXPECT_NE(std::string(err.what()).find("allowed: shoulder"), std::string::npos);
  }
}

}  // namespace
}  // namespace choreo::antagonistic
