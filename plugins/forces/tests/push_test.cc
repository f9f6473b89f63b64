// choreo.forces.push against the articulated engine, and that engine's ground forces:
// - on Rig P (rig_hinge) held horizontal, 45 N perpendicular at the 0.6 m tip is exactly
//   27 N·m of generalised torque (digest 002 §4.4, CT-12), positive (raising the rod) for an
//   upward push, in world and in body axes, and the rod accelerates at 27 / I_pivot;
// - a pulse F for T on the hanging rod at rest (gravity off) changes its angular momentum about
//   the pivot by F·T·0.6; a profile interpolates linearly between its knots and is zero outside;
// - applied = false leaves the motion bit-identical to no push, while ForcesAt still reports it;
// - on the human (free root) a horizontal pulse at the pelvis changes the linear momentum by F·T
//   (the root_force slot carries the root's share of Jᵀf);
// - the human holding its neutral pose on the ground carries its weight on its contact points:
//   contact_force_total = (0, 0, m g) within 2 % after settling, and ForcesAt at the current
//   state reports the same forces as the probe;
// - bad input is refused naming the parameter and the value.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../../articulated/character.h"
#include "choreo/sdk/dynamics.h"
#include "harness.h"

namespace choreo::forces {
namespace {

using articulated::ArticulatedCharacter;
using articulated::ContactSettings;
using testing::OneCharacterWorld;
using testing::PushOn;
using testing::QueryAt;
using testing::ReadProbe;
using testing::TestHost;

constexpr double kDt = 1e-3;
constexpr double kRodLength = 0.6;  // m, Rig P
constexpr double kPush = 45.0;      // N, the digest's "firm push"

sdk::CharacterModel Builtin(const char* name) {
  auto model = sdk::BuiltinCharacter(name);
  EXPECT_TRUE(model.ok()) << model.status().message();
  return std::move(model).value();
}

ContactSettings NoGround() {
  ContactSettings c;
  c.ground = false;
  return c;
}

// ---- the push on Rig P ----

TEST(Push, GivesExactly27NewtonMetresAtTheTipOfTheHorizontalRodInWorldAndBodyAxes) {
  ArticulatedCharacter rod(Builtin("rig_hinge"), NoGround());
  TestHost host(&rod, kDt);
  // world axes: up at the tip; body axes: the rod's frame turns with φ, and at φ = 90° its x
  // axis points up (the rod lies along its −z)
  PushSettings world = PushOn("rod");
  world.point = {0.0, 0.0, -kRodLength};
  world.force = {0.0, 0.0, kPush};
  PushSettings body = world;
  body.frame = PushFrame::kBody;
  body.force = {kPush, 0.0, 0.0};
  PushSettings down = world;
  down.force = {0.0, 0.0, -kPush};
  for (const auto& [name, settings, expected] :
       {std::tuple{"world, up", world, 27.0}, std::tuple{"body, +x", body, 27.0},
        std::tuple{"world, down", down, -27.0}}) {
    SCOPED_TRACE(name);
    Push push(settings, host);
    OneCharacterWorld w(rod, rod.Model(), kDt);
    ASSERT_TRUE(w.Add(push).ok());
    w.gravity = 0.0;
    w.q[0] = std::numbers::pi / 2.0;
    w.ComputeCommands();
    EXPECT_NEAR(w.commands[0], expected, 1e-12);
    // the sign is the convention's: positive torque raises the rod, φ̈ = τ / I_pivot
    w.Step();
    EXPECT_NEAR(w.v[0], kDt * expected / 0.6, 1e-12);
    // ForcesAt reports the same force at the same point
    sdk::ForceReport report;
    push.ForcesAt(QueryAt(0.0, w.q.data()), report);
    ASSERT_EQ(report.forces.size(), 1u);
    EXPECT_EQ(report.forces[0].body, 0);
    EXPECT_NEAR(report.forces[0].point.x(), kRodLength * std::cos(w.q[0] - std::numbers::pi / 2),
                1e-12);
  }
}

TEST(Push, APulseChangesTheRodsAngularMomentumAboutThePivotByFTimesTheArm) {
  ArticulatedCharacter rod(Builtin("rig_hinge"), NoGround());
  TestHost host(&rod, kDt);
  PushSettings s = PushOn("rod");
  s.point = {0.0, 0.0, -kRodLength};
  s.frame = PushFrame::kBody;  // perpendicular to the rod however far it turns
  s.force = {kPush, 0.0, 0.0};
  s.profile = PushProfile::kPulse;
  // half a step before a step boundary, so the pulse covers exactly 200 steps
  s.start = 0.0995;
  s.duration = 0.2;
  Push push(s, host);
  OneCharacterWorld w(rod, rod.Model(), kDt);
  ASSERT_TRUE(w.Add(push).ok());
  w.gravity = 0.0;
  w.Run(0.4);
  const Eigen::MatrixXd H = sdk::MassMatrix(rod.Model(), w.q.data());
  const double L = H(0, 0) * w.v[0];
  EXPECT_NEAR(L, kPush * s.duration * kRodLength, 1e-9);
  EXPECT_GT(w.q[0], 1.0);  // it swung, so the body axes turned with it
  // before the pulse nothing moved
  OneCharacterWorld early(rod, rod.Model(), kDt);
  Push again(s, host);
  ASSERT_TRUE(early.Add(again).ok());
  early.gravity = 0.0;
  early.Run(0.099);
  EXPECT_EQ(early.v[0], 0.0);
}

TEST(Push, AProfileInterpolatesLinearlyBetweenItsKnotsAndIsZeroOutside) {
  ArticulatedCharacter rod(Builtin("rig_hinge"), NoGround());
  TestHost host(&rod, kDt);
  PushSettings s = PushOn("rod");
  s.profile = PushProfile::kProfile;
  s.start = 1.0;
  s.times = {0.1, 0.3, 0.5};
  s.forces = {{0.0, 0.0, 0.0}, {10.0, 0.0, 0.0}, {0.0, 0.0, -20.0}};
  Push push(s, host);
  const auto at = [&](double t) { return push.ForceInFrame(t); };
  EXPECT_TRUE(at(1.05).isZero(0.0));
  EXPECT_TRUE(at(1.55).isZero(0.0));
  EXPECT_TRUE(at(0.2).isZero(0.0));  // the knots count from 'start'
  EXPECT_NEAR((at(1.2) - Eigen::Vector3d(5.0, 0.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((at(1.3) - Eigen::Vector3d(10.0, 0.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((at(1.45) - Eigen::Vector3d(2.5, 0.0, -15.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((at(1.5) - Eigen::Vector3d(0.0, 0.0, -20.0)).norm(), 0.0, 1e-12);
  // and the probe shows it at the step that starts at t = 1.2
  OneCharacterWorld w(rod, rod.Model(), kDt);
  ASSERT_TRUE(w.Add(push).ok());
  w.Run(1.2);
  w.ComputeCommands();
  const sdk::ProbeValue f = ReadProbe(push, "world_force", {{}, {}, w.PushState(0)});
  ASSERT_EQ(f.data.size(), 3u);
  EXPECT_NEAR(f.data[0], 5.0, 1e-9);
}

TEST(Push, NotAppliedLeavesTheMotionBitIdenticalWhileForcesAtStillReportsIt) {
  ArticulatedCharacter rod(Builtin("rig_hinge"), NoGround());
  TestHost host(&rod, kDt);
  PushSettings told = PushOn("rod");
  told.point = {0.0, 0.0, -kRodLength};
  told.force = {kPush, 0.0, 0.0};
  told.applied = false;
  PushSettings pushed = told;
  pushed.applied = true;
  Push ghost(told, host), real(pushed, host);
  EXPECT_FALSE(ghost.Applied());
  OneCharacterWorld none(rod, rod.Model(), kDt), with_ghost(rod, rod.Model(), kDt),
      with_real(rod, rod.Model(), kDt);
  ASSERT_TRUE(with_ghost.Add(ghost).ok());
  ASSERT_TRUE(with_real.Add(real).ok());
  for (OneCharacterWorld* w : {&none, &with_ghost, &with_real}) {
    w->q[0] = 0.3;  // swinging under gravity
    w->Run(1.0);
  }
  EXPECT_EQ(with_ghost.q, none.q);
  EXPECT_EQ(with_ghost.v, none.v);
  EXPECT_GT(std::abs(with_real.q[0] - none.q[0]), 0.1);  // the same push, applied, moves it
  // the estimator is still told: the force at the rod's state, and the probe
  sdk::ForceReport report;
  ghost.ForcesAt(QueryAt(1.0, with_ghost.q.data(), nullptr, true), report);
  ASSERT_EQ(report.forces.size(), 1u);
  EXPECT_NEAR(report.forces[0].force.x(), kPush, 1e-12);
  const sdk::ProbeValue f = ReadProbe(ghost, "world_force", {{}, {}, with_ghost.PushState(0)});
  ASSERT_EQ(f.data.size(), 3u);
  EXPECT_NEAR(f.data[0], kPush, 1e-12);
  sdk::DrawList drawn;
  ghost.Draw({{}, {}, with_ghost.PushState(0)}, drawn);
  EXPECT_FALSE(drawn.primitives.empty());
}

// ---- the push on a free root ----

// the change of linear momentum over 0.4 s with a pulse of kPush for 0.2 s at the pelvis, the
// human in the air (no ground) under gravity, stepped at dt
Eigen::Vector3d MomentumChangeOfAPelvisPulse(double dt) {
  ArticulatedCharacter human(Builtin("human"), NoGround());
  TestHost host(&human, dt);
  PushSettings s = PushOn("pelvis");
  s.force = {kPush, 0.0, 0.0};
  s.profile = PushProfile::kPulse;
  s.start = 0.1 - 0.5 * dt;  // half a step before a boundary: exactly 0.2 / dt steps
  s.duration = 0.2;
  Push push(s, host);
  OneCharacterWorld w(human, human.Model(), dt);
  EXPECT_TRUE(w.Add(push).ok());
  const Eigen::Vector3d before = w.LinearMomentum();
  w.Run(0.4);
  return w.LinearMomentum() - before;
}

TEST(Push, AHorizontalPulseAtThePelvisChangesTheHumansLinearMomentumByFT) {
  // Semi-implicit Euler changes the momentum A(q)·v by exactly f·dt per step only while A is
  // constant; as the pushed body turns, the error is first order in dt (measured when written:
  // +0.0086 and +0.0043 kg·m/s on F·T = 9 at dt = 1 ms and 0.5 ms). So each run is held to 1e-3
  // and the Richardson extrapolation 2·ΔP(dt/2) − ΔP(dt) to 1e-5 of the analytic answer: the
  // push along x, free fall along z (a check of the momentum measure), nothing along y.
  const double m = Builtin("human").TotalMass();
  const Eigen::Vector3d expected(kPush * 0.2, 0.0, -m * 9.81 * 0.4);
  const Eigen::Vector3d coarse = MomentumChangeOfAPelvisPulse(1e-3);
  const Eigen::Vector3d fine = MomentumChangeOfAPelvisPulse(5e-4);
  EXPECT_NEAR(fine.x(), expected.x(), 1e-3 * expected.x());
  EXPECT_NEAR(fine.z(), expected.z(), 1e-3 * std::abs(expected.z()));
  const Eigen::Vector3d extrapolated = 2.0 * fine - coarse;
  EXPECT_NEAR(extrapolated.x(), expected.x(), 1e-5 * expected.x());
  EXPECT_NEAR(extrapolated.y(), 0.0, 1e-9);
  EXPECT_NEAR(extrapolated.z(), expected.z(), 1e-5 * std::abs(expected.z()));
}

// ---- the ground's forces on the articulated engine ----

TEST(ArticulatedGroundForces, TheHumanStandingStillCarriesItsWeightAndForcesAtMatchesTheProbe) {
  ArticulatedCharacter human(Builtin("human"), ContactSettings{}, kDt);
  human.AddPlane({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, 1.0);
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
  // it stands: the pelvis is where it started
  EXPECT_NEAR(w.q[2], neutral[2], 0.02);
  const sdk::ProbeValue each = ReadProbe(human, "contact_forces", state);
  ASSERT_EQ(each.shape,
            (std::vector<int64_t>{static_cast<int64_t>(human.Model().contacts.size()), 3}));
  // ForcesAt at the current state: the same forces, the touching points only
  sdk::ForceSourceAbility* source = human.As<sdk::ForceSourceAbility>();
  ASSERT_NE(source, nullptr);
  sdk::ForceReport report;
  source->ForcesAt(QueryAt(w.time(), w.q.data(), w.v.data(), true, state), report);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& f : report.forces) sum += f.force;
  EXPECT_EQ(sum, Eigen::Vector3d(total.data[0], total.data[1], total.data[2]));
  EXPECT_GE(report.forces.size(), 4u);  // at least the soles
}

// ---- bad input ----

class NotACharacter final : public sdk::Controller {
 public:
  void Compute(const sdk::StepContext&, sdk::StateView, sdk::CommandView) override {}
};

std::string ErrorOf(const PushSettings& s, sdk::Host& host) {
  try {
    Push push(s, host);
  } catch (const sdk::Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Push, RefusesBadInputNamingTheParameterAndTheValue) {
  ArticulatedCharacter rod(Builtin("rig_hinge"), NoGround());
  TestHost host(&rod, kDt);
  EXPECT_EQ(ErrorOf(PushOn("tail"), host),
            "parameter 'body' = 'tail' is not a body of character 'body' (model 'rig_hinge'); "
            "its bodies: rod");
  NotACharacter other;
  TestHost other_host(&other, kDt);
  EXPECT_EQ(ErrorOf(PushOn("rod"), other_host),
            "parameter 'target' = 'body' is not a character simulator added before this push "
            "(allowed: choreo.articulated.character or choreo.mujoco.character)");
  PushSettings s = PushOn("rod");
  s.profile = PushProfile::kProfile;
  s.times = {0.0, 0.2, 0.1};
  s.forces = {{0, 0, 0}, {1, 0, 0}, {0, 0, 0}};
  EXPECT_EQ(ErrorOf(s, host),
            "parameter 'times' = [0, 0.2, 0.1] is not strictly increasing: element 2 (0.1) "
            "follows 0.2");
  s.times = {0.0, 0.1, 0.2};
  s.forces.pop_back();
  EXPECT_EQ(ErrorOf(s, host),
            "parameter 'forces' has 2 values and 'times' has 3; give one force per time");
  s.times = {0.0};
  s.forces = {{1, 0, 0}};
  EXPECT_EQ(ErrorOf(s, host),
            "parameter 'times' = [0] has 1 knots; profile = 'profile' needs at least 2");
}

}  // namespace
}  // namespace choreo::forces
