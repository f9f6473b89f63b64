// choreo.forces.push against the MuJoCo engine, and that engine's ground forces:
// - on the human (free root, in the air) a horizontal pulse at the pelvis changes the linear
//   momentum by F·T, through the torque and root_force slots MuJoCo reads as qfrc_applied;
// - the human holding its neutral pose on the ground carries its weight:
//   contact_force_total = (0, 0, m g) within 2 % after settling (this also fixes the sign and the
//   frame of mj_contactForce: the ground pushes up), ForcesAt at the current state reports the
//   same forces as the probe, and at a pose lifted off the ground it reports none;
// - ForceTarget names the character.
#include <gtest/gtest.h>

#include <cmath>

#include "../../mujoco/mujoco_character.h"
#include "harness.h"

namespace choreo::forces {
namespace {

using mujoco::CharacterSettings;
using mujoco::MujocoCharacter;
using testing::OneCharacterWorld;
using testing::PushOn;
using testing::QueryAt;
using testing::ReadProbe;
using testing::TestHost;

constexpr double kDt = 1e-3;
constexpr double kPush = 45.0;  // N

sdk::CharacterModel Human() {
  auto model = sdk::BuiltinCharacter("human");
  EXPECT_TRUE(model.ok()) << model.status().message();
  return std::move(model).value();
}

CharacterSettings Engine(bool ground) {
  CharacterSettings s;
  s.dt = kDt;
  s.ground_contact = ground;
  return s;
}

TEST(PushOnMujoco, AHorizontalPulseAtThePelvisChangesTheHumansLinearMomentumByFT) {
  MujocoCharacter human(Human(), Engine(false));
  TestHost host(&human, kDt);
  PushSettings s = PushOn("pelvis");
  s.force = {kPush, 0.0, 0.0};
  s.profile = PushProfile::kPulse;
  s.start = 0.0995;  // half a step before a boundary: exactly 200 steps
  s.duration = 0.2;
  Push push(s, host);
  OneCharacterWorld w(human, human.Model(), kDt);
  ASSERT_TRUE(w.Add(push).ok());
  const Eigen::Vector3d before = w.LinearMomentum();
  w.Run(0.4);
  const Eigen::Vector3d change = w.LinearMomentum() - before;
  const double m = human.Model().TotalMass();
  // MuJoCo's RK4 keeps the momentum to rounding here (measured when written: 9.000000 and
  // -294.300000 kg·m/s to the printed digits)
  EXPECT_NEAR(change.x(), kPush * s.duration, 1e-6 * kPush * s.duration);
  EXPECT_NEAR(change.y(), 0.0, 1e-9);
  EXPECT_NEAR(change.z(), -m * 9.81 * 0.4, 1e-6 * m * 9.81 * 0.4);
}

TEST(MujocoGroundForces, TheHumanStandingStillCarriesItsWeightAndForcesAtMatchesTheProbe) {
  MujocoCharacter human(Human(), Engine(true));
  human.set_scene_name("walker");
  EXPECT_EQ(human.As<sdk::ForceSourceAbility>()->ForceTarget().name, "walker");
  OneCharacterWorld w(human, human.Model(), kDt);
  const Eigen::VectorXd neutral = human.Model().NeutralQ();
  w.HoldPose({neutral.data(), neutral.data() + neutral.size()}, 2000.0, 100.0);
  w.Run(2.0);
  const sdk::ConstStateView state{w.q, w.v, w.aux};
  const sdk::ProbeValue total = ReadProbe(human, "contact_force_total", state);
  const double weight = human.Model().TotalMass() * 9.81;
  ASSERT_EQ(total.data.size(), 3u);
  EXPECT_NEAR(total.data[2], weight, 0.02 * weight);
  EXPECT_NEAR(total.data[0], 0.0, 0.02 * weight);
  EXPECT_NEAR(total.data[1], 0.0, 0.02 * weight);
  EXPECT_NEAR(w.q[2], neutral[2], 0.02);  // it stands
  const sdk::ProbeValue each = ReadProbe(human, "contact_forces", state);
  ASSERT_EQ(each.shape,
            (std::vector<int64_t>{static_cast<int64_t>(human.Model().contacts.size()), 3}));
  // the soles carry it, every one pushed up by the ground
  for (size_t c = 0; c < human.Model().contacts.size(); ++c) {
    if (human.Model().contacts[c].radius == 0.0) {
      EXPECT_GT(each.data[3 * c + 2], 0.0) << "contact point " << c;
    }
  }
  sdk::ForceReport report;
  human.ForcesAt(QueryAt(w.time(), w.q.data(), w.v.data(), true, state), report);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& f : report.forces) sum += f.force;
  EXPECT_EQ(sum, Eigen::Vector3d(total.data[0], total.data[1], total.data[2]));
  // a hypothetical pose 10 cm up: no contact there, no force
  std::vector<double> lifted = w.q;
  lifted[2] += 0.1;
  report.Clear();
  human.ForcesAt(QueryAt(w.time(), lifted.data()), report);
  EXPECT_TRUE(report.forces.empty());
}

}  // namespace
}  // namespace choreo::forces
