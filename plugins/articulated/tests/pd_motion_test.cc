// The PD controller with a motion as its time-varying target, through the plugin's own classes:
// a hinge driven along q*(t) = A sin ωt settles into the tracking error of the analytic forced
// oscillator I ë + kd ė + kp e = I q̈* (which needs v* from the motion: with v* = 0 the error is
// several times larger); the CMU walk tracked on a character of its own skeleton with the root
// held on the motion by root = track stays within a measured joint-angle and body-position
// error; a motion of another skeleton is refused naming the controller, the character and the
// first coordinate that differs; root = track on a character without a root_force slot is
// refused at prepare; the root_force slot pushes a free root by Newton's second law.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdlib>
#include <string>
#include <vector>

#include "../character.h"
#include "../pd.h"
#include "choreo/sdk/kinematics.h"

namespace choreo::articulated {
namespace {

constexpr double kCmuUnit = 0.056444;  // m per unit of the CMU conversion
constexpr double kArmature = 0.02;     // kg·m², see TracksTheCmuWalk...
// measured when written (3 s, dt = 1e-3, default gains): joint RMS 0.044 rad, body error mean
// 0.0185 m, worst 0.23 m (a hand swinging loose: its clamped gains are soft); the bounds are
// about 1.5 times those
constexpr double kCmuJointRmsBound = 0.07, kCmuBodyMeanBound = 0.03, kCmuBodyWorstBound = 0.35;

std::string CmuPath() { return std::string(CHOREO_DATA_DIR) + "/mocap/cmu_131_02.bvh"; }

class TestHost final : public sdk::Host {
 public:
  TestHost(sdk::Object* object, double dt) : object_(object), dt_(dt) {}
  void Log(sdk::LogLevel, std::string_view message) override { log += std::string(message) + "\n"; }
  sdk::GeometryService& Geometry() override { std::abort(); }
  uint64_t Seed() const override { return 0; }
  const std::string& Name() const override { return name_; }
  sdk::Object* Lookup(const sdk::ObjectRef& ref) override {
    return ref.name == "body" ? object_ : nullptr;
  }
  glm::dvec3 Gravity() const override { return {0.0, 0.0, gravity}; }
  double TimeStep() const override { return dt_; }
  std::string log;
  double gravity = -9.81;

 private:
  sdk::Object* object_;
  double dt_;
  std::string name_ = "tracker";
};

// the controller's view of a scene holding one character (world object 0) whose command array
// is `torque` (nv) then, when it has one, `root_force`
class OneCharacter final : public sdk::PrepareContext, public sdk::WorldAccess {
 public:
  OneCharacter(const std::vector<double>* q, const std::vector<double>* v, int nv, int roots)
      : q_(q), v_(v), nv_(nv), roots_(roots) {}
  sdk::Result<sdk::CommandBinding> BindCommand(const sdk::ObjectRef&,
                                               std::string_view slot) override {
    if (slot == "torque") return sdk::CommandBinding{0, nv_};
    if (slot == "root_force" && roots_ > 0) return sdk::CommandBinding{1, roots_};
    return sdk::Status::Error("simulator 'body' has no command slot '" + std::string(slot) + "'");
  }
  sdk::Result<sdk::Simulator*> SimulatorOf(const sdk::ObjectRef&) override {
    return sdk::Status::Error("not used");
  }
  sdk::Result<uint32_t> IndexOf(const sdk::ObjectRef&) override { return 0u; }
  sdk::ConstStateView StateOf(uint32_t) const override { return {*q_, *v_, {}}; }

 private:
  const std::vector<double>* q_;
  const std::vector<double>* v_;
  int32_t nv_, roots_;
};

sdk::ObjectRef BodyRef() {
  sdk::ObjectRef ref;
  ref.name = "body";
  return ref;
}

// a character and its PD controller stepped by semi-implicit Euler, as the kernel's integrator
// of that name steps them
struct Tracking {
  ArticulatedCharacter& body;
  PdController& pd;
  std::vector<double> q, v, aux, pd_aux, commands, a;
  int nv, roots;
  OneCharacter scene;
  double dt;
  int64_t step = 0;
  Tracking(ArticulatedCharacter& b, PdController& p, double step_dt, int root_count)
      : body(b),
        pd(p),
        nv(b.Model().nv),
        roots(root_count),
        scene(&q, &v, b.Model().nv, root_count),
        dt(step_dt) {
    q.resize(static_cast<size_t>(b.Model().nq));
    v.resize(static_cast<size_t>(nv));
    aux.resize(static_cast<size_t>(b.Layout().naux));
    pd_aux.resize(static_cast<size_t>(p.Layout().naux));
    commands.resize(static_cast<size_t>(nv + roots));
    a.resize(static_cast<size_t>(nv));
    b.InitState({q, v, aux});
    p.InitState({{}, {}, pd_aux});
  }
  sdk::Status Prepare() { return pd.Prepare(scene); }
  void Step(double gravity) {
    sdk::StepContext ctx;
    ctx.dt = dt;
    ctx.step = step;
    ctx.time = static_cast<double>(step) * dt;
    ctx.gravity = {0.0, 0.0, gravity};
    ctx.world = &scene;
    std::fill(commands.begin(), commands.end(), 0.0);  // additive slots start each step at zero
    const std::span<double> all(commands);
    const sdk::BoundCommand bound[2] = {
        {all.subspan(0, static_cast<size_t>(nv)), "torque", "body"},
        {all.subspan(static_cast<size_t>(nv)), "root_force", "body"}};
    pd.Compute(ctx, {{}, {}, pd_aux}, sdk::CommandView({bound, roots > 0 ? 2u : 1u}));
    body.Accelerations(ctx, {q, v, aux}, commands, a);
    for (int i = 0; i < nv; ++i) v[static_cast<size_t>(i)] += dt * a[static_cast<size_t>(i)];
    body.Integrate(q, v, dt);
    body.Project(ctx, {}, {q, v, aux});
    ++step;
  }
};

constexpr double kMass = 1.5, kArm = 0.4, kIxx = 0.02;

sdk::CharacterModel Pendulum() {
  sdk::CharacterModel m;
  m.name = "pendulum";
  sdk::Body body;
  body.name = "arm";
  body.parent = -1;
  body.joint.type = sdk::JointType::kRevolute;
  body.joint.name = "hinge";
  body.joint.axis = Eigen::Vector3d::UnitX();
  body.mass = kMass;
  body.com = Eigen::Vector3d(0.0, 0.0, -kArm);
  body.inertia = Eigen::Vector3d(kIxx, kIxx, 0.01).asDiagonal();
  m.bodies.push_back(body);
  EXPECT_TRUE(m.Validate().ok());
  return m;
}

TEST(PdMotion, AHingeAlongASineSettlesIntoTheForcedOscillatorsTrackingError) {
  // no gravity: the hinge's equation is I θ̈ = kp (θ* − θ) + kd (θ̇* − θ̇), so the error
  // e = θ* − θ obeys I ë + kd ė + kp e = I θ̈*, and for θ* = A sin ωt its amplitude is
  // I ω² A / |kp − I ω² + i kd ω|
  constexpr double kDt = 1e-3, kKp = 20.0, kKd = 2.0, kA = 0.5, kOmega = 2.0 * M_PI;
  const double inertia = kIxx + kMass * kArm * kArm;
  auto model = std::make_shared<const sdk::CharacterModel>(Pendulum());
  sdk::Motion sine(model, 1.0 / kDt, 12001);
  for (size_t k = 0; k < sine.frame_count(); ++k) {
    sine.frame(k)[0] = kA * std::sin(kOmega * static_cast<double>(k) * kDt);
  }
  ArticulatedCharacter arm(*model, ContactSettings{false});
  TestHost host(&arm, kDt);
  PdSettings settings;
  settings.target = BodyRef();
  settings.kp = kKp;
  settings.kd = kKd;
  settings.motion_end = PdMotionEnd::kHold;
  settings.motion = std::make_shared<const sdk::Motion>(sine);
  PdController pd(settings, host);
  Tracking run(arm, pd, kDt, 0);
  ASSERT_TRUE(run.Prepare().ok());
  run.v[0] = kA * kOmega;  // start on the motion
  double amplitude = 0.0;
  const int steps = 12000;
  for (int k = 0; k < steps; ++k) {
    run.Step(0.0);
    if (k >= steps - 2000) {  // the last two periods, long after the transient (kd/2I ≈ 4 /s)
      const double target = kA * std::sin(kOmega * static_cast<double>(k + 1) * kDt);
      amplitude = std::max(amplitude, std::abs(target - run.q[0]));
    }
  }
  const std::complex<double> denominator(kKp - inertia * kOmega * kOmega, kKd * kOmega);
  const double expected = inertia * kOmega * kOmega * kA / std::abs(denominator);
  // without v* (the damper pulling towards rest) the error would be this instead
  const double without_v = std::abs(std::complex<double>(inertia * kOmega * kOmega, kKd * kOmega)) *
                           kA / std::abs(denominator);
  std::printf("pd along a sine: error amplitude %.5f rad, analytic %.5f (%.5f without v*)\n",
              amplitude, expected, without_v);
  EXPECT_NEAR(amplitude, expected, 0.02 * expected);
  EXPECT_GT(without_v, 1.5 * expected);
}

TEST(PdMotion, TracksTheCmuWalkWithTheRootHeldOnTheMotionWithinTheMeasuredError) {
  const std::string path = CmuPath();
  sdk::MotionReadOptions options;
  options.scale = kCmuUnit;
  auto read = sdk::ReadMotion(path, options);
  ASSERT_TRUE(read.ok()) << read.status().message();
  const sdk::Motion& motion = read.value();
  // the character is the capture's own skeleton (its capsule masses), in free space: the
  // hand of god on the root (root = track) stands in for the ground reaction the feet would need,
  // so what is measured is how well the joint PD follows the joints
  //
  // The capsule bodies BvhToCharacter gives this skeleton are far from a human's (hips and chest
  // 0.1 to 0.17 kg between 3.6 kg thighs), and a chain of such light bodies between stiff joints
  // is unstable at any step even under the PD's per-joint clamp kp <= I/(4 dt^2) (measured: NaN
  // within 0.1 s at dt = 1e-3, 2e-4 and 1e-4). A rotor inertia (armature) of 0.02 kg*m^2 on
  // every joint stands in for the segment inertias those bodies lack (it still blows up at
  // 0.003). De Leva bodies (sdk::ApplyDeLevaBodies, 75 kg) do not make it unnecessary: with them
  // and an armature of 0 or 0.002 the tracking diverged (NaN) within the 3 s as well. The
  // character choreo.articulated.character builds from a .bvh file is worse off: its Euler joints
  // (a middle angle of 70-76 degrees in tests/data/bvh/walk_small.bvh) make the mass matrix
  // nearly singular, and the PD blew up within 0.01 s along that walk at every gain tried (kp 1
  // to 500, dt 1e-3 to 1e-4, both engines), so the tracking test uses quaternion joints.
  sdk::CharacterModel model = *motion.model;
  for (sdk::Body& b : model.bodies) b.joint.armature = kArmature;
  ArticulatedCharacter character(model, ContactSettings{false});
  constexpr double kDt = 1e-3, kSeconds = 3.0;
  TestHost host(&character, kDt);
  PdSettings settings;
  settings.target = BodyRef();
  settings.motion = std::make_shared<const sdk::Motion>(motion);
  settings.root = PdRoot::kTrack;
  PdController pd(settings, host);
  int roots = 0;
  for (bool u : model.UnactuatedVelocities()) roots += u ? 1 : 0;
  ASSERT_EQ(roots, 6);
  Tracking run(character, pd, kDt, roots);
  ASSERT_TRUE(run.Prepare().ok());
  // start on the motion's first frame, at its velocity
  std::copy(motion.frame(0), motion.frame(0) + motion.nq(), run.q.begin());
  const std::vector<double> velocities = sdk::Velocities(motion);
  std::copy(velocities.begin(), velocities.begin() + model.nv, run.v.begin());

  const std::vector<bool> unactuated = model.UnactuatedVelocities();
  std::vector<double> target(static_cast<size_t>(model.nq)),
      target_v(static_cast<size_t>(model.nv)), error(static_cast<size_t>(model.nv));
  sdk::Kinematics<double> kin, kin_target;
  double sum_sq = 0.0, worst_joint = 0.0, worst_body = 0.0, sum_body = 0.0;
  int64_t joint_samples = 0, body_samples = 0;
  const int steps = static_cast<int>(kSeconds / kDt);
  for (int k = 0; k < steps; ++k) {
    run.Step(-9.81);
    ASSERT_TRUE(pd.MotionTarget(static_cast<double>(k + 1) * kDt, target.data(), target_v.data()));
    model.Difference(run.q.data(), target.data(), 1.0, error.data());
    for (size_t i = 0; i < error.size(); ++i) {
      if (unactuated[i]) continue;
      sum_sq += error[i] * error[i];
      worst_joint = std::max(worst_joint, std::abs(error[i]));
      ++joint_samples;
    }
    sdk::ForwardKinematics(model, run.q.data(), kin);
    sdk::ForwardKinematics(model, target.data(), kin_target);
    for (size_t b = 0; b < kin.body.size(); ++b) {
      const double d = (kin.body[b].p - kin_target.body[b].p).norm();
      worst_body = std::max(worst_body, d);
      sum_body += d;
      ++body_samples;
    }
  }
  const double rms = std::sqrt(sum_sq / static_cast<double>(joint_samples));
  const double mean_body = sum_body / static_cast<double>(body_samples);
  std::printf(
      "pd tracking of cmu_131_02 for %.1f s (root tracked, %d velocities): joint RMS "
      "%.4f rad, worst joint %.4f rad; body error mean %.4f m, worst %.4f m\n",
      kSeconds, model.nv, rms, worst_joint, mean_body, worst_body);
  EXPECT_LT(rms, kCmuJointRmsBound);
  EXPECT_LT(mean_body, kCmuBodyMeanBound);
  EXPECT_LT(worst_body, kCmuBodyWorstBound);
}

TEST(PdMotion, AMotionOfAnotherSkeletonIsRefusedNamingTheControllerAndTheCoordinate) {
  const std::string path = std::string(CHOREO_TEST_DATA_DIR) + "/bvh/walk_small.bvh";
  auto human = sdk::BuiltinCharacter("human");
  ASSERT_TRUE(human.ok());
  ArticulatedCharacter character(human.value(), ContactSettings{false});
  TestHost host(&character, 1e-3);
  PdSettings settings;
  settings.target = BodyRef();
  sdk::MotionReadOptions read;
  read.scale = 0.01;
  auto walk = sdk::ReadMotion(path, read);
  ASSERT_TRUE(walk.ok()) << walk.status().message();
  settings.motion = std::make_shared<const sdk::Motion>(walk.value());
  try {
    PdController pd(settings, host);
    ADD_FAILURE() << "a motion of another skeleton was accepted";
  } catch (const sdk::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("parameter 'motion' = '" + path + "' does not fit character 'body'"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("PD controller 'tracker'"), std::string::npos) << m;
    EXPECT_NE(m.find("coordinate 0 is"), std::string::npos) << m;
    EXPECT_NE(m.find("'Hips:x' in the motion"), std::string::npos) << m;
  }
}

TEST(PdMotion, RootTrackingNeedsARootForceSlot) {
  ArticulatedCharacter arm(Pendulum(), ContactSettings{false});
  TestHost host(&arm, 1e-3);
  PdSettings settings;
  settings.target = BodyRef();
  settings.root = PdRoot::kTrack;
  PdController pd(settings, host);
  std::vector<double> q(1), v(1);
  OneCharacter scene(&q, &v, 1, 0);
  const sdk::Status ok = pd.Prepare(scene);
  ASSERT_FALSE(ok.ok());
  EXPECT_NE(ok.message().find("parameter 'root' = 'track' needs a 'root_force' slot on 'body'"),
            std::string::npos)
      << ok.message();
  // the articulated character has the slot exactly when its root is free
  EXPECT_EQ(arm.CommandSlots().size(), 1u);
  ArticulatedCharacter human(sdk::BuiltinCharacter("human").value(), ContactSettings{false});
  ASSERT_EQ(human.CommandSlots().size(), 2u);
  EXPECT_EQ(human.CommandSlots()[1].name, "root_force");
  EXPECT_EQ(human.CommandSlots()[1].size, 6);

  // the slot after 'torque' pushes the free root: Newton's second law on the whole body's
  // linear momentum, F·t (no gravity, no contact); to O(dt), since the force at the root's
  // origin also turns the body and the step takes the momentum at the old pose
  const sdk::CharacterModel& m = human.Model();
  std::vector<double> hq(static_cast<size_t>(m.nq)), hv(static_cast<size_t>(m.nv)),
      haux(static_cast<size_t>(human.Layout().naux)), ha(static_cast<size_t>(m.nv));
  human.InitState({hq, hv, haux});
  std::vector<double> commands(static_cast<size_t>(m.nv) + 6, 0.0);
  commands[static_cast<size_t>(m.nv) + 0] = 2.0;
  commands[static_cast<size_t>(m.nv) + 1] = -1.0;
  sdk::StepContext ctx;
  ctx.gravity = glm::dvec3(0.0);
  for (int k = 0; k < 100; ++k) {
    human.Accelerations(ctx, {hq, hv, haux}, commands, ha);
    for (size_t i = 0; i < hv.size(); ++i) hv[i] += 1e-3 * ha[i];
    human.Integrate(hq, hv, 1e-3);
  }
  const sdk::MomentumSummary p = sdk::ComputeMomentum(m, hq.data(), hv.data());
  EXPECT_NEAR(p.linear.x(), 2.0 * 0.1, 1e-4);
  EXPECT_NEAR(p.linear.y(), -1.0 * 0.1, 1e-4);
  EXPECT_NEAR(p.linear.z(), 0.0, 1e-4);
}

}  // namespace
}  // namespace choreo::articulated
