// The PD controller, the stability fit of the character's springs and the character's Jacobian,
// each through the plugin's own classes: a hinge held by PD against gravity settles where the
// analytic static balance kp·(θ* − θ) = m·g·r·sin θ puts it; gains above kp ≤ I/(4dt²),
// kd ≤ I/(2dt) are clamped to exactly that and those below are kept; FitToStep's contact, limit
// and damping values obey the same bounds; the finite-difference Jacobian predicts the change of
// the accelerations along a tangent direction taken through Integrate, to second order.
#include "../character.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "../pd.h"
#include "choreo/sdk/dynamics.h"

namespace choreo::articulated {
namespace {

using sdk::Body;
using sdk::CharacterModel;
using sdk::JointType;

constexpr double kMass = 1.5, kArm = 0.4, kG = 9.81, kIxx = 0.02;

// one rigid arm on a hinge about x fixed to the world; the centre of mass hangs kArm below it
CharacterModel Pendulum() {
  CharacterModel m;
  m.name = "pendulum";
  Body body;
  body.name = "arm";
  body.parent = -1;
  body.joint.type = JointType::kRevolute;
  body.joint.name = "hinge";
  body.joint.axis = Eigen::Vector3d::UnitX();
  body.mass = kMass;
  body.com = Eigen::Vector3d(0.0, 0.0, -kArm);
  body.inertia = Eigen::Vector3d(kIxx, kIxx, 0.01).asDiagonal();
  m.bodies.push_back(body);
  const sdk::Status ok = m.Validate();
  EXPECT_TRUE(ok.ok()) << ok.message();
  return m;
}

class TestHost final : public sdk::Host {
 public:
  TestHost(sdk::Object* object, double dt) : object_(object), dt_(dt) {}
  void Log(sdk::LogLevel level, std::string_view message) override {
    log += std::string(message) + "\n";
    last_level = level;
  }
  sdk::GeometryService& Geometry() override { std::abort(); }
  uint64_t Seed() const override { return 0; }
  const std::string& Name() const override { return name_; }
  sdk::Object* Lookup(const sdk::ObjectRef& ref) override {
    return ref.name == "body" ? object_ : nullptr;
  }
  glm::dvec3 Gravity() const override { return {0.0, 0.0, -kG}; }
  double TimeStep() const override { return dt_; }
  std::string log;
  sdk::LogLevel last_level = sdk::LogLevel::kDebug;

 private:
  sdk::Object* object_;
  double dt_;
  std::string name_ = "pd";
};

// the controller's view of the scene: the character is world object 0, its torque slot command 0
class OneCharacter final : public sdk::PrepareContext, public sdk::WorldAccess {
 public:
  explicit OneCharacter(const std::vector<double>* q, const std::vector<double>* v)
      : q_(q), v_(v) {}
  sdk::Result<sdk::CommandBinding> BindCommand(const sdk::ObjectRef&, std::string_view) override {
    return sdk::CommandBinding{0, static_cast<int32_t>(v_->size())};
  }
  sdk::Result<sdk::Simulator*> SimulatorOf(const sdk::ObjectRef&) override {
    return sdk::Status::Error("not used");
  }
  sdk::Result<uint32_t> IndexOf(const sdk::ObjectRef&) override { return 0u; }
  sdk::ConstStateView StateOf(uint32_t) const override { return {*q_, *v_, {}}; }

 private:
  const std::vector<double>* q_;
  const std::vector<double>* v_;
};

sdk::ObjectRef BodyRef() {
  sdk::ObjectRef ref;
  ref.name = "body";
  return ref;
}

std::vector<double> ProbeOf(sdk::Object& object, const std::string& name) {
  sdk::Interface interface;
  object.DescribeInterface(interface);
  for (const sdk::Probe& p : interface.probes) {
    if (p.name != name) continue;
    sdk::ProbeValue value;
    p.read({}, value);
    return value.data;
  }
  ADD_FAILURE() << "no probe '" << name << "'";
  return {};
}

TEST(PdController, HoldsAHingeAgainstGravityAtTheAnalyticStaticError) {
  ArticulatedCharacter arm(Pendulum(), ContactSettings{false});
  constexpr double kDt = 1e-3, kKp = 20.0, kKd = 3.0, kTarget = 0.6;
  TestHost host(&arm, kDt);
  PdSettings settings;
  settings.target = BodyRef();
  settings.kp = kKp;
  settings.kd = kKd;
  settings.targets = {kTarget};
  PdController pd(settings, host);
  std::vector<double> q(1, 0.0), v(1, 0.0), aux, pd_aux(2), torque(1), a(1);
  OneCharacter scene(&q, &v);
  ASSERT_TRUE(pd.Prepare(scene).ok());
  pd.InitState({{}, {}, pd_aux});
  sdk::StepContext ctx;
  ctx.dt = kDt;
  ctx.gravity = {0.0, 0.0, -kG};
  ctx.world = &scene;
  for (int k = 0; k < 20000; ++k) {  // 20 s; kd/(2I) ≈ 6 /s damps the swing in well under 1 s
    torque[0] = 0.0;                 // the world zeroes an additive slot before the control phase
    const sdk::BoundCommand bound{torque, "torque", "body"};
    pd.Compute(ctx, {{}, {}, pd_aux}, sdk::CommandView({&bound, 1}));
    arm.Accelerations(ctx, {q, v, aux}, torque, a);
    v[0] += kDt * a[0];
    arm.Integrate(q, v, kDt);
  }
  // static balance: the PD torque carries the gravity torque m·g·r·sin θ of the hanging arm
  const double theta = q[0];
  std::printf("pd: theta %.6f rad for target %.3f, static error %.6f rad\n", theta, kTarget,
              kTarget - theta);
  EXPECT_NEAR(kKp * (kTarget - theta), kMass * kG * kArm * std::sin(theta), 1e-6);
  EXPECT_GT(kTarget - theta, 0.05);  // the error is real: gravity pulls the arm down
  EXPECT_NEAR(v[0], 0.0, 1e-9);
}

TEST(PdController, TheGainsProbeReportsTheClampOfAGainAboveTheStableBound) {
  ArticulatedCharacter arm(Pendulum(), ContactSettings{false});
  constexpr double kDt = 0.01;
  // the hinge's inertia about its own axis: the arm's I_xx plus m·r² (parallel axes)
  const double inertia = kIxx + kMass * kArm * kArm;
  const double kp_max = inertia / (4.0 * kDt * kDt), kd_max = inertia / (2.0 * kDt);
  TestHost host(&arm, kDt);
  PdSettings settings;
  settings.target = BodyRef();
  settings.kp = 10.0 * kp_max;
  settings.kd = 0.5 * kd_max;
  PdController above(settings, host);
  std::vector<double> gains = ProbeOf(above, "gains");
  ASSERT_EQ(gains.size(), 2u);
  EXPECT_NEAR(gains[0], kp_max, 1e-9 * kp_max);  // clamped to the bound
  EXPECT_DOUBLE_EQ(gains[1], 0.5 * kd_max);      // below its bound: as given
  EXPECT_NE(host.log.find("kp <= I/(4 dt^2)"), std::string::npos) << host.log;
  // the scene gave these gains: lowering them is a warning, and says so
  EXPECT_EQ(host.last_level, sdk::LogLevel::kWarning);
  EXPECT_NE(host.log.find("have their given gains lowered"), std::string::npos) << host.log;

  settings.kp = 0.5 * kp_max;
  settings.kd = 3.0 * kd_max;
  PdController below(settings, host);
  gains = ProbeOf(below, "gains");
  ASSERT_EQ(gains.size(), 2u);
  EXPECT_DOUBLE_EQ(gains[0], 0.5 * kp_max);
  EXPECT_NEAR(gains[1], kd_max, 1e-9 * kd_max);

  // the defaults lowered on a light joint: routine, at info level
  TestHost quiet(&arm, 10.0 * kDt);
  PdSettings plain;
  plain.target = BodyRef();
  ASSERT_GT(plain.kp, inertia / (4.0 * 100.0 * kDt * kDt));  // the default is above this bound
  PdController defaults(plain, quiet);
  EXPECT_EQ(quiet.last_level, sdk::LogLevel::kInfo);
  EXPECT_NE(quiet.log.find("have their default gains lowered"), std::string::npos) << quiet.log;
}

// ---- FitToStep: the character's own springs at a step they must survive ----

struct Fitted {
  std::vector<double> contact, limit, damping;  // the probes: (k, c) pairs, (k, c) pairs, c
  std::vector<double> inertia, contact_mass;    // the bounds' inertias at the start pose
  std::vector<double> asked_damping;            // per velocity, as the model asks (after extra)
  std::vector<bool> unactuated;
  sdk::LogLevel level = sdk::LogLevel::kDebug;  // of the fitting's log line
};

Fitted Fit(const ArticulatedSettings& settings, double dt) {
  TestHost host(nullptr, dt);
  ArticulatedCharacter human(settings, host);
  const CharacterModel& m = human.Model();
  std::vector<double> q(static_cast<size_t>(m.nq)), v(static_cast<size_t>(m.nv));
  std::vector<double> aux(static_cast<size_t>(human.Layout().naux));
  human.InitState({q, v, aux});
  Fitted f;
  f.level = host.last_level;
  f.contact = ProbeOf(human, "contact_gains");
  f.limit = ProbeOf(human, "limit_gains");
  f.damping = ProbeOf(human, "joint_damping");
  const Eigen::VectorXd inertia = sdk::EffectiveInertias(m, q.data());
  f.inertia.assign(inertia.data(), inertia.data() + inertia.size());
  // contact points of one body push in parallel, so each carries its share of the body's mass
  const std::vector<double> masses =
      human.dynamics().EffectiveMasses(m, q.data(), Eigen::Vector3d::UnitZ());
  for (size_t c = 0; c < m.contacts.size(); ++c) {
    int sharing = 0;
    for (const sdk::ContactPoint& other : m.contacts) sharing += other.body == m.contacts[c].body;
    f.contact_mass.push_back(masses[c] / sharing);
  }
  f.asked_damping.assign(static_cast<size_t>(m.nv), 0.0);
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    for (int k = 0; k < sdk::JointNv(m.bodies[b].joint.type); ++k) {
      f.asked_damping[static_cast<size_t>(m.v_index[b] + k)] = m.bodies[b].joint.damping;
    }
  }
  f.unactuated = m.UnactuatedVelocities();
  return f;
}

// A fitted value is the asked one when that is within its bound and the bound otherwise; counts
// how often each happened, so the test can insist both did.
void ExpectFitted(double fitted, double asked, double bound, const std::string& what, int* kept,
                  int* lowered) {
  if (asked <= bound) {
    EXPECT_EQ(fitted, asked) << what << ": within its bound " << bound << ", left as given";
    ++*kept;
  } else {
    EXPECT_NEAR(fitted, bound, 1e-12 * bound) << what << ": asked " << asked;
    ++*lowered;
  }
}

TEST(FitToStep, ContactLimitAndDampingValuesObeyTheStableBoundsAndKeepThoseBelow) {
  constexpr double kDt = 0.004;
  ArticulatedSettings settings;
  settings.character.model = "human";
  settings.joint_damping = 1.0;
  // first the bounds at this step, then asked values between the smallest and largest bound so
  // that some are lowered and some kept in every category
  const Fitted probe = Fit(settings, kDt);
  auto middle = [](const std::vector<double>& x, auto bound) {
    double lo = INFINITY, hi = 0.0;
    for (double m : x) {
      if (m > 0.0) {
        lo = std::min(lo, bound(m));
        hi = std::max(hi, bound(m));
      }
    }
    return std::sqrt(lo * hi);
  };
  auto k_of = [&](double m) { return sdk::StableStiffness(m, kDt); };
  auto c_of = [&](double m) { return sdk::StableDamping(m, kDt); };
  settings.contact.stiffness = middle(probe.contact_mass, k_of);
  settings.contact.damping = middle(probe.contact_mass, c_of);
  settings.contact.limit_stiffness = middle(probe.inertia, k_of);
  settings.contact.limit_damping = middle(probe.inertia, c_of);
  settings.joint_damping = middle(probe.inertia, c_of);
  const Fitted f = Fit(settings, kDt);
  // values the scene gave were lowered: a warning (with only the defaults it is an info line)
  EXPECT_EQ(f.level, sdk::LogLevel::kWarning);
  ArticulatedSettings defaults;
  defaults.character.model = "human";
  EXPECT_LT(Fit(defaults, kDt).level, sdk::LogLevel::kWarning);

  int kept = 0, lowered = 0;
  ASSERT_EQ(f.contact.size(), 2 * f.contact_mass.size());
  ASSERT_GT(f.contact_mass.size(), 0u);
  for (size_t c = 0; c < f.contact_mass.size(); ++c) {
    const std::string name = "contact " + std::to_string(c);
    ExpectFitted(f.contact[2 * c], settings.contact.stiffness, k_of(f.contact_mass[c]),
                 name + " stiffness", &kept, &lowered);
    ExpectFitted(f.contact[2 * c + 1], settings.contact.damping, c_of(f.contact_mass[c]),
                 name + " damping", &kept, &lowered);
  }
  EXPECT_GT(kept, 0);
  EXPECT_GT(lowered, 0);
  kept = lowered = 0;
  int damping_kept = 0, damping_lowered = 0;
  ASSERT_EQ(f.limit.size(), 2 * f.inertia.size());
  for (size_t i = 0; i < f.inertia.size(); ++i) {
    const std::string name = "velocity " + std::to_string(i);
    ExpectFitted(f.limit[2 * i], settings.contact.limit_stiffness, k_of(f.inertia[i]),
                 name + " limit stiffness", &kept, &lowered);
    ExpectFitted(f.limit[2 * i + 1], settings.contact.limit_damping, c_of(f.inertia[i]),
                 name + " limit damping", &kept, &lowered);
    ExpectFitted(f.damping[i], f.asked_damping[i], c_of(f.inertia[i]), name + " joint damping",
                 &damping_kept, &damping_lowered);
  }
  EXPECT_GT(kept, 0);
  EXPECT_GT(lowered, 0);
  EXPECT_GT(damping_kept, 0);
  EXPECT_GT(damping_lowered, 0);
}

// ---- the Jacobian the implicit integrator uses ----

// free root, a ball joint and a hinge: every kind of tangent space (quaternions included)
CharacterModel Chain() {
  CharacterModel m;
  m.name = "chain";
  const JointType types[] = {JointType::kFree, JointType::kBall, JointType::kRevolute};
  for (int b = 0; b < 3; ++b) {
    Body body;
    body.name = "b" + std::to_string(b);
    body.parent = b - 1;
    body.joint.type = types[b];
    body.joint.name = "j" + std::to_string(b);
    body.joint.axis = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
    body.joint.damping = b == 0 ? 0.0 : 0.7;
    body.offset = b == 0 ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(0.1, 0.05, -0.3);
    body.mass = 1.0 + b;
    body.com = Eigen::Vector3d(0.02, -0.01, -0.15);
    body.inertia = Eigen::Vector3d(0.03, 0.02, 0.01 + 0.01 * b).asDiagonal();
    m.bodies.push_back(body);
  }
  const sdk::Status ok = m.Validate();
  EXPECT_TRUE(ok.ok()) << ok.message();
  return m;
}

// The linearisation a ≈ a(q, v) + Jq·δq + Jv·δv, with q moved along the tangent direction δq
// by Integrate (the manifold's own retraction), must leave a residual of second order: halving
// the perturbation quarters it. A wrong entry leaves a first-order residual (ratio 2).
TEST(ArticulatedJacobian, PredictsTheAccelerationsAlongATangentDirectionToSecondOrder) {
  ArticulatedCharacter chain(Chain(), ContactSettings{false});
  const CharacterModel& m = chain.Model();
  const size_t nv = static_cast<size_t>(m.nv);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> q(static_cast<size_t>(m.nq)), v(nv), aux, torque(nv);
  chain.InitState({q, v, aux});
  std::vector<double> dq(nv), dv(nv);
  for (size_t i = 0; i < nv; ++i) {
    v[i] = n(rng);
    torque[i] = n(rng);
    dq[i] = n(rng);
    dv[i] = n(rng);
  }
  chain.Integrate(q, dq, 0.4);  // a generic pose, away from the neutral one
  for (size_t i = 0; i < nv; ++i) dq[i] = n(rng);
  sdk::StepContext ctx;
  ctx.gravity = {0.0, 0.0, -kG};
  sdk::SparseTriplets jq, jv;
  ASSERT_TRUE(chain.Jacobian(ctx, {q, v, aux}, torque, jq, jv));
  std::vector<double> predicted(nv, 0.0);  // Jq·δq + Jv·δv
  for (size_t k = 0; k < jq.value.size(); ++k) predicted[jq.row[k]] += jq.value[k] * dq[jq.col[k]];
  for (size_t k = 0; k < jv.value.size(); ++k) predicted[jv.row[k]] += jv.value[k] * dv[jv.col[k]];
  std::vector<double> a0(nv), a1(nv);
  chain.Accelerations(ctx, {q, v, aux}, torque, a0);
  auto residual = [&](double eps) {
    std::vector<double> qe = q, ve = v;
    chain.Integrate(qe, dq, eps);
    for (size_t i = 0; i < nv; ++i) ve[i] += eps * dv[i];
    chain.Accelerations(ctx, {qe, ve, aux}, torque, a1);
    double r = 0.0;
    for (size_t i = 0; i < nv; ++i) r = std::max(r, std::fabs(a1[i] - a0[i] - eps * predicted[i]));
    return r;
  };
  double scale = 0.0;
  for (double p : predicted) scale = std::max(scale, std::fabs(p));
  const double r1 = residual(2e-3), r2 = residual(1e-3);
  std::printf("jacobian: |J·d| %.3g, residual at eps 2e-3 %.3g, at 1e-3 %.3g (ratio %.3f)\n", scale,
              r1, r2, r1 / r2);
  EXPECT_GT(scale, 1.0);  // the direction moves the accelerations
  EXPECT_NEAR(r1 / r2, 4.0, 0.5);
  EXPECT_LT(r2, 1e-2 * 1e-3 * scale);  // and the residual is small next to the first-order change
}

}  // namespace
}  // namespace choreo::articulated
