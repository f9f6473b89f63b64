// MotionToBvh: a character with ball joints, hinges about negative and rotated axes and a free
// root, written as BVH and read back, has every body where the original has it.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "choreo/sdk/bvh.h"
#include "choreo/sdk/kinematics.h"

namespace choreo::sdk {
namespace {

TEST(BvhExport, TheHumansMotionRoundTripsThroughBvh) {
  auto human = BuiltinCharacter("human");
  ASSERT_TRUE(human.ok()) << human.status().message();
  const CharacterModel& m = human.value();
  // a smooth motion: every velocity swings, the root walks and turns
  Motion motion(std::make_shared<const CharacterModel>(m), 30.0);
  const int frames = 12;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> amp(-0.6, 0.6);
  std::vector<double> a(static_cast<size_t>(m.nv));
  for (double& x : a) x = amp(rng);
  const Eigen::VectorXd neutral = m.NeutralQ();
  for (int f = 0; f < frames; ++f) {
    std::vector<double> q(neutral.data(), neutral.data() + neutral.size());
    std::vector<double> v(a);
    for (double& x : v) x *= std::sin(0.3 * f);
    m.Integrate(q.data(), v.data(), 1.0);
    motion.q.insert(motion.q.end(), q.begin(), q.end());
  }
  auto file = MotionToBvh(motion);
  ASSERT_TRUE(file.ok()) << file.status().message();
  EXPECT_EQ(file.value().frame_count(), static_cast<size_t>(frames));
  auto parsed = ParseBvh(WriteBvhText(file.value()), "human.bvh");
  ASSERT_TRUE(parsed.ok()) << parsed.status().message();
  auto back = BvhToCharacter(parsed.value());
  ASSERT_TRUE(back.ok()) << back.status().message();
  const CharacterModel& b = *back.value().model;
  double worst = 0.0;
  for (int f = 0; f < frames; ++f) {
    Kinematics<double> k0, k1;
    ForwardKinematics(m, motion.frame(static_cast<size_t>(f)), k0);
    ForwardKinematics(b, back.value().frame(static_cast<size_t>(f)), k1);
    for (size_t i = 0; i < m.bodies.size(); ++i) {
      const int j = b.FindBody(m.bodies[i].name);
      ASSERT_GE(j, 0) << m.bodies[i].name;
      worst = std::max(worst, (k0.body[i].p - k1.body[static_cast<size_t>(j)].p).norm());
      // orientations too: the frames of BVH joints are the bodies' frames
      worst = std::max(worst, (k0.body[i].R - k1.body[static_cast<size_t>(j)].R).norm());
    }
  }
  EXPECT_LT(worst, 1e-9);
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", worst);
  RecordProperty("largest_difference", text);
}

TEST(BvhExport, RefusesAMotionOfTheWrongLength) {
  auto human = BuiltinCharacter("human");
  ASSERT_TRUE(human.ok());
  Motion motion(std::make_shared<const CharacterModel>(human.value()), 30.0);
  motion.q.assign(static_cast<size_t>(human.value().nq) + 1, 0.0);
  auto file = MotionToBvh(motion);
  ASSERT_FALSE(file.ok());
  EXPECT_NE(file.status().message().find("not a whole number of 54-coordinate frames"), std::string::npos)
      << file.status().message();
}

}  // namespace
}  // namespace choreo::sdk
