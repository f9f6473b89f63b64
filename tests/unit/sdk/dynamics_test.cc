// The SDK's dynamics (dynamics.h) against answers that do not use its recursions: the kinetic
// energy and the Newton-Euler equations of every body from the kinematics, the potential energy
// by finite differences through Integrate, the momenta of kinematics.h, a hinge's inertia about
// its axis; and ceres::Jet derivatives of inverse dynamics against finite differences.
#include "choreo/sdk/dynamics.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "choreo/sdk/character.h"
#include "choreo/sdk/force_source.h"
#include "choreo/sdk/kinematics.h"
#include "test_characters.h"

#ifdef CHOREO_HAVE_CERES
#include <ceres/jet.h>

#include "choreo/sdk/dynamics_impl.h"
#include "choreo/sdk/manifold.h"
#endif

namespace choreo::sdk {
namespace {

using test_characters::Random;
using test_characters::State;
using test_characters::Step;
using test_characters::Tree;

const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);

// the tree of every joint type, with armature on the hinge and the ball joint
CharacterModel Model(JointType root, uint32_t seed) {
  CharacterModel m = Tree(root, seed);
  m.bodies[1].joint.armature = 0.02;
  m.bodies[3].joint.armature = 0.05;
  EXPECT_TRUE(m.Validate().ok());
  return m;
}

std::vector<double> RandomVector(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> x(static_cast<size_t>(n));
  for (double& e : x) e = normal(rng);
  return x;
}

// Σ ½ m |ċ|² + ½ ωᵀ R I Rᵀ ω + ½ armature v², from the kinematics alone
double KineticEnergy(const CharacterModel& m, const std::vector<double>& q,
                     const std::vector<double>& v) {
  Kinematics<double> kin;
  ForwardKinematics(m, q.data(), kin);
  std::vector<BodyVelocity<double>> vel;
  BodyVelocities(m, kin, v.data(), vel);
  double e = 0.0;
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    const Body& body = m.bodies[b];
    const Eigen::Matrix3d& R = kin.body[b].R;
    const Eigen::Vector3d cdot = vel[b].v + vel[b].omega.cross(R * body.com);
    e += 0.5 * body.mass * cdot.squaredNorm();
    e += 0.5 * vel[b].omega.dot(R * body.inertia * R.transpose() * vel[b].omega);
    for (int k = 0; k < JointNv(body.joint.type); ++k) {
      const double vi = v[static_cast<size_t>(m.v_index[b] + k)];
      e += 0.5 * body.joint.armature * vi * vi;
    }
  }
  return e;
}

// V = −Σ m gravity·c
double PotentialEnergy(const CharacterModel& m, const std::vector<double>& q) {
  Kinematics<double> kin;
  ForwardKinematics(m, q.data(), kin);
  double V = 0.0;
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    V -= m.bodies[b].mass * kGravity.dot(PointPosition(kin, static_cast<int>(b), m.bodies[b].com));
  }
  return V;
}

class DynamicsTest : public ::testing::TestWithParam<JointType> {};

TEST_P(DynamicsTest, MassMatrixIsSymmetricPositiveDefiniteAndGivesTheKineticEnergy) {
  const CharacterModel m = Model(GetParam(), 3);
  DynamicsWorkspace<double> ws;  // reused across states, as a simulator would
  MatrixXT<double> H;
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    const State s = Random(m, seed);
    MassMatrix(m, s.q.data(), ws, H);
    ASSERT_EQ(H.rows(), m.nv);
    ASSERT_EQ(H.cols(), m.nv);
    EXPECT_EQ(H, H.transpose());  // exactly: only one triangle is computed
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H).eigenvalues().minCoeff(), 1e-6);
    const Eigen::Map<const Eigen::VectorXd> v(s.v.data(), m.nv);
    const double e = KineticEnergy(m, s.q, s.v);
    EXPECT_NEAR(0.5 * v.dot(H * v), e, 1e-12 * e) << "seed " << seed;
    EXPECT_EQ(MassMatrix(m, s.q.data()), H);  // the value form is the same computation
  }
}

// τ = Σ_b J_cᵀ m (c̈ − g) + J_ωᵀ (I α + ω × I ω) + armature·q̈ − Σ Jᵀ f_ext (Kane's equations),
// with every body's accelerations differenced along the trajectory through (q, v) with q̈
TEST_P(DynamicsTest, InverseDynamicsMatchesNewtonEulerOfEveryBodyFromTheKinematics) {
  const CharacterModel m = Model(GetParam(), 5);
  const size_t nv = static_cast<size_t>(m.nv);
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    const State s = Random(m, seed + 20);
    const std::vector<double> qdd = RandomVector(m.nv, seed + 40);
    const std::vector<ExternalForce<double>> ext = {
        {4, Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(3.0, -2.0, 5.0),
         Eigen::Vector3d(0.5, 0.0, -1.0)},
        {0, Eigen::Vector3d(-0.1, 0.0, 0.3), Eigen::Vector3d(0.0, 1.0, 0.0),
         Eigen::Vector3d::Zero()}};
    const Eigen::VectorXd tau =
        InverseDynamics(m, s.q.data(), s.v.data(), qdd.data(), kGravity, ext);

    // kinematics at t on q(t) = q ⊕ (t v + ½ t² q̈), v(t) = v + t q̈ (both good to O(t³))
    struct Sample {
      Kinematics<double> kin;
      std::vector<BodyVelocity<double>> vel;
    };
    auto at = [&](double t) {
      std::vector<double> d(nv), vt(nv), q = s.q;
      for (size_t i = 0; i < nv; ++i) {
        d[i] = t * s.v[i] + 0.5 * t * t * qdd[i];
        vt[i] = s.v[i] + t * qdd[i];
      }
      m.Integrate(q.data(), d.data(), 1.0);
      Sample out;
      ForwardKinematics(m, q.data(), out.kin);
      BodyVelocities(m, out.kin, vt.data(), out.vel);
      return out;
    };
    const double h = 1e-4;
    const Sample s0 = at(0.0), sp = at(h), sm = at(-h);
    auto com_velocity = [&](const Sample& x, size_t b) {
      return Eigen::Vector3d(x.vel[b].v + x.vel[b].omega.cross(x.kin.body[b].R * m.bodies[b].com));
    };
    Eigen::VectorXd expected(m.nv);
    for (size_t i = 0; i < nv; ++i) expected[static_cast<Eigen::Index>(i)] = 0.0;
    Eigen::Matrix<double, 3, Eigen::Dynamic> Jc;
    Eigen::Matrix<double, 6, Eigen::Dynamic> JB;
    for (size_t b = 0; b < m.bodies.size(); ++b) {
      const Body& body = m.bodies[b];
      const Eigen::Matrix3d& R = s0.kin.body[b].R;
      const Eigen::Matrix3d Iw = R * body.inertia * R.transpose();
      const Eigen::Vector3d& w = s0.vel[b].omega;
      const Eigen::Vector3d a_c = (com_velocity(sp, b) - com_velocity(sm, b)) / (2 * h);
      const Eigen::Vector3d alpha = (sp.vel[b].omega - sm.vel[b].omega) / (2 * h);
      PointJacobian(m, s0.kin, static_cast<int>(b), body.com, Jc);
      BodyJacobian(m, s0.kin, static_cast<int>(b), JB);
      expected += Jc.transpose() * (body.mass * (a_c - kGravity));
      expected += JB.topRows<3>().transpose() * (Iw * alpha + w.cross(Iw * w));
      for (int k = 0; k < JointNv(body.joint.type); ++k) {
        const int i = m.v_index[b] + k;
        expected[i] += body.joint.armature * qdd[static_cast<size_t>(i)];
      }
    }
    for (const ExternalForce<double>& e : ext) {
      const Pose<double>& pose = s0.kin.body[static_cast<size_t>(e.body)];
      PointJacobian(m, s0.kin, e.body, pose.R.transpose() * (e.point - pose.p), Jc);
      BodyJacobian(m, s0.kin, e.body, JB);
      expected -= Jc.transpose() * e.force + JB.topRows<3>().transpose() * e.torque;
    }
    EXPECT_LT((tau - expected).norm(), 1e-7 * std::max(1.0, tau.norm())) << "seed " << seed << "\n"
                                                                         << tau.transpose() << "\n"
                                                                         << expected.transpose();

    // and the pieces: H q̈ + bias = τ, bias at v = 0 is gravity alone
    const Eigen::Map<const Eigen::VectorXd> a(qdd.data(), m.nv);
    const Eigen::VectorXd bias = BiasForces(m, s.q.data(), s.v.data(), kGravity);
    const Eigen::VectorXd tau_free =
        InverseDynamics(m, s.q.data(), s.v.data(), qdd.data(), kGravity);
    EXPECT_LT((MassMatrix(m, s.q.data()) * a + bias - tau_free).norm(),
              1e-12 * std::max(1.0, tau_free.norm()));
    const std::vector<double> zero(nv, 0.0);
    const Eigen::VectorXd g = GeneralizedGravity(m, s.q.data(), kGravity);
    EXPECT_LT((BiasForces(m, s.q.data(), zero.data(), kGravity) - g).norm(),
              1e-14 * std::max(1.0, g.norm()));
  }
}

TEST_P(DynamicsTest, GeneralizedGravityIsTheGradientOfThePotentialEnergy) {
  const CharacterModel m = Model(GetParam(), 7);
  DynamicsWorkspace<double> ws;
  std::vector<double> g(static_cast<size_t>(m.nv));
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    const State s = Random(m, seed + 60);
    GeneralizedGravity(m, s.q.data(), kGravity, ws, g.data());
    for (int i = 0; i < m.nv; ++i) {
      // V along the tangent direction of velocity i, through Integrate
      std::vector<double> e(static_cast<size_t>(m.nv), 0.0);
      e[static_cast<size_t>(i)] = 1.0;
      const double h = 1e-5;
      const double fd =
          (PotentialEnergy(m, Step(m, s.q, e, h)) - PotentialEnergy(m, Step(m, s.q, e, -h))) /
          (2 * h);
      EXPECT_NEAR(g[static_cast<size_t>(i)], fd, 1e-7 * std::max(1.0, std::abs(fd)))
          << "seed " << seed << " velocity " << i;
    }
  }
}

TEST_P(DynamicsTest, StaticLoadsAreInverseDynamicsAtRestWithTheSignTurned) {
  // the O(n) static path against the RNEA at rest: −(g(q) − Σ Jᵀf), gravity and forces on every
  // joint type, and AddGeneralizedForce against the RNEA without gravity
  const CharacterModel m = Model(GetParam(), 7);
  DynamicsWorkspace<double> ws;
  Kinematics<double> kin;
  const size_t nv = static_cast<size_t>(m.nv);
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    const State s = Random(m, seed + 80);
    std::vector<ExternalForce<double>> forces;
    const std::vector<double> r = RandomVector(9 * static_cast<int>(m.bodies.size()), seed);
    for (size_t b = 0; b < m.bodies.size(); b += 2) {
      ExternalForce<double> f;
      f.body = static_cast<int>(b);
      f.point = Eigen::Vector3d(r[9 * b], r[9 * b + 1], r[9 * b + 2]);
      f.force = 20.0 * Eigen::Vector3d(r[9 * b + 3], r[9 * b + 4], r[9 * b + 5]);
      f.torque = 5.0 * Eigen::Vector3d(r[9 * b + 6], r[9 * b + 7], r[9 * b + 8]);
      forces.push_back(f);
    }
    std::vector<double> fast(nv), rnea(nv), jf(nv, 0.0), rnea_f(nv);
    StaticLoads(m, s.q.data(), kGravity, forces, kin, fast.data());
    InverseDynamics<double>(m, s.q.data(), nullptr, nullptr, kGravity, forces, ws, rnea.data());
    AddGeneralizedForce(m, s.q.data(), forces, ws, jf.data());
    InverseDynamics<double>(m, s.q.data(), nullptr, nullptr, Eigen::Vector3d::Zero(), forces, ws,
                            rnea_f.data());
    for (size_t i = 0; i < nv; ++i) {
      EXPECT_NEAR(fast[i], -rnea[i], 1e-10 * std::max(1.0, std::abs(rnea[i]))) << "velocity " << i;
      EXPECT_NEAR(jf[i], -rnea_f[i], 1e-10 * std::max(1.0, std::abs(rnea_f[i])));
    }
  }
}

TEST_P(DynamicsTest, CentroidalMomentumMatrixGivesTheMomentaOfTheKinematics) {
  const CharacterModel m = Model(GetParam(), 9);
  DynamicsWorkspace<double> ws;
  Matrix6XT<double> A;
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    const State s = Random(m, seed + 80);
    CentroidalMomentumMatrix(m, s.q.data(), ws, A);
    ASSERT_EQ(A.cols(), m.nv);
    const Vector6T<double> h = A * Eigen::Map<const Eigen::VectorXd>(s.v.data(), m.nv);
    const MomentumSummary expected = ComputeMomentum(m, s.q.data(), s.v.data());
    EXPECT_LT((h.head<3>() - expected.linear).norm(),
              1e-12 * std::max(1.0, expected.linear.norm()));
    EXPECT_LT((h.tail<3>() - expected.angular).norm(),
              1e-12 * std::max(1.0, expected.angular.norm()))
        << h.tail<3>().transpose() << " vs " << expected.angular.transpose();
    EXPECT_EQ(CentroidalMomentumMatrix(m, s.q.data()), A);
  }
}

INSTANTIATE_TEST_SUITE_P(Roots, DynamicsTest,
                         ::testing::Values(JointType::kFree, JointType::kFreeEuler,
                                           JointType::kFixed),
                         [](const auto& info) {
                           switch (info.param) {
                             case JointType::kFree:
                               return std::string("Free");
                             case JointType::kFreeEuler:
                               return std::string("FreeEuler");
                             default:
                               return std::string("Fixed");
                           }
                         });

// one body on a hinge through its joint frame, the axis and inertia in general directions
CharacterModel Hinge(const Eigen::Vector3d& axis, const Eigen::Vector3d& com, double armature) {
  CharacterModel m;
  m.name = "hinge";
  Body b;
  b.name = "link";
  b.joint.type = JointType::kRevolute;
  b.joint.name = "hinge";
  b.joint.axis = axis.normalized();
  b.joint.armature = armature;
  b.orientation = Eigen::Quaterniond(0.9, 0.2, -0.3, 0.1).normalized();
  b.offset = Eigen::Vector3d(0.3, -0.2, 1.0);
  b.mass = 2.0;
  b.com = com;
  const Eigen::Quaterniond r = Eigen::Quaterniond(1.0, 0.3, 0.2, -0.4).normalized();
  b.inertia = r * test_characters::BoxInertia(2.0, Eigen::Vector3d(0.1, 0.2, 0.3)) * r.conjugate();
  m.bodies.push_back(b);
  EXPECT_TRUE(m.Validate().ok());
  return m;
}

TEST(DynamicsTest, EffectiveInertiaOfAHingeIsItsInertiaAboutTheAxis) {
  const Eigen::Vector3d com(0.3, -0.1, 0.2);
  const CharacterModel m = Hinge(Eigen::Vector3d(1.0, 2.0, 2.0), com, 0.01);
  const Body& b = m.bodies[0];
  const Eigen::Vector3d a = b.joint.axis;
  // parallel-axis theorem: aᵀ I a + m |a × c|², plus the rotor's armature
  const double expected = a.dot(b.inertia * a) + b.mass * a.cross(com).squaredNorm() + 0.01;
  for (const double q : {0.0, 0.7, -2.5}) {
    const Eigen::VectorXd I = EffectiveInertias(m, &q);
    ASSERT_EQ(I.size(), 1);
    EXPECT_NEAR(I[0], expected, 1e-12 * expected) << "q = " << q;
  }
}

TEST(DynamicsTest, PendulumInverseDynamicsMatchesTheTextbook) {
  // a bob 0.5 m below a y hinge: τ = (I + m l²) θ̈ + m g l sin θ
  CharacterModel m = Hinge(Eigen::Vector3d::UnitY(), Eigen::Vector3d(0.0, 0.0, -0.5), 0.0);
  m.bodies[0].orientation = Eigen::Quaterniond::Identity();
  m.bodies[0].inertia = Eigen::Vector3d(1e-3, 2e-3, 3e-3).asDiagonal();
  ASSERT_TRUE(m.Validate().ok());
  const double theta = 0.7, omega = 1.3, alpha = -0.4;
  const double tau = InverseDynamics(m, &theta, &omega, &alpha, kGravity)[0];
  const double I = 2e-3 + 2.0 * 0.25;
  EXPECT_NEAR(tau, I * alpha + 2.0 * 9.81 * 0.5 * std::sin(theta), 1e-12);
  EXPECT_NEAR(GeneralizedGravity(m, &theta, kGravity)[0], 2.0 * 9.81 * 0.5 * std::sin(theta),
              1e-12);
}

TEST(DynamicsTest, TheHumanIsConsistentAndTheWorkspaceFormsAgree) {
  // the 46-velocity human that the antagonistic actuator drives: the workspace forms (what a
  // controller calls every step) give the same numbers as the value forms
  Result<CharacterModel> human = BuiltinCharacter("human");
  ASSERT_TRUE(human.ok()) << human.status().message();
  const CharacterModel& m = human.value();
  ASSERT_EQ(m.nv, 46);
  const State s = Random(m, 5);
  const std::vector<double> qdd = RandomVector(m.nv, 6);
  DynamicsWorkspace<double> ws;
  std::vector<double> tau(static_cast<size_t>(m.nv)), bias(tau.size());
  InverseDynamics(m, s.q.data(), s.v.data(), qdd.data(), kGravity, {}, ws, tau.data());
  BiasForces(m, s.q.data(), s.v.data(), kGravity, ws, bias.data());
  MatrixXT<double> H;
  MassMatrix(m, s.q.data(), ws, H);
  const Eigen::Map<const Eigen::VectorXd> a(qdd.data(), m.nv), t(tau.data(), m.nv),
      c(bias.data(), m.nv);
  EXPECT_LT((H * a + c - t).norm(), 1e-12 * t.norm());
  EXPECT_EQ(t, InverseDynamics(m, s.q.data(), s.v.data(), qdd.data(), kGravity));
  const Eigen::VectorXd inertia = EffectiveInertias(m, s.q.data());
  EXPECT_GT(inertia.minCoeff(), 0.0);
  for (int i = 0; i < m.nv; ++i)
    EXPECT_LE(inertia[i], H(i, i) * (1.0 + 1e-12)) << i;  // 1/(H⁻¹)ᵢᵢ ≤ Hᵢᵢ
}

#ifdef CHOREO_HAVE_CERES
// derivatives along the tangent space: q(δ) = q ⊕ δ with δ = 0 carrying unit derivatives, so the
// Jets also pass through Integrate's small-angle branch of every ball and free joint
TEST_P(DynamicsTest, JetDerivativesOfInverseDynamicsMatchFiniteDifferences) {
  constexpr int N = 15;
  using Jet = ceres::Jet<double, N>;
  const CharacterModel m = Model(GetParam(), 11);
  ASSERT_LE(m.nv, N);
  const size_t nq = static_cast<size_t>(m.nq), nv = static_cast<size_t>(m.nv);
  const State s = Random(m, 12);
  const std::vector<double> qdd = RandomVector(m.nv, 13);
  const std::vector<ExternalForce<double>> ext = {{4, Eigen::Vector3d(0.1, 0.2, 0.3),
                                                   Eigen::Vector3d(3.0, -2.0, 5.0),
                                                   Eigen::Vector3d(0.5, 0.0, -1.0)}};
  std::vector<ExternalForce<Jet>> ext_jet(1);
  ext_jet[0].body = 4;
  ext_jet[0].point = ext[0].point.cast<Jet>();
  ext_jet[0].force = ext[0].force.cast<Jet>();
  ext_jet[0].torque = ext[0].torque.cast<Jet>();
  const Eigen::VectorXd tau = InverseDynamics(m, s.q.data(), s.v.data(), qdd.data(), kGravity, ext);
  const double h = 1e-6;
  for (const bool wrt_q : {true, false}) {
    std::vector<Jet> q(nq), d(nv), v(nv), a(nv);
    for (size_t i = 0; i < nq; ++i) q[i] = Jet(s.q[i]);
    for (size_t i = 0; i < nv; ++i) {
      const int k = static_cast<int>(i);
      d[i] = wrt_q ? Jet(0.0, k) : Jet(0.0);
      v[i] = wrt_q ? Jet(s.v[i]) : Jet(s.v[i], k);
      a[i] = Jet(qdd[i]);
    }
    Integrate(m, q.data(), d.data(), 1.0);
    const VectorXT<Jet> tj = InverseDynamics(m, q.data(), v.data(), a.data(), kGravity, ext_jet);
    for (size_t c = 0; c < nv; ++c) {
      std::vector<double> qp = s.q, qm = s.q, vp = s.v, vm = s.v;
      if (wrt_q) {
        std::vector<double> e(nv, 0.0);
        e[c] = 1.0;
        qp = Step(m, s.q, e, h);
        qm = Step(m, s.q, e, -h);
      } else {
        vp[c] += h;
        vm[c] -= h;
      }
      const Eigen::VectorXd fd =
          (InverseDynamics(m, qp.data(), vp.data(), qdd.data(), kGravity, ext) -
           InverseDynamics(m, qm.data(), vm.data(), qdd.data(), kGravity, ext)) /
          (2 * h);
      for (int r = 0; r < m.nv; ++r) {
        EXPECT_NEAR(tj[r].a, tau[r], 1e-12 * std::max(1.0, std::abs(tau[r])));
        EXPECT_NEAR(tj[r].v[static_cast<int>(c)], fd[r], 1e-6 * std::max(1.0, std::abs(fd[r])))
            << (wrt_q ? "dτ/dq" : "dτ/dv") << " row " << r << " column " << c;
      }
    }
  }
  // the mass matrix and the centroidal momentum matrix instantiate with Jets as well
  std::vector<Jet> q(nq);
  for (size_t i = 0; i < nq; ++i) q[i] = Jet(s.q[i]);
  const MatrixXT<Jet> Hj = MassMatrix(m, q.data());
  const Eigen::MatrixXd H = MassMatrix(m, s.q.data());
  const Matrix6XT<Jet> Aj = CentroidalMomentumMatrix(m, q.data());
  const Matrix6XT<double> A = CentroidalMomentumMatrix(m, s.q.data());
  for (int r = 0; r < m.nv; ++r) {
    for (int c = 0; c < m.nv; ++c) EXPECT_NEAR(Hj(r, c).a, H(r, c), 1e-12 * H.norm());
  }
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < m.nv; ++c) EXPECT_NEAR(Aj(r, c).a, A(r, c), 1e-12 * A.norm());
  }
}
#endif

}  // namespace
}  // namespace choreo::sdk
