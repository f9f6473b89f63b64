// CharacterModel validation: every problem reported at once, each naming the body or joint, the
// bad value and what is allowed; and the manifold helpers.
#include <gtest/gtest.h>

#include "choreo/sdk/character.h"

namespace choreo::sdk {
namespace {

Body Rod(const std::string& name, int parent) {
  Body b;
  b.name = name;
  b.parent = parent;
  b.joint.type = JointType::kRevolute;
  b.joint.name = name + "_hinge";
  b.joint.axis = Eigen::Vector3d::UnitY();
  b.mass = 1.0;
  b.com = Eigen::Vector3d(0.0, 0.0, -0.2);
  b.inertia = Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal();
  return b;
}

TEST(CharacterModelTest, AValidModelGetsItsLayout) {
  CharacterModel m;
  m.name = "arm";
  m.bodies = {Rod("upper", -1), Rod("fore", 0)};
  m.bodies[0].joint.type = JointType::kBall;
  ASSERT_TRUE(m.Validate().ok());
  EXPECT_EQ(m.nq, 5);
  EXPECT_EQ(m.nv, 4);
  EXPECT_EQ(m.q_index[1], 4);
  EXPECT_EQ(m.v_index[1], 3);
  EXPECT_EQ(m.CoordinateNames()[0], "upper_hinge:qw");
  EXPECT_EQ(m.VelocityNames()[3], "fore_hinge");
}

TEST(CharacterModelTest, EveryProblemIsReportedWithItsBodyAndValue) {
  CharacterModel m;
  m.name = "broken";
  m.source = "test.xml";
  m.bodies = {Rod("torso", -1), Rod("arm", 5), Rod("leg", 0), Rod("head", 0), Rod("tail", 0)};
  m.bodies[2].mass = -2.0;                                                    // negative mass
  m.bodies[3].inertia = Eigen::Vector3d(0.01, -0.01, 0.01).asDiagonal();      // not positive definite
  m.bodies[4].inertia = Eigen::Vector3d(0.01, 0.01, 0.05).asDiagonal();       // triangle inequality
  m.bodies[0].joint.axis = Eigen::Vector3d(0.0, 0.0, 2.0);                   // not unit
  const Status s = m.Validate();
  ASSERT_FALSE(s.ok());
  const std::string& msg = s.message();
  EXPECT_NE(msg.find("character 'broken' (test.xml) is not valid"), std::string::npos) << msg;
  EXPECT_NE(msg.find("body 1 'arm': parent 5 does not exist before it; allowed: -1 (the world) or 0..0"),
            std::string::npos) << msg;
  EXPECT_NE(msg.find("body 2 'leg': mass -2 kg is not allowed; must be > 0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("body 3 'head': inertia is not positive definite"), std::string::npos) << msg;
  EXPECT_NE(msg.find("body 4 'tail': inertia breaks the triangle inequality"), std::string::npos) << msg;
  EXPECT_NE(msg.find("axis (0, 0, 2) is not a unit vector"), std::string::npos) << msg;
}

TEST(CharacterModelTest, MasslessMovingLeafAndDuplicateNamesAreRefused) {
  CharacterModel m;
  m.name = "m";
  m.bodies = {Rod("a", -1), Rod("a", 0)};
  m.bodies[1].mass = 0.0;
  m.bodies[1].inertia.setZero();
  const Status s = m.Validate();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("the name is used by an earlier body"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("mass 0 kg on a moving body without children"), std::string::npos) << s.message();
  // welded, the same massless leaf is a valid marker
  m.bodies[1].name = "marker";
  m.bodies[1].joint.type = JointType::kFixed;
  EXPECT_TRUE(m.Validate().ok()) << m.Validate().message();
}

TEST(CharacterModelTest, LimitsMustFitTheJoint) {
  CharacterModel m;
  m.name = "m";
  m.bodies = {Rod("a", -1), Rod("b", 0)};
  m.bodies[0].joint.lower = {0.5};
  m.bodies[0].joint.upper = {-0.5};
  m.bodies[1].joint.type = JointType::kBall;
  m.bodies[1].joint.lower = {-1.0};
  m.bodies[1].joint.upper = {1.0};
  const Status s = m.Validate();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("limit 0 has lower 0.5 above upper -0.5"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("takes no limits"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace choreo::sdk
