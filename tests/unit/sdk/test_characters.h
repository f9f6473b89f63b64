// Random characters for the SDK's kinematics and dynamics tests: a tree with every joint type
// under a chosen root, and random states on its manifold.
#pragma once

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "choreo/sdk/character.h"

namespace choreo::sdk::test_characters {

inline Eigen::Matrix3d BoxInertia(double m, const Eigen::Vector3d& h) {
  return (m / 3.0) * Eigen::Vector3d(h.y() * h.y() + h.z() * h.z(), h.x() * h.x() + h.z() * h.z(),
                                     h.x() * h.x() + h.y() * h.y())
                         .asDiagonal();
}

// a tree with every joint type under the given root
inline CharacterModel Tree(JointType root, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  CharacterModel m;
  m.name = "tree";
  const JointType types[] = {root,
                             JointType::kRevolute,
                             JointType::kEuler3,
                             JointType::kBall,
                             JointType::kPrismatic,
                             JointType::kFixed,
                             JointType::kRevolute};
  const int parents[] = {-1, 0, 1, 0, 3, 4, 2};
  for (int b = 0; b < 7; ++b) {
    Body body;
    body.name = "b" + std::to_string(b);
    body.parent = parents[b];
    body.joint.type = types[b];
    body.joint.name = "j" + std::to_string(b);
    body.joint.axis = Eigen::Vector3d(u(rng), u(rng), 1.0).normalized();
    body.joint.axes = {Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
                       Eigen::Vector3d::UnitX()};
    body.offset = Eigen::Vector3d(u(rng), u(rng), u(rng));
    body.orientation = Eigen::Quaterniond(1.0, u(rng), u(rng), u(rng)).normalized();
    body.mass = 1.0 + b;
    body.com = Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::Quaterniond r = Eigen::Quaterniond(1.0, u(rng), u(rng), u(rng)).normalized();
    body.inertia = r * BoxInertia(body.mass, Eigen::Vector3d(0.1, 0.2, 0.3)) * r.conjugate();
    m.bodies.push_back(body);
  }
  const Status ok = m.Validate();
  EXPECT_TRUE(ok.ok()) << ok.message();
  return m;
}

struct State {
  std::vector<double> q, v;
};

inline State Random(const CharacterModel& m, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  State s;
  const Eigen::VectorXd q0 = m.NeutralQ();
  s.q.assign(q0.data(), q0.data() + q0.size());
  for (double& x : s.q) x += 0.6 * n(rng);
  m.NormalizeQuaternions(s.q.data());
  s.v.resize(static_cast<size_t>(m.nv));
  for (double& x : s.v) x = n(rng);
  return s;
}

// q ⊕ h·v
inline std::vector<double> Step(const CharacterModel& m, std::vector<double> q,
                                const std::vector<double>& v, double h) {
  m.Integrate(q.data(), v.data(), h);
  return q;
}

}  // namespace choreo::sdk::test_characters
