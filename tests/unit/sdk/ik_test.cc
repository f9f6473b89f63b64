// Inverse kinematics on the built-in human and on a BVH skeleton: every result is checked by
// forward kinematics of the returned q, never by the solver's own residuals.
#include "choreo/sdk/ik.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "choreo/sdk/bvh.h"
#include "choreo/sdk/character.h"
#include "choreo/sdk/kinematics.h"
#include "choreo/sdk/motion.h"

namespace choreo::sdk {
namespace {

using ::testing::HasSubstr;

CharacterModel Human() {
  Result<CharacterModel> m = BuiltinCharacter("human");
  EXPECT_TRUE(m.ok()) << m.status().message();
  return std::move(m).value();
}

// a pose with every limited coordinate uniform within its limits and every ball joint turned by
// up to `ball_angle` about a random axis; the root stays at its neutral value
Eigen::VectorXd RandomPose(const CharacterModel& m, std::mt19937& rng, double ball_angle) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::VectorXd q = m.NeutralQ();
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    const Body& body = m.bodies[b];
    double* qb = q.data() + m.q_index[b];
    if (body.parent == -1) continue;
    if (!body.joint.lower.empty()) {
      for (size_t k = 0; k < body.joint.lower.size(); ++k) {
        qb[k] = body.joint.lower[k] + u(rng) * (body.joint.upper[k] - body.joint.lower[k]);
      }
    } else if (body.joint.type == JointType::kBall) {
      const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
      const Eigen::Quaterniond r(Eigen::AngleAxisd(ball_angle * u(rng), axis));
      qb[0] = r.w(), qb[1] = r.x(), qb[2] = r.y(), qb[3] = r.z();
    }
  }
  return q;
}

std::string Sci(double x) {
  std::ostringstream s;
  s << std::scientific << std::setprecision(2) << x;
  return s.str();
}

Eigen::Vector3d WorldPoint(const CharacterModel& m, const Eigen::VectorXd& q, int body,
                           const Eigen::Vector3d& local) {
  Kinematics<double> kin;
  ForwardKinematics(m, q.data(), kin);
  return PointPosition(kin, body, local);
}

Eigen::Matrix3d WorldRotation(const CharacterModel& m, const Eigen::VectorXd& q, int body) {
  Kinematics<double> kin;
  ForwardKinematics(m, q.data(), kin);
  return kin.body[static_cast<size_t>(body)].R;
}

// every limited coordinate of q lies within its limits (exactly, no tolerance)
void ExpectWithinLimits(const CharacterModel& m, const Eigen::VectorXd& q) {
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    const Joint& j = m.bodies[b].joint;
    for (size_t k = 0; k < j.lower.size(); ++k) {
      const double x = q[m.q_index[b] + static_cast<int>(k)];
      EXPECT_GE(x, j.lower[k]) << j.name << " " << k;
      EXPECT_LE(x, j.upper[k]) << j.name << " " << k;
    }
  }
}

struct Effector {
  const char* body;
  Eigen::Vector3d point;
};
const Effector kFeetAndHands[] = {{"foot_l", {0.1, 0.02, -0.05}},
                                  {"foot_r", {0.1, -0.02, -0.05}},
                                  {"hand_l", {0.0, 0.0, -0.09}},
                                  {"hand_r", {0.0, 0.0, -0.09}}};

// ---- damped least squares ----

TEST(Ik, RandomReachableFootAndHandTargetsConvergeWithinTheLimits) {
  const CharacterModel m = Human();
  std::mt19937 rng(11);
  double worst = 0.0;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::VectorXd goal = RandomPose(m, rng, 1.0);
    std::vector<IkTargetSpec> specs;
    for (const Effector& e : kFeetAndHands) {
      IkTargetSpec s;
      s.body = e.body;
      s.point = e.point;
      s.position = WorldPoint(m, goal, m.FindBody(e.body), e.point);
      specs.push_back(s);
    }
    // from the neutral pose, whose straight knees and elbows sit on their limits
    Result<IkSolution> r = InverseKinematics(m, m.NeutralQ(), specs);
    ASSERT_TRUE(r.ok()) << r.status().message();
    EXPECT_TRUE(r->report.converged)
        << "trial " << trial << " residual " << r->report.max_position_residual;
    EXPECT_TRUE(r->report.reachable);
    for (const IkTargetSpec& s : specs) {
      const double err = (WorldPoint(m, r->q, m.FindBody(s.body), s.point) - s.position).norm();
      EXPECT_LE(err, 1e-8) << "trial " << trial << " " << s.body;
      worst = std::max(worst, err);
    }
    ExpectWithinLimits(m, r->q);
    // the root is locked by default
    for (int k = 0; k < 7; ++k) EXPECT_EQ(r->q[k], m.NeutralQ()[k]);
  }
  RecordProperty("worst_position_residual_m", Sci(worst));
}

TEST(Ik, FootPositionAndOrientationTargetsConverge) {
  // six constraints per foot on six leg velocities (hip ball, knee, two ankle hinges)
  const CharacterModel m = Human();
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd goal = RandomPose(m, rng, 0.8);
    std::vector<IkTargetSpec> specs;
    for (const char* foot : {"foot_l", "foot_r"}) {
      const int b = m.FindBody(foot);
      IkTargetSpec s;
      s.body = foot;
      s.position = WorldPoint(m, goal, b, Eigen::Vector3d::Zero());
      s.has_orientation = true;
      s.orientation = Eigen::Quaterniond(WorldRotation(m, goal, b));
      specs.push_back(s);
    }
    const Eigen::VectorXd q0 = m.NeutralQ();
    Result<IkSolution> r = InverseKinematics(m, q0, specs);
    ASSERT_TRUE(r.ok()) << r.status().message();
    EXPECT_TRUE(r->report.converged) << "trial " << trial;
    for (const IkTargetSpec& s : specs) {
      const int b = m.FindBody(s.body);
      EXPECT_LE((WorldPoint(m, r->q, b, s.point) - s.position).norm(), 1e-8) << trial;
      const Eigen::AngleAxisd err(s.orientation.toRotationMatrix() *
                                  WorldRotation(m, r->q, b).transpose());
      EXPECT_LE(err.angle(), 1e-8) << trial;
    }
    ExpectWithinLimits(m, r->q);
  }
}

TEST(Ik, AnUnreachableTargetIsReportedWithTheDistanceBeyondReach) {
  const CharacterModel m = Human();
  const Eigen::VectorXd q0 = m.NeutralQ();
  const int thigh = m.FindBody("thigh_l"), foot = m.FindBody("foot_l");
  const Eigen::Vector3d hip = WorldPoint(m, q0, thigh, Eigen::Vector3d::Zero());
  const Eigen::Vector3d ankle = WorldPoint(m, q0, foot, Eigen::Vector3d::Zero());
  const double reach = (ankle - hip).norm();  // the straight leg of the neutral pose
  const double beyond = 0.3;
  const Eigen::Vector3d dir = Eigen::Vector3d(0.4, 0.1, -1.0).normalized();
  IkTargetSpec s;
  s.body = "foot_l";
  s.position = hip + (reach + beyond) * dir;
  Result<IkSolution> r = InverseKinematics(m, q0, {s});
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_FALSE(r->report.reachable);
  EXPECT_FALSE(r->report.converged);
  EXPECT_TRUE(r->report.stalled);
  const Eigen::Vector3d got = WorldPoint(m, r->q, foot, Eigen::Vector3d::Zero());
  EXPECT_NEAR((got - s.position).norm(), beyond, 1e-6);
  EXPECT_NEAR(r->report.max_position_residual, (got - s.position).norm(), 1e-12);
  // the leg is straight (the knee on its limit) and points at the target
  EXPECT_NEAR(r->q[m.q_index[static_cast<size_t>(m.FindBody("shank_l"))]], 0.0, 1e-6);
  EXPECT_NEAR((got - hip).normalized().dot(dir), 1.0, 1e-9);
  ExpectWithinLimits(m, r->q);
}

TEST(Ik, WithTheRootFreeAFootBeyondTheLegsReachIsMet) {
  const CharacterModel m = Human();
  const Eigen::VectorXd q0 = m.NeutralQ();
  const int foot = m.FindBody("foot_l");
  IkTargetSpec s;
  s.body = "foot_l";
  s.position = WorldPoint(m, q0, foot, Eigen::Vector3d::Zero()) + Eigen::Vector3d(0.0, 0.0, -0.2);
  Result<IkSolution> locked = InverseKinematics(m, q0, {s});
  ASSERT_TRUE(locked.ok());
  EXPECT_FALSE(locked->report.reachable);
  IkOptions opt;
  opt.move_root = true;
  Result<IkSolution> free = InverseKinematics(m, q0, {s}, opt);
  ASSERT_TRUE(free.ok());
  EXPECT_TRUE(free->report.reachable);
  EXPECT_LE((WorldPoint(m, free->q, foot, Eigen::Vector3d::Zero()) - s.position).norm(), 1e-8);
  EXPECT_LT(free->q[2], q0[2]);  // the pelvis came down
  // the root's quaternion stays a unit quaternion
  EXPECT_NEAR(free->q.segment<4>(3).norm(), 1.0, 1e-12);
}

TEST(Ik, AJointLimitStopsTheSolutionOnTheLimit) {
  // only the knee may move, and the target needs it hyperextended (−0.3 rad; its range is
  // 0..150°): the result sits exactly on 0 and the target is reported unreachable
  const CharacterModel m = Human();
  const int shank = m.FindBody("shank_l"), foot = m.FindBody("foot_l");
  const int knee_q = m.q_index[static_cast<size_t>(shank)];
  Eigen::VectorXd bent = m.NeutralQ(), hyper = m.NeutralQ();
  bent[knee_q] = 0.5;
  hyper[knee_q] = -0.3;
  IkTargetSpec s;
  s.body = "foot_l";
  s.position = WorldPoint(m, hyper, foot, Eigen::Vector3d::Zero());
  IkOptions opt;
  opt.active.assign(static_cast<size_t>(m.nv), 0);
  opt.active[static_cast<size_t>(m.v_index[static_cast<size_t>(shank)])] = 1;
  Result<IkSolution> r = InverseKinematics(m, bent, {s}, opt);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->q[knee_q], 0.0);
  EXPECT_FALSE(r->report.reachable);
  EXPECT_EQ(r->report.coordinates_at_limit, 1);
  // every other coordinate is untouched
  for (int k = 0; k < m.nq; ++k) {
    if (k != knee_q) {
      EXPECT_EQ(r->q[k], bent[k]) << k;
    }
  }
  // the same target with the hip free as well is met with the knee still within its range
  opt.active[static_cast<size_t>(m.v_index[static_cast<size_t>(m.FindBody("thigh_l"))])] = 1;
  opt.active[static_cast<size_t>(m.v_index[static_cast<size_t>(m.FindBody("thigh_l"))]) + 1] = 1;
  opt.active[static_cast<size_t>(m.v_index[static_cast<size_t>(m.FindBody("thigh_l"))]) + 2] = 1;
  r = InverseKinematics(m, bent, {s}, opt);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->report.reachable);
  EXPECT_LE((WorldPoint(m, r->q, foot, Eigen::Vector3d::Zero()) - s.position).norm(), 1e-8);
  ExpectWithinLimits(m, r->q);
}

TEST(Ik, WarmStartsAlongASmoothTrajectoryTakeFewIterations) {
  const CharacterModel m = Human();
  const int foot_l = m.FindBody("foot_l"), foot_r = m.FindBody("foot_r");
  Eigen::VectorXd q = m.NeutralQ();
  for (const char* shank : {"shank_l", "shank_r"}) {
    q[m.q_index[static_cast<size_t>(m.FindBody(shank))]] = 0.8;
  }
  const Eigen::Vector3d l0 = WorldPoint(m, q, foot_l, Eigen::Vector3d::Zero());
  const Eigen::Vector3d r0 = WorldPoint(m, q, foot_r, Eigen::Vector3d::Zero());
  std::vector<IkTarget> targets(2);
  targets[0].body = foot_l;
  targets[1].body = foot_r;
  IkWorkspace ws;
  int most = 0;
  for (int frame = 0; frame < 120; ++frame) {
    const double t = frame / 120.0;
    // a foot circling forward and up, the other sliding back and out (both within reach)
    targets[0].position = l0 + Eigen::Vector3d(0.08 * std::sin(2 * M_PI * t), 0.0,
                                               0.04 * (1 - std::cos(2 * M_PI * t)));
    targets[1].position = r0 + Eigen::Vector3d(-0.08 * std::sin(2 * M_PI * t), -0.03 * t, 0.0);
    const IkReport& rep = SolveIk(m, targets, IkOptions{}, q.data(), ws);
    ASSERT_TRUE(rep.converged) << frame << " iterations " << rep.iterations << " stalled "
                               << rep.stalled << " residual " << rep.max_position_residual;
    most = std::max(most, rep.iterations);
    for (const IkTarget& tg : targets) {
      EXPECT_LE((WorldPoint(m, q, tg.body, tg.point) - tg.position).norm(), 1e-8);
    }
  }
  EXPECT_LE(most, 6);
}

TEST(Ik, BadTargetsAreReportedTogetherWithTheirIndexAndTheValidNames) {
  const CharacterModel m = Human();
  std::vector<IkTargetSpec> specs(3);
  specs[0].body = "foot_l";
  specs[1].body = "foot_left";
  specs[2].body = "hand_r";
  specs[2].weight = 0.0;
  Result<std::vector<IkTarget>> r = ResolveIkTargets(m, specs);
  ASSERT_FALSE(r.ok());
  const std::string& msg = r.status().message();
  EXPECT_THAT(msg, HasSubstr("character 'human'"));
  EXPECT_THAT(msg, HasSubstr("IK target 1: body 'foot_left' is not a body"));
  EXPECT_THAT(msg, HasSubstr("did you mean 'foot_l'"));
  EXPECT_THAT(msg, HasSubstr("are: pelvis, abdomen"));
  EXPECT_THAT(msg, HasSubstr("IK target 2 (body 'hand_r'): weight 0 must be > 0"));
  EXPECT_THAT(msg, ::testing::Not(HasSubstr("IK target 0")));

  Result<IkSolution> bad_q = InverseKinematics(m, Eigen::VectorXd::Zero(3), {specs[0]});
  ASSERT_FALSE(bad_q.ok());
  EXPECT_THAT(bad_q.status().message(), HasSubstr("q0 has 3 values; the model has nq = 54"));
}

// ---- two-bone ----

struct Limb {
  const char* upper;
  const char* lower;
  const char* end;
  Eigen::Vector3d pole_dir;  // from the upper joint, world
};
const Limb kLimbs[] = {{"thigh_l", "shank_l", "ankle_l_link", {1, 0, 0}},
                       {"thigh_r", "shank_r", "ankle_r_link", {1, 0.2, 0}},
                       {"upper_arm_l", "elbow_l_link", "wrist_l_link", {-1, 0, 0}},
                       {"upper_arm_r", "elbow_r_link", "wrist_r_link", {-1, -0.3, 0.2}}};

// distance of x from the plane through a, b, c
double PlaneDistance(const Eigen::Vector3d& x, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                     const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
  return std::fabs(n.dot(x - a));
}

TEST(TwoBone, LegsAndArmsReachTheTargetExactlyWithTheMiddleJointInThePolePlane) {
  const CharacterModel m = Human();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst_end = 0.0, worst_plane = 0.0;
  for (const Limb& limb : kLimbs) {
    Result<TwoBoneChain> chain = ResolveTwoBoneChain(m, limb.upper, limb.lower, limb.end);
    ASSERT_TRUE(chain.ok()) << chain.status().message();
    for (int trial = 0; trial < 50; ++trial) {
      Eigen::VectorXd q = RandomPose(m, rng, 0.6);
      Kinematics<double> kin;
      ForwardKinematics(m, q.data(), kin);
      const Eigen::Vector3d A = kin.body[static_cast<size_t>(chain->upper)].p;
      const double l1 = (kin.body[static_cast<size_t>(chain->lower)].p - A).norm();
      const double l2 = (kin.body[static_cast<size_t>(chain->end)].p -
                         kin.body[static_cast<size_t>(chain->lower)].p)
                            .norm();
      // a target between 45 % and 99 % of the stretched limb, roughly downwards
      const Eigen::Vector3d dir = Eigen::Vector3d(0.5 * u(rng), 0.5 * u(rng), -1.0).normalized();
      const double d = (0.72 + 0.27 * u(rng)) * (l1 + l2);
      const Eigen::Vector3d T = A + d * dir;
      const Eigen::Vector3d P = A + limb.pole_dir + 0.2 * Eigen::Vector3d(u(rng), u(rng), u(rng));
      const TwoBoneReport rep = SolveTwoBone(m, chain.value(), T, P, q.data());
      EXPECT_TRUE(rep.reachable) << limb.upper << " " << trial;
      ForwardKinematics(m, q.data(), kin);
      const Eigen::Vector3d A1 = kin.body[static_cast<size_t>(chain->upper)].p;
      const Eigen::Vector3d B1 = kin.body[static_cast<size_t>(chain->lower)].p;
      const Eigen::Vector3d C1 = kin.body[static_cast<size_t>(chain->end)].p;
      const double end_err = (C1 - T).norm(), plane = PlaneDistance(B1, A1, T, P);
      EXPECT_LE(end_err, 1e-12) << limb.upper << " " << trial;
      EXPECT_LE(plane, 1e-12) << limb.upper << " " << trial;
      EXPECT_NEAR(rep.residual, end_err, 1e-15);
      // on the pole's side of the upper-joint → target line
      const Eigen::Vector3d e = (T - A1).normalized();
      const Eigen::Vector3d knee = (B1 - A1) - (B1 - A1).dot(e) * e;
      const Eigen::Vector3d pole = (P - A1) - (P - A1).dot(e) * e;
      EXPECT_GT(knee.dot(pole), 0.0) << limb.upper << " " << trial;
      ExpectWithinLimits(m, q);
      worst_end = std::max(worst_end, end_err);
      worst_plane = std::max(worst_plane, plane);
    }
  }
  RecordProperty("worst_end_error_m", Sci(worst_end));
  RecordProperty("worst_plane_distance_m", Sci(worst_plane));
}

TEST(TwoBone, ATargetOutOfReachStraightensTheLimbTowardsIt) {
  const CharacterModel m = Human();
  Result<TwoBoneChain> chain = ResolveTwoBoneChain(m, "thigh_l", "shank_l", "ankle_l_link");
  ASSERT_TRUE(chain.ok());
  Eigen::VectorXd q = m.NeutralQ();
  q[m.q_index[static_cast<size_t>(chain->lower)]] = 0.7;
  Kinematics<double> kin;
  ForwardKinematics(m, m.NeutralQ().data(), kin);
  const Eigen::Vector3d A = kin.body[static_cast<size_t>(chain->upper)].p;
  const double reach = (kin.body[static_cast<size_t>(chain->end)].p - A).norm();
  const Eigen::Vector3d dir = Eigen::Vector3d(0.3, -0.2, -1.0).normalized();
  const Eigen::Vector3d T = A + (reach + 0.25) * dir;
  const TwoBoneReport rep =
      SolveTwoBone(m, chain.value(), T, A + Eigen::Vector3d(1, 0, 0), q.data());
  EXPECT_FALSE(rep.reachable);
  ForwardKinematics(m, q.data(), kin);
  const Eigen::Vector3d C = kin.body[static_cast<size_t>(chain->end)].p;
  EXPECT_NEAR((C - T).norm(), 0.25, 1e-12);
  EXPECT_NEAR(rep.residual, 0.25, 1e-12);
  EXPECT_NEAR((C - A).normalized().dot(dir), 1.0, 1e-14);
  EXPECT_NEAR(q[m.q_index[static_cast<size_t>(chain->lower)]], 0.0, 1e-12);
}

// the digest-003 §8 leg (thigh 0.45, shank 0.45, ankle 0.07 above the sole) as a BVH file:
// euler3 joints, and ball joints after ToQuaternionJoints
constexpr const char* kLegBvh = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT LeftUpLeg
  {
    OFFSET 0.09 -0.06 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT LeftLeg
    {
      OFFSET 0 -0.45 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT LeftFoot
      {
        OFFSET 0 -0.45 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        End Site
        {
          OFFSET 0 -0.06 0.13
        }
      }
    }
  }
}
MOTION
Frames: 1
Frame Time: 0.0333333
0 0.93 0 0 0 0 0 0 0 20 0 0 0 0 0
)";

TEST(TwoBone, EulerAndBallJointsOfABvhSkeletonReachExactly) {
  Result<BvhFile> file = ParseBvh(kLegBvh, "leg.bvh");
  ASSERT_TRUE(file.ok()) << file.status().message();
  BvhImportOptions opt;
  opt.scale = 1.0;
  Result<Motion> euler = BvhToCharacter(file.value(), opt);
  ASSERT_TRUE(euler.ok()) << euler.status().message();
  const Motion ball = ToQuaternionJoints(euler.value());
  for (const Motion* c : {static_cast<const Motion*>(&euler.value()), &ball}) {
    const CharacterModel& m = *c->model;
    // a BVH knee bends about its x axis
    Result<TwoBoneChain> chain = ResolveTwoBoneChain(m, "LeftUpLeg", "LeftLeg", "LeftFoot");
    ASSERT_TRUE(chain.ok()) << chain.status().message();
    chain->lower_axis = Eigen::Vector3d::UnitX();
    Eigen::VectorXd q = c->FrameVector(0);
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 30; ++trial) {
      Kinematics<double> kin;
      ForwardKinematics(m, q.data(), kin);
      const Eigen::Vector3d A = kin.body[static_cast<size_t>(chain->upper)].p;
      // world: Z up, the skeleton faces −Y (file +Z), so the knee's pole is in front at −Y
      const Eigen::Vector3d T =
          A + Eigen::Vector3d(0.15 * u(rng), 0.15 * u(rng), -0.75 + 0.07 * u(rng));
      const Eigen::Vector3d P = A + Eigen::Vector3d(0.1 * u(rng), -1.0, -0.3);
      const TwoBoneReport rep = SolveTwoBone(m, chain.value(), T, P, q.data());
      EXPECT_TRUE(rep.reachable);
      ForwardKinematics(m, q.data(), kin);
      EXPECT_LE((kin.body[static_cast<size_t>(chain->end)].p - T).norm(), 1e-12) << trial;
      EXPECT_LE(PlaneDistance(kin.body[static_cast<size_t>(chain->lower)].p, A, T, P), 1e-12);
    }
  }
}

TEST(TwoBone, OnTheCmuCaptureEveryFramesKneeAndAnkleAreReproduced) {
  // the capture's own ankle as the target and its own knee as the pole: with the bone lengths
  // fixed, the only solution puts the knee back where the capture has it
  Result<BvhFile> file = ReadBvh(std::string(CHOREO_DATA_DIR) + "/mocap/cmu_131_02.bvh");
  ASSERT_TRUE(file.ok()) << file.status().message();
  BvhImportOptions opt;
  opt.scale = 0.056444;
  Result<Motion> motion = BvhToCharacter(file.value(), opt);
  ASSERT_TRUE(motion.ok()) << motion.status().message();
  const CharacterModel& m = *motion->model;
  double worst_ankle = 0.0, worst_knee = 0.0, worst_dls = 0.0;
  for (const char* side : {"Left", "Right"}) {
    const std::string s = side;
    Result<TwoBoneChain> chain = ResolveTwoBoneChain(m, s + "Hip", s + "Knee", s + "Ankle");
    ASSERT_TRUE(chain.ok()) << chain.status().message();
    std::vector<IkTarget> toe(1);
    toe[0].body = m.FindBody(s + "Toe");
    IkWorkspace ws;
    for (size_t f = 0; f < motion->frame_count(); f += 25) {
      const Eigen::VectorXd captured = motion->FrameVector(f);
      Kinematics<double> kin;
      ForwardKinematics(m, captured.data(), kin);
      const Eigen::Vector3d K = kin.body[static_cast<size_t>(chain->lower)].p;
      const Eigen::Vector3d T = kin.body[static_cast<size_t>(chain->end)].p;
      toe[0].position = kin.body[static_cast<size_t>(toe[0].body)].p;
      // the root from the capture, every joint below it neutral
      Eigen::VectorXd q = m.NeutralQ();
      q.head(6) = captured.head(6);
      Eigen::VectorXd q_dls = q;
      const TwoBoneReport rep = SolveTwoBone(m, chain.value(), T, K, q.data());
      EXPECT_TRUE(rep.reachable) << side << " frame " << f;
      ForwardKinematics(m, q.data(), kin);
      worst_ankle = std::max(worst_ankle, (kin.body[static_cast<size_t>(chain->end)].p - T).norm());
      worst_knee = std::max(worst_knee, (kin.body[static_cast<size_t>(chain->lower)].p - K).norm());
      // the least-squares solver meets the toe joint from the same start
      const IkReport& r = SolveIk(m, toe, IkOptions{}, q_dls.data(), ws);
      EXPECT_TRUE(r.converged) << side << " frame " << f;
      ForwardKinematics(m, q_dls.data(), kin);
      worst_dls = std::max(worst_dls,
                           (kin.body[static_cast<size_t>(toe[0].body)].p - toe[0].position).norm());
    }
  }
  EXPECT_LE(worst_ankle, 1e-12);
  EXPECT_LE(worst_knee, 1e-9);
  EXPECT_LE(worst_dls, 1e-8);
  RecordProperty("worst_ankle_m", Sci(worst_ankle));
  RecordProperty("worst_knee_m", Sci(worst_knee));
  RecordProperty("worst_toe_dls_m", Sci(worst_dls));
}

TEST(TwoBone, BadChainsAreNamed) {
  const CharacterModel m = Human();
  Result<TwoBoneChain> r = ResolveTwoBoneChain(m, "thigh_l", "shin_l", "ankle_l_link");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(),
              HasSubstr("body 'shin_l' does not exist; did you mean 'shank_l'"));
  r = ResolveTwoBoneChain(m, "thigh_l", "shank_r", "ankle_r_link");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("'shank_r' is not below 'thigh_l'"));
  r = ResolveTwoBoneChain(m, "shank_l", "ankle_l_link", "foot_l");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("the upper joint of 'shank_l' is revolute"));
}

}  // namespace
}  // namespace choreo::sdk
