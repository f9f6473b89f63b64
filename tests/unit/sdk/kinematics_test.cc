// The SDK's templated kinematics: Jacobians against finite differences and against ceres::Jet
// derivatives, momenta against the digest's homogeneous-matrix formula (001 §2, Appendix A).
#include <gtest/gtest.h>

#include <random>

#include "choreo/sdk/character.h"
#include "choreo/sdk/kinematics.h"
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

class KinematicsTest : public ::testing::TestWithParam<JointType> {};

TEST_P(KinematicsTest, PointAndBodyJacobiansMatchFiniteDifferences) {
  const CharacterModel m = Tree(GetParam(), 3);
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    const State s = Random(m, seed);
    Kinematics<double> kin, kp, km;
    ForwardKinematics(m, s.q.data(), kin);
    const double h = 1e-6;
    ForwardKinematics(m, Step(m, s.q, s.v, h).data(), kp);
    ForwardKinematics(m, Step(m, s.q, s.v, -h).data(), km);
    const Eigen::Map<const Eigen::VectorXd> v(s.v.data(), m.nv);
    std::vector<BodyVelocity<double>> vel;
    BodyVelocities(m, kin, s.v.data(), vel);
    for (int b = 0; b < static_cast<int>(m.bodies.size()); ++b) {
      const Eigen::Vector3d local(0.1, -0.2, 0.05);
      Eigen::Matrix<double, 3, Eigen::Dynamic> J;
      PointJacobian(m, kin, b, local, J);
      const Eigen::Vector3d fd = (PointPosition(kp, b, local) - PointPosition(km, b, local)) / (2 * h);
      EXPECT_LT((J * v - fd).norm(), 1e-6 * std::max(1.0, fd.norm())) << "body " << b;
      // angular rows: Ṙ Rᵀ = [ω]×
      Eigen::Matrix<double, 6, Eigen::Dynamic> JB;
      BodyJacobian(m, kin, b, JB);
      const Eigen::Matrix3d Rdot = (kp.body[b].R - km.body[b].R) / (2 * h);
      const Eigen::Matrix3d W = Rdot * kin.body[b].R.transpose();
      const Eigen::Vector3d omega_fd(W(2, 1), W(0, 2), W(1, 0));
      const Eigen::Matrix<double, 6, 1> bv = JB * v;
      EXPECT_LT((bv.head<3>() - omega_fd).norm(), 1e-6 * std::max(1.0, omega_fd.norm())) << "body " << b;
      EXPECT_LT((bv.head<3>() - vel[b].omega).norm(), 1e-12 * std::max(1.0, omega_fd.norm()));
      EXPECT_LT((bv.tail<3>() - vel[b].v).norm(), 1e-12 * std::max(1.0, vel[b].v.norm()));
    }
  }
}

TEST_P(KinematicsTest, MomentaMatchTheHomogeneousMassTensorFormula) {
  // digest 001 §2: L = Σ cr(W M Ẇᵀ) − m C × Ċ with M_b = [S c m; m cᵀ m], S = m c cᵀ + ½tr(I)1 − I,
  // Ẇ by central differences; P = m Ċ
  const CharacterModel m = Tree(GetParam(), 5);
  const double M = m.TotalMass();
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    const State s = Random(m, seed + 10);
    const double h = 1e-6;
    Kinematics<double> kin, kp, km;
    ForwardKinematics(m, s.q.data(), kin);
    ForwardKinematics(m, Step(m, s.q, s.v, h).data(), kp);
    ForwardKinematics(m, Step(m, s.q, s.v, -h).data(), km);
    std::vector<BodyVelocity<double>> vel;
    BodyVelocities(m, kin, s.v.data(), vel);
    const Eigen::Vector3d C = CenterOfMass(m, kin);
    const Eigen::Vector3d Cdot = (CenterOfMass(m, kp) - CenterOfMass(m, km)) / (2 * h);
    Eigen::Vector3d L = -M * C.cross(Cdot);
    for (size_t b = 0; b < m.bodies.size(); ++b) {
      const Body& body = m.bodies[b];
      auto W = [](const Pose<double>& p) {
        Eigen::Matrix4d w = Eigen::Matrix4d::Identity();
        w.topLeftCorner<3, 3>() = p.R;
        w.topRightCorner<3, 1>() = p.p;
        return w;
      };
      Eigen::Matrix4d Mb;
      Mb.topLeftCorner<3, 3>() = body.mass * body.com * body.com.transpose() +
                                 0.5 * body.inertia.trace() * Eigen::Matrix3d::Identity() - body.inertia;
      Mb.topRightCorner<3, 1>() = body.mass * body.com;
      Mb.bottomLeftCorner<1, 3>() = body.mass * body.com.transpose();
      Mb(3, 3) = body.mass;
      const Eigen::Matrix4d Wdot = (W(kp.body[b]) - W(km.body[b])) / (2 * h);
      const Eigen::Matrix4d A = W(kin.body[b]) * Mb * Wdot.transpose();
      L += Eigen::Vector3d(A(1, 2) - A(2, 1), A(2, 0) - A(0, 2), A(0, 1) - A(1, 0));
    }
    const Eigen::Vector3d L_sdk = AngularMomentum(m, kin, vel);
    const Eigen::Vector3d P_sdk = LinearMomentum(m, kin, vel);
    EXPECT_LT((L_sdk - L).norm(), 1e-6 * std::max(1.0, L.norm())) << L_sdk.transpose() << " vs " << L.transpose();
    EXPECT_LT((P_sdk - M * Cdot).norm(), 1e-6 * std::max(1.0, P_sdk.norm()));
    // and the same through the one-call summary the probes use
    const MomentumSummary sum = ComputeMomentum(m, s.q.data(), s.v.data());
    EXPECT_EQ(sum.angular, L_sdk);
    EXPECT_EQ(sum.center_of_mass, C);
  }
}

INSTANTIATE_TEST_SUITE_P(Roots, KinematicsTest,
                         ::testing::Values(JointType::kFree, JointType::kFreeEuler, JointType::kFixed),
                         [](const auto& info) {
                           switch (info.param) {
                             case JointType::kFree: return std::string("Free");
                             case JointType::kFreeEuler: return std::string("FreeEuler");
                             default: return std::string("Fixed");
                           }
                         });

TEST(KinematicsTest, ManifoldIntegrateAndDifferenceAreInverse) {
  const CharacterModel m = Tree(JointType::kFree, 7);
  const State s = Random(m, 3);
  std::vector<double> q1 = Step(m, s.q, s.v, 0.01), v(static_cast<size_t>(m.nv));
  m.Difference(s.q.data(), q1.data(), 0.01, v.data());
  for (int i = 0; i < m.nv; ++i) EXPECT_NEAR(v[i], s.v[i], 1e-10) << i;
}

#ifdef CHOREO_HAVE_CERES
// Jets: one derivative direction per coordinate of a model with nq == nv (euler, revolute,
// prismatic joints and a free_euler root), so dx/dq is the Jacobian itself
TEST(KinematicsTest, JetDerivativesEqualTheJacobians) {
  const CharacterModel m = Tree(JointType::kFreeEuler, 11);
  ASSERT_EQ(m.nq, 16);  // 6 + 1 + 3 + 4 (ball) + 1 + 0 + 1: the ball breaks nq == nv
  // replace the ball joint by euler3 so that nq == nv
  CharacterModel e = m;
  e.bodies[3].joint.type = JointType::kEuler3;
  ASSERT_TRUE(e.Validate().ok());
  ASSERT_EQ(e.nq, e.nv);
  constexpr int N = 15;
  ASSERT_EQ(e.nv, N);
  using Jet = ceres::Jet<double, N>;
  const State s = Random(e, 4);
  std::vector<Jet> qj(static_cast<size_t>(N));
  for (int i = 0; i < N; ++i) qj[static_cast<size_t>(i)] = Jet(s.q[static_cast<size_t>(i)], i);
  Kinematics<Jet> kj;
  ForwardKinematics(e, qj.data(), kj);
  Kinematics<double> kd;
  ForwardKinematics(e, s.q.data(), kd);
  for (int b = 0; b < static_cast<int>(e.bodies.size()); ++b) {
    const Eigen::Vector3d local(0.2, 0.1, -0.1);
    const Vector3T<Jet> x = PointPosition(kj, b, local);
    Eigen::Matrix<double, 3, Eigen::Dynamic> J;
    PointJacobian(e, kd, b, local, J);
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(x[r].a, PointPosition(kd, b, local)[r], 1e-15);
      for (int c = 0; c < N; ++c) EXPECT_NEAR(x[r].v[c], J(r, c), 1e-12) << "body " << b << " row " << r << " col " << c;
    }
  }
  // centre of mass: dC/dq = Σ m_b J_b(com_b) / M, and Jets carry through the momenta too
  const Vector3T<Jet> C = CenterOfMass(e, kj);
  Eigen::Matrix<double, 3, Eigen::Dynamic> Jc = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, N), Jb;
  for (int b = 0; b < static_cast<int>(e.bodies.size()); ++b) {
    PointJacobian(e, kd, b, e.bodies[b].com, Jb);
    Jc += e.bodies[b].mass * Jb;
  }
  Jc /= e.TotalMass();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < N; ++c) EXPECT_NEAR(C[r].v[c], Jc(r, c), 1e-12);
  }
  std::vector<Jet> vj(static_cast<size_t>(N));
  for (int i = 0; i < N; ++i) vj[static_cast<size_t>(i)] = Jet(s.v[static_cast<size_t>(i)]);
  std::vector<BodyVelocity<Jet>> velj;
  BodyVelocities(e, kj, vj.data(), velj);
  const Vector3T<Jet> L = AngularMomentum(e, kj, velj);
  std::vector<BodyVelocity<double>> veld;
  BodyVelocities(e, kd, s.v.data(), veld);
  const Eigen::Vector3d Ld = AngularMomentum(e, kd, veld);
  // the Jet's derivative of L along q_c against a central difference
  for (int c = 0; c < N; ++c) {
    std::vector<double> qp = s.q, qm = s.q;
    const double h = 1e-6;
    qp[static_cast<size_t>(c)] += h;
    qm[static_cast<size_t>(c)] -= h;
    const Eigen::Vector3d fd =
        (ComputeMomentum(e, qp.data(), s.v.data()).angular - ComputeMomentum(e, qm.data(), s.v.data()).angular) / (2 * h);
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(L[r].a, Ld[r], 1e-12);
      EXPECT_NEAR(L[r].v[c], fd[r], 1e-6 * std::max(1.0, std::abs(fd[r])));
    }
  }
}
#endif

}  // namespace
}  // namespace choreo::sdk
