// The plugin's articulated-body algorithm against the SDK's mass matrix and inverse dynamics
// (choreo/sdk/dynamics.h, an independent world-frame implementation), and the SDK's mass matrix
// against the plugin's kinetic energy.
#include <gtest/gtest.h>

#include <random>

#include "../character.h"
#include "../dynamics.h"
#include "choreo/sdk/dynamics.h"
#include "choreo/sdk/kinematics.h"

namespace choreo::articulated {
namespace {

using sdk::Body;
using sdk::CharacterModel;
using sdk::JointType;

Eigen::Matrix3d RandomInertia(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.05, 0.5);
  const Eigen::Vector3d d(u(rng), u(rng), u(rng));
  // principal moments of a box with these half sizes (always meet the triangle inequality)
  const Eigen::Vector3d m(d.y() * d.y() + d.z() * d.z(), d.x() * d.x() + d.z() * d.z(),
                          d.x() * d.x() + d.y() * d.y());
  Eigen::Quaterniond r(u(rng), u(rng) - 0.25, u(rng) - 0.25, u(rng) - 0.25);
  r.normalize();
  const Eigen::Matrix3d R = r.toRotationMatrix();
  return R * m.asDiagonal() * R.transpose();
}

// a tree with every joint type, rooted in a free joint (or free_euler)
CharacterModel MixedModel(uint32_t seed, JointType root_type) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  CharacterModel m;
  m.name = "mixed";
  const JointType types[] = {root_type,          JointType::kRevolute, JointType::kBall,
                             JointType::kEuler3, JointType::kPrismatic, JointType::kFixed,
                             JointType::kRevolute, JointType::kBall};
  const int parents[] = {-1, 0, 1, 0, 3, 4, 2, 0};
  for (int b = 0; b < 8; ++b) {
    Body body;
    body.name = "b" + std::to_string(b);
    body.parent = parents[b];
    body.joint.type = types[b];
    body.joint.name = "j" + std::to_string(b);
    body.joint.axis = Eigen::Vector3d(u(rng), u(rng), 1.0).normalized();
    body.joint.axes = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()};
    body.offset = Eigen::Vector3d(u(rng), u(rng), u(rng));
    body.orientation = Eigen::Quaterniond(1.0, u(rng), u(rng), u(rng)).normalized();
    body.mass = 1.0 + 3.0 * (u(rng) + 0.3);
    body.com = Eigen::Vector3d(u(rng), u(rng), u(rng));
    body.inertia = RandomInertia(rng) * body.mass;
    if (b == 2) body.joint.armature = 0.05;
    m.bodies.push_back(body);
  }
  EXPECT_TRUE(m.Validate().ok()) << m.Validate().message();
  return m;
}

void RandomState(const CharacterModel& m, std::mt19937& rng, std::vector<double>& q,
                 std::vector<double>& v) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::VectorXd q0 = m.NeutralQ();
  q.assign(q0.data(), q0.data() + q0.size());
  for (double& x : q) x += 0.5 * n(rng);
  m.NormalizeQuaternions(q.data());
  v.resize(static_cast<size_t>(m.nv));
  for (double& x : v) x = n(rng);
}

class DynamicsTest : public ::testing::TestWithParam<JointType> {};

TEST_P(DynamicsTest, AbaAgreesWithMassMatrixAndInverseDynamics) {
  for (uint32_t seed = 1; seed <= 5; ++seed) {
    const CharacterModel m = MixedModel(seed, GetParam());
    const Dynamics dyn(m);
    std::mt19937 rng(seed * 17);
    std::vector<double> q, v;
    RandomState(m, rng, q, v);
    const int nv = m.nv;
    Eigen::VectorXd tau = Eigen::VectorXd::Random(nv);
    const Eigen::Vector3d g(0.0, 0.0, -9.81);

    DynamicsWorkspace ws;
    dyn.Kinematics(q.data(), v.data(), ws);
    // an external force on two bodies exercises f_ext in both algorithms
    const Eigen::Vector3d no_torque = Eigen::Vector3d::Zero();
    const std::vector<sdk::ExternalForce<double>> f_ext = {
        {5, Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(3.0, -2.0, 5.0), no_torque},
        {0, Eigen::Vector3d(-0.1, 0.0, 0.3), Eigen::Vector3d(0.0, 1.0, 0.0), no_torque}};
    for (const auto& f : f_ext) dyn.AddWorldForce(ws, dyn.BodyLink(f.body), f.point, f.force);
    Eigen::VectorXd qdd(nv);
    dyn.ForwardDynamics(tau.data(), g, ws, qdd.data());

    // H qdd + C = tau, where C = ID(q, v, 0) carries gravity, velocity products and f_ext
    const Eigen::MatrixXd H = sdk::MassMatrix(m, q.data());
    const Eigen::VectorXd C = sdk::InverseDynamics(m, q.data(), v.data(), nullptr, g, f_ext);
    const Eigen::VectorXd qdd_crba = H.ldlt().solve(tau - C);
    EXPECT_LT((qdd - qdd_crba).norm(), 1e-9 * std::max(1.0, qdd.norm())) << "seed " << seed;
    const Eigen::VectorXd tau_id =
        sdk::InverseDynamics(m, q.data(), v.data(), qdd.data(), g, f_ext);
    EXPECT_LT((tau_id - tau).norm(), 1e-9 * std::max(1.0, tau.norm())) << "seed " << seed;
  }
}

TEST_P(DynamicsTest, MassMatrixGivesTheKineticEnergyOfTheSimulator) {
  for (uint32_t seed = 1; seed <= 5; ++seed) {
    const CharacterModel m = MixedModel(seed, GetParam());
    std::mt19937 rng(seed * 31);
    std::vector<double> q, v;
    RandomState(m, rng, q, v);
    const Eigen::MatrixXd H = sdk::MassMatrix(m, q.data());
    EXPECT_LT((H - H.transpose()).norm(), 1e-12 * H.norm());
    EXPECT_GT(H.ldlt().vectorD().minCoeff(), 0.0);
    const Eigen::Map<const Eigen::VectorXd> vv(v.data(), m.nv);
    // ½ vᵀ H v (armature included) against Σ ½ m |ċ|² + ½ ωᵀ I ω + ½ armature v²
    ArticulatedCharacter sim(m, ContactSettings{});
    std::vector<double> aux;
    const double e_kin = sim.Energy(sdk::ConstStateView(q, v, aux), glm::dvec3(0.0));
    EXPECT_NEAR(0.5 * vv.dot(H * vv), e_kin, 1e-10 * e_kin) << "seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(Roots, DynamicsTest,
                         ::testing::Values(JointType::kFree, JointType::kFreeEuler),
                         [](const auto& info) {
                           return std::string(info.param == JointType::kFree ? "Free" : "FreeEuler");
                         });

TEST(DynamicsTest, CoordinateAxisHingesTakeTheFastPathAndAgree) {
  // revolute joints about ±x, ±y, ±z in unrotated frames use the elementary-rotation code
  CharacterModel m = MixedModel(9, JointType::kFree);
  const Eigen::Vector3d axes[] = {Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(),
                                  Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitX()};
  int k = 0;
  for (Body& b : m.bodies) {
    b.orientation = Eigen::Quaterniond::Identity();
    if (b.joint.type == JointType::kRevolute) b.joint.axis = axes[k++ % 4];
  }
  ASSERT_TRUE(m.Validate().ok());
  const Dynamics dyn(m);
  int elementary = 0;
  for (const Dynamics::Link& l : dyn.links()) elementary += l.elementary_axis >= 0 ? 1 : 0;
  EXPECT_GE(elementary, 2 + 3);  // the two hinges and euler3's three links (z, x, y axes)
  std::mt19937 rng(5);
  std::vector<double> q, v;
  RandomState(m, rng, q, v);
  const Eigen::VectorXd tau = Eigen::VectorXd::Random(m.nv);
  const Eigen::Vector3d g(0.0, 0.0, -9.81);
  DynamicsWorkspace ws;
  dyn.Kinematics(q.data(), v.data(), ws);
  Eigen::VectorXd qdd(m.nv);
  dyn.ForwardDynamics(tau.data(), g, ws, qdd.data());
  const Eigen::MatrixXd H = sdk::MassMatrix(m, q.data());
  const Eigen::VectorXd C = sdk::BiasForces(m, q.data(), v.data(), g);
  EXPECT_LT((qdd - H.ldlt().solve(tau - C)).norm(), 1e-9 * std::max(1.0, qdd.norm()));
}

TEST(DynamicsTest, SinglePendulumMatchesTheTextbook) {
  // a point-like bob of 2 kg at 0.5 m: θ̈ = −(g/l) sin θ − with a small rod inertia
  CharacterModel m;
  m.name = "pendulum";
  Body b;
  b.name = "bob";
  b.joint.type = JointType::kRevolute;
  b.joint.name = "hinge";
  b.joint.axis = Eigen::Vector3d::UnitY();
  b.mass = 2.0;
  b.com = Eigen::Vector3d(0.0, 0.0, -0.5);
  b.inertia = Eigen::Vector3d(1e-3, 1e-3, 1e-3).asDiagonal();
  m.bodies.push_back(b);
  ASSERT_TRUE(m.Validate().ok());
  const Dynamics dyn(m);
  DynamicsWorkspace ws;
  const double q = 0.7, v = 0.0, tau = 0.0;
  dyn.Kinematics(&q, &v, ws);
  double qdd = 0.0;
  dyn.ForwardDynamics(&tau, Eigen::Vector3d(0, 0, -9.81), ws, &qdd);
  const double I = 2.0 * 0.25 + 1e-3;
  EXPECT_NEAR(qdd, -2.0 * 9.81 * 0.5 * std::sin(0.7) / I, 1e-12);
}

}  // namespace
}  // namespace choreo::articulated
