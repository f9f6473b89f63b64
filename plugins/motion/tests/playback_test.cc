// The playback character against the motion it plays: at every frame time of the CMU walk its
// body positions are the motion's forward kinematics (sdk::BodyPositions) to 1e-12 m, moved by
// the offset exactly, and its velocity is the manifold difference of successive poses; a looped
// motion starts again at its first frame and a held one keeps its last frame at rest; the
// 'q_target' slot and set_pose override the motion and hand back to it; the contact probe
// follows its two thresholds on a motion whose heights and speed are known; a motion that does
// not fit the named model, and a body list naming an unknown body, are refused with messages
// naming the file, the model and the coordinate or body.
#include "../playback.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

namespace choreo::motion {
namespace {

constexpr double kCmuUnit = 0.056444;  // m per unit of the CMU conversion

std::string CmuPath() { return std::string(CHOREO_DATA_DIR) + "/mocap/cmu_131_02.bvh"; }
std::string TestData(const std::string& name) {
  return std::string(CHOREO_TEST_DATA_DIR) + "/" + name;
}

class TestHost final : public sdk::Host {
 public:
  explicit TestHost(double dt) : dt_(dt) {}
  void Log(sdk::LogLevel, std::string_view message) override { log += std::string(message) + "\n"; }
  sdk::GeometryService& Geometry() override { std::abort(); }
  uint64_t Seed() const override { return 0; }
  const std::string& Name() const override { return name_; }
  sdk::Object* Lookup(const sdk::ObjectRef&) override { return nullptr; }
  glm::dvec3 Gravity() const override { return {0.0, 0.0, -9.81}; }
  double TimeStep() const override { return dt_; }
  std::string log;

 private:
  double dt_;
  std::string name_ = "player";
};

// one character's state, stepped the way the world steps a self-integrating simulator
struct Player {
  Playback& playback;
  std::vector<double> q, v, aux, commands;
  int64_t step = 0;
  double dt;
  Player(Playback& p, double step_dt) : playback(p), dt(step_dt) {
    const sdk::StateLayout layout = p.Layout();
    q.resize(static_cast<size_t>(layout.nq));
    v.resize(static_cast<size_t>(layout.nv));
    aux.resize(static_cast<size_t>(layout.naux));
    commands.assign(static_cast<size_t>(layout.nq), std::numeric_limits<double>::quiet_NaN());
    p.InitState({q, v, aux});
  }
  void Step() {
    sdk::StepContext ctx;
    ctx.dt = dt;
    ctx.step = step;
    ctx.time = static_cast<double>(step) * dt;
    playback.Step(ctx, {q, v, aux}, commands);
    ++step;
  }
  std::vector<Eigen::Vector3d> BodyPositions() const {
    sdk::Kinematics<double> kin;
    sdk::ForwardKinematics(playback.Model(), q.data(), kin);
    std::vector<Eigen::Vector3d> out;
    for (const sdk::Pose<double>& p : kin.body) out.push_back(p.p);
    return out;
  }
  std::vector<double> Probe(const std::string& name) {
    sdk::Interface interface;
    playback.DescribeInterface(interface);
    for (const sdk::Probe& p : interface.probes) {
      if (p.name != name) continue;
      sdk::ProbeValue value;
      p.read({q, v, aux}, value);
      return value.data;
    }
    ADD_FAILURE() << "no probe '" << name << "'";
    return {};
  }
  sdk::Status Act(const std::string& name, const std::vector<double>& args) {
    sdk::Interface interface;
    playback.DescribeInterface(interface);
    for (const sdk::Action& a : interface.actions) {
      if (a.name == name) return a.apply({q, v, aux}, args);
    }
    return sdk::Status::Error("no action '" + name + "'");
  }
};

// the largest distance between frame `frame` of the motion's body positions (moved by `offset`)
// and the player's current bodies
double BodyError(const std::vector<Eigen::Vector3d>& motion_bodies, size_t bodies, size_t frame,
                 const Player& player, const Eigen::Vector3d& offset = Eigen::Vector3d::Zero()) {
  const std::vector<Eigen::Vector3d> now = player.BodyPositions();
  double worst = 0.0;
  for (size_t b = 0; b < bodies; ++b) {
    worst = std::max(worst, (now[b] - (motion_bodies[frame * bodies + b] + offset)).norm());
  }
  return worst;
}

sdk::Motion ReadTestMotion(const std::string& path, double scale) {
  sdk::MotionReadOptions options;
  options.scale = scale;
  auto motion = sdk::ReadMotion(path, options);
  EXPECT_TRUE(motion.ok()) << motion.status().message();
  return motion.ok() ? std::move(motion).value() : sdk::Motion();
}

TEST(Playback, ReproducesTheCmuWalksBodyPositionsAtEveryFrameTime) {
  const std::string path = CmuPath();
  const sdk::Motion motion = ReadTestMotion(path, kCmuUnit);
  ASSERT_EQ(motion.frame_count(), 1247u);
  const size_t bodies = motion.model->bodies.size();
  const std::vector<Eigen::Vector3d> expected = sdk::BodyPositions(motion);
  // one step per frame, then two steps per frame (every other step lands on a frame time)
  for (int per_frame : {1, 2}) {
    const double dt = 1.0 / (per_frame * motion.fps);
    PlaybackSettings settings;
    settings.end = PlaybackEnd::kHold;
    Playback playback(motion, settings, dt);
    Player player(playback, dt);
    double worst = BodyError(expected, bodies, 0, player);
    double worst_v = 0.0;
    std::vector<double> before = player.q, v(static_cast<size_t>(motion.model->nv));
    for (size_t k = 1; k < motion.frame_count(); ++k) {
      for (int s = 0; s < per_frame; ++s) {
        before = player.q;
        player.Step();
      }
      worst = std::max(worst, BodyError(expected, bodies, k, player));
      // the velocity is the manifold difference of the last two poses
      motion.model->Difference(before.data(), player.q.data(), dt, v.data());
      for (size_t i = 0; i < v.size(); ++i)
        worst_v = std::max(worst_v, std::abs(v[i] - player.v[i]));
    }
    std::printf(
        "playback of cmu_131_02, %d step(s) per frame: worst body error %.3g m, "
        "velocity %.3g\n",
        per_frame, worst, worst_v);
    EXPECT_LE(worst, 1e-12);
    EXPECT_EQ(worst_v, 0.0);
  }
}

TEST(Playback, TheOffsetMovesEveryBodyByExactlyThatTranslation) {
  const sdk::Motion motion = ReadTestMotion(TestData("bvh/walk_small.bvh"), 0.01);
  ASSERT_GT(motion.frame_count(), 2u);
  const size_t bodies = motion.model->bodies.size();
  const std::vector<Eigen::Vector3d> expected = sdk::BodyPositions(motion);
  PlaybackSettings settings;
  settings.end = PlaybackEnd::kHold;  // (a loop shows frame 0 at the last frame's time)
  settings.offset = {1.5, -0.75, 0.25};
  const Eigen::Vector3d offset(1.5, -0.75, 0.25);
  const double dt = 1.0 / motion.fps;
  Playback playback(motion, settings, dt);
  Player player(playback, dt);
  EXPECT_LE(BodyError(expected, bodies, 0, player, offset), 1e-12);
  for (size_t k = 1; k < motion.frame_count(); ++k) {
    player.Step();
    EXPECT_LE(BodyError(expected, bodies, k, player, offset), 1e-12) << "frame " << k;
  }

  // a fixed-base rig has no root coordinates to take the offset: its model carries it
  auto arm = sdk::BuiltinCharacter("rig_arm2");
  ASSERT_TRUE(arm.ok()) << arm.status().message();
  auto model = std::make_shared<const sdk::CharacterModel>(arm.value());
  sdk::Motion swing(model, 10.0, 5);
  for (size_t k = 0; k < swing.frame_count(); ++k) {
    for (int i = 0; i < model->nq; ++i) swing.frame(k)[i] = 0.1 * static_cast<double>(k + i);
  }
  const std::vector<Eigen::Vector3d> plain = sdk::BodyPositions(swing);
  Playback moved(swing, settings, 0.1);
  Player arm_player(moved, 0.1);
  for (size_t k = 0; k < swing.frame_count(); ++k) {
    EXPECT_LE(BodyError(plain, model->bodies.size(), k, arm_player, offset), 1e-12) << k;
    arm_player.Step();
  }
}

TEST(Playback, ALoopStartsAgainAtTheFirstFrameAndAHoldKeepsTheLastAtRest) {
  const sdk::Motion motion = ReadTestMotion(TestData("bvh/walk_small.bvh"), 0.01);
  const size_t n = motion.frame_count();
  ASSERT_GT(n, 4u);
  const size_t bodies = motion.model->bodies.size();
  const std::vector<Eigen::Vector3d> expected = sdk::BodyPositions(motion);
  const double dt = 1.0 / motion.fps;
  PlaybackSettings loop, hold;
  hold.end = PlaybackEnd::kHold;
  Playback looped(motion, loop, dt), held(motion, hold, dt);
  Player a(looped, dt), b(held, dt);
  std::vector<double> v_before_seam;
  // n - 1 steps reach the last frame, whose time is the duration; the loop shows frame 0 there
  for (size_t k = 1; k <= n + 2; ++k) {
    v_before_seam = a.v;
    a.Step();
    b.Step();
    const size_t loop_frame = k % (n - 1), hold_frame = std::min(k, n - 1);
    EXPECT_LE(BodyError(expected, bodies, loop_frame, a), 1e-12) << "step " << k;
    EXPECT_LE(BodyError(expected, bodies, hold_frame, b), 1e-12) << "step " << k;
    if (k == n - 1) {
      // the step across the seam keeps the velocity it had instead of the jump back
      EXPECT_EQ(a.v, v_before_seam);
    }
    if (k > n - 1) {
      for (double x : b.v) EXPECT_NEAR(x, 0.0, 1e-12) << "held at step " << k;
    }
  }
  EXPECT_NEAR(a.Probe("motion_time")[0], 3.0 / motion.fps, 1e-12);
  EXPECT_NEAR(b.Probe("motion_time")[0], motion.duration(), 1e-12);

  // half speed from a start time: world time t shows motion time start + t / 2
  PlaybackSettings slow;
  slow.speed = 0.5;
  slow.start = 2.0 / motion.fps;
  Playback slower(motion, slow, dt);
  Player c(slower, dt);
  for (int k = 0; k < 4; ++k) c.Step();
  EXPECT_LE(BodyError(expected, bodies, 4, c), 1e-12);  // 2 + 4 / 2 frames
}

TEST(Playback, QTargetAndSetPoseOverrideTheMotionAndHandBack) {
  const sdk::Motion motion = ReadTestMotion(TestData("bvh/walk_small.bvh"), 0.01);
  const size_t bodies = motion.model->bodies.size();
  const std::vector<Eigen::Vector3d> expected = sdk::BodyPositions(motion);
  const double dt = 1.0 / motion.fps;
  PlaybackSettings settings;
  settings.offset = {0.0, 2.0, 0.0};
  const Eigen::Vector3d offset(0.0, 2.0, 0.0);
  Playback playback(motion, settings, dt);
  Player p(playback, dt);
  const size_t nq = static_cast<size_t>(motion.nq());
  ASSERT_EQ(playback.CommandSlots().size(), 1u);
  EXPECT_EQ(playback.CommandSlots()[0].name, "q_target");
  EXPECT_EQ(playback.CommandSlots()[0].size, motion.nq());
  EXPECT_TRUE(std::isnan(playback.CommandSlots()[0].initial));

  // a controller writes frame 7: the character shows it (moved by the offset) whatever the time
  p.commands.assign(motion.frame(7), motion.frame(7) + nq);
  p.Step();
  p.Step();
  EXPECT_LE(BodyError(expected, bodies, 7, p, offset), 1e-12);
  EXPECT_EQ(p.Probe("source")[0], 2.0);
  for (double x : p.v) EXPECT_NEAR(x, 0.0, 1e-12);  // the same pose twice: at rest
  // NaN hands back to the motion at the world time
  p.commands.assign(nq, std::numeric_limits<double>::quiet_NaN());
  p.Step();
  EXPECT_LE(BodyError(expected, bodies, 3, p, offset), 1e-12);
  EXPECT_EQ(p.Probe("source")[0], 0.0);

  // set_pose holds a pose until release_pose
  ASSERT_TRUE(p.Act("set_pose", std::vector<double>(motion.frame(9), motion.frame(9) + nq)).ok());
  p.Step();
  EXPECT_LE(BodyError(expected, bodies, 9, p, offset), 1e-12);
  EXPECT_EQ(p.Probe("source")[0], 1.0);
  ASSERT_TRUE(p.Act("release_pose", {}).ok());
  p.Step();
  EXPECT_LE(BodyError(expected, bodies, 5, p, offset), 1e-12);

  // a pose of the wrong size names the character, the sizes and the coordinates
  const sdk::Status wrong = p.Act("set_pose", std::vector<double>(nq - 3, 0.0));
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.message().find("needs " + std::to_string(nq) + " values"), std::string::npos)
      << wrong.message();
  EXPECT_NE(wrong.message().find("got " + std::to_string(nq - 3)), std::string::npos)
      << wrong.message();
  EXPECT_NE(wrong.message().find("Hips:x"), std::string::npos) << wrong.message();
}

TEST(Playback, TheContactProbeFollowsTheHeightAndSpeedThresholds) {
  // frame 0 of the small walk, lifted so that its lowest contact sphere touches z = 0, slid
  // along x at a constant speed: every point moves at that speed, and each one's height is known
  const sdk::Motion walk = ReadTestMotion(TestData("bvh/walk_small.bvh"), 0.01);
  const sdk::CharacterModel& model = *walk.model;
  ASSERT_EQ(model.bodies[0].joint.type, sdk::JointType::kFree);
  ASSERT_GT(model.contacts.size(), 2u);
  sdk::Kinematics<double> kin;
  sdk::ForwardKinematics(model, walk.frame(0), kin);
  std::vector<double> height;
  for (const sdk::ContactPoint& c : model.contacts) {
    height.push_back(sdk::PointPosition(kin, c.body, c.position).z() - c.radius);
  }
  const double lowest = *std::min_element(height.begin(), height.end());
  for (double speed : {0.1, 0.3}) {
    for (double lift : {0.0, 0.03, 0.05}) {
      sdk::Motion slide(walk.model, 30.0, 10);
      for (size_t k = 0; k < slide.frame_count(); ++k) {
        std::copy(walk.frame(0), walk.frame(0) + walk.nq(), slide.frame(k));
        slide.frame(k)[0] += speed * static_cast<double>(k) / slide.fps;
        slide.frame(k)[2] += lift - lowest;
      }
      PlaybackSettings settings;
      Playback playback(slide, settings, 1.0 / slide.fps);
      Player p(playback, 1.0 / slide.fps);
      p.Step();
      const std::vector<double> contacts = p.Probe("contacts");
      ASSERT_EQ(contacts.size(), model.contacts.size());
      int touching = 0;
      for (size_t c = 0; c < contacts.size(); ++c) {
        const double h = height[c] - lowest + lift;
        const bool expected = h < settings.contact_height && speed < settings.contact_speed;
        EXPECT_EQ(contacts[c], expected ? 1.0 : 0.0)
            << "contact " << c << " at " << h << " m, " << speed << " m/s";
        touching += expected ? 1 : 0;
      }
      if (speed < 0.2 && lift < 0.04) {
        EXPECT_GT(touching, 0);
      }
    }
  }
}

TEST(Playback, WithoutAMotionItHoldsTheModelsNeutralPose) {
  TestHost host(0.01);
  PlaybackSettings settings;  // no motion, no model: the built-in human
  Playback playback(settings, host);
  EXPECT_EQ(playback.Model().name, "human");
  Player p(playback, 0.01);
  const Eigen::VectorXd neutral = playback.Model().NeutralQ();
  for (int k = 0; k < 3; ++k) p.Step();
  for (size_t i = 0; i < p.q.size(); ++i) EXPECT_EQ(p.q[i], neutral[static_cast<Eigen::Index>(i)]);
  for (double x : p.v) EXPECT_EQ(x, 0.0);
  EXPECT_EQ(static_cast<sdk::Object&>(playback).As<sdk::CharacterAbility>(), &playback);
}

TEST(Playback, AMotionThatDoesNotFitTheNamedModelIsRefusedNamingBoth) {
  TestHost host(0.01);
  PlaybackSettings settings;
  settings.motion =
      std::make_shared<const sdk::Motion>(ReadTestMotion(TestData("bvh/walk_small.bvh"), 0.01));
  settings.model = "human";
  auto motion = LoadPlaybackMotion(settings, host);
  ASSERT_FALSE(motion.ok());
  const std::string& m = motion.status().message();
  EXPECT_NE(m.find("parameter 'model' = 'human' does not fit parameter 'motion'"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("walk_small.bvh"), std::string::npos) << m;
  EXPECT_NE(m.find("coordinate 0"), std::string::npos) << m;
  EXPECT_NE(m.find("coordinates"), std::string::npos) << m;  // the counts differ too

  // the same skeleton as a model (Euler joints, as a .bvh model loads) fits: the quaternion
  // motion is converted onto it
  settings.model = TestData("bvh/walk_small.bvh");
  auto fits = LoadPlaybackMotion(settings, host);
  ASSERT_TRUE(fits.ok()) << fits.status().message();
  EXPECT_EQ(fits.value().model->bodies[0].joint.type, sdk::JointType::kFreeEuler);

  settings.model = "";
  settings.bodies = "Hips, NoSuchBone";
  try {
    Playback playback(settings, host);
    ADD_FAILURE() << "an unknown body was accepted";
  } catch (const sdk::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("parameter 'bodies'"), std::string::npos) << what;
    EXPECT_NE(what.find("no body 'NoSuchBone'"), std::string::npos) << what;
    EXPECT_NE(what.find("Hips"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace choreo::motion
