// choreo.mujoco: the MJCF of hand-built characters against the SDK's kinematics (poses, axes, mass,
// centre of mass, momenta), conservation and a pendulum's period under mj_step, the torque command,
// limits, contact, state completeness, and MuJoCo's refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "choreo/sdk/kinematics.h"
#include "mjcf_writer.h"
#include "mujoco_character.h"

namespace choreo::mujoco {
namespace {

using Eigen::Vector3d;
using sdk::JointType;

constexpr double kPi = 3.14159265358979323846;

Eigen::Quaterniond Rot(double angle, const Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

// a full (non-diagonal) inertia: principal moments a, b, c turned by a fixed rotation
Eigen::Matrix3d Inertia(double a, double b, double c) {
  const Eigen::Matrix3d R = Rot(0.7, Vector3d(1, 2, 3)).toRotationMatrix();
  return R * Vector3d(a, b, c).asDiagonal() * R.transpose();
}

sdk::Body MakeBody(const std::string& name, int parent, JointType type, const Vector3d& offset,
                   double mass, const Vector3d& com = Vector3d::Zero(),
                   const Eigen::Quaterniond& orientation = Eigen::Quaterniond::Identity()) {
  sdk::Body b;
  b.name = name;
  b.parent = parent;
  b.offset = offset;
  b.orientation = orientation;
  b.joint.name = name + "_joint";
  b.joint.type = type;
  b.mass = mass;
  b.com = com;
  b.inertia = mass > 0.0 ? Inertia(0.02 * mass, 0.03 * mass, 0.04 * mass) : Eigen::Matrix3d::Zero();
  return b;
}

sdk::CharacterModel Finish(sdk::CharacterModel m) {
  const sdk::Status ok = m.Validate();
  EXPECT_TRUE(ok.ok()) << ok.message();
  return m;
}

// three hinge links hanging from the world, axes not all parallel
sdk::CharacterModel Chain3() {
  sdk::CharacterModel m;
  m.name = "chain3";
  m.bodies.push_back(
      MakeBody("l0", -1, JointType::kRevolute, Vector3d(0, 0, 2), 1.0, Vector3d(0, 0, -0.25)));
  m.bodies.push_back(MakeBody("l1", 0, JointType::kRevolute, Vector3d(0, 0, -0.5), 2.0,
                              Vector3d(0.01, 0, -0.25), Rot(0.3, Vector3d(0, 0, 1))));
  m.bodies.push_back(
      MakeBody("l2", 1, JointType::kRevolute, Vector3d(0, 0.05, -0.5), 1.5, Vector3d(0, 0, -0.2)));
  m.bodies[0].joint.axis = Vector3d::UnitY();
  m.bodies[1].joint.axis = Vector3d::UnitX();
  m.bodies[2].joint.axis = Vector3d(0, 0.6, 0.8);
  return Finish(m);
}

// a free root with a ball child and a hinge grandchild; bodies listed breadth-first, so the
// character's order differs from MuJoCo's depth-first order
sdk::CharacterModel FreeBall() {
  sdk::CharacterModel m;
  m.name = "free_ball";
  m.bodies.push_back(MakeBody("torso", -1, JointType::kFree, Vector3d(0.1, 0.2, 1.0), 5.0,
                              Vector3d(0, 0, 0.1), Rot(0.4, Vector3d(0, 1, 1))));
  m.bodies.push_back(MakeBody("arm", 0, JointType::kBall, Vector3d(0.3, 0, 0.2), 2.0,
                              Vector3d(0.15, 0, 0), Rot(-0.5, Vector3d(1, 0, 1))));
  m.bodies.push_back(
      MakeBody("leg", 0, JointType::kRevolute, Vector3d(0, 0.1, -0.3), 3.0, Vector3d(0, 0, -0.2)));
  m.bodies.push_back(
      MakeBody("hand", 1, JointType::kRevolute, Vector3d(0.3, 0, 0), 0.5, Vector3d(0.05, 0, 0)));
  m.bodies[2].joint.axis = Vector3d::UnitY();
  m.bodies[3].joint.axis = Vector3d(0, 0, 1);
  return Finish(m);
}

// a hinge base with an euler3 child (limited) and a fixed grandchild
sdk::CharacterModel Euler3() {
  sdk::CharacterModel m;
  m.name = "euler3";
  m.bodies.push_back(
      MakeBody("base", -1, JointType::kRevolute, Vector3d(0, 0, 1), 4.0, Vector3d(0, 0, 0.1)));
  m.bodies.push_back(MakeBody("shoulder", 0, JointType::kEuler3, Vector3d(0.2, 0, 0.3), 2.0,
                              Vector3d(0.1, 0.02, 0), Rot(0.9, Vector3d(1, -1, 0.5))));
  m.bodies.push_back(MakeBody("tool", 1, JointType::kFixed, Vector3d(0.3, 0, 0), 1.0,
                              Vector3d(0.05, 0, 0), Rot(0.2, Vector3d(0, 0, 1))));
  m.bodies[1].joint.axes = {Vector3d::UnitZ(), Vector3d::UnitX(), Vector3d::UnitY()};
  m.bodies[1].joint.lower = {-2.0, -1.0, -1.5};
  m.bodies[1].joint.upper = {2.0, 1.0, 1.5};
  return Finish(m);
}

// a BVH-style free_euler root (turned) with a hinge child
sdk::CharacterModel FreeEuler() {
  sdk::CharacterModel m;
  m.name = "free_euler";
  m.bodies.push_back(MakeBody("hips", -1, JointType::kFreeEuler, Vector3d(0, 0, 1), 10.0,
                              Vector3d(0, 0.05, 0), Rot(0.6, Vector3d(0.2, 0.3, 1))));
  m.bodies.push_back(MakeBody("thigh", 0, JointType::kRevolute, Vector3d(0.1, 0, -0.1), 4.0,
                              Vector3d(0, 0, -0.2)));
  m.bodies[0].joint.axes = {Vector3d::UnitY(), Vector3d::UnitX(), Vector3d::UnitZ()};
  m.bodies[1].joint.axis = Vector3d::UnitX();
  return Finish(m);
}

// massless links that fold: a hinge link and an euler3 link above a hinge body, a prismatic link
// above a ball body, and a massless fixed link with two children (a welded MuJoCo body)
sdk::CharacterModel Folding() {
  sdk::CharacterModel m;
  m.name = "folding";
  m.bodies.push_back(
      MakeBody("root", -1, JointType::kFree, Vector3d(0, 0, 1), 6.0, Vector3d(0, 0, 0.1)));
  m.bodies.push_back(MakeBody("a", 0, JointType::kRevolute, Vector3d(0.2, 0, 0), 0.0,
                              Vector3d::Zero(), Rot(0.4, Vector3d(1, 0, 0))));
  m.bodies.push_back(MakeBody("b", 1, JointType::kEuler3, Vector3d(0.1, 0.05, 0), 0.0,
                              Vector3d::Zero(), Rot(-0.7, Vector3d(0, 1, 1))));
  m.bodies.push_back(MakeBody("c", 2, JointType::kRevolute, Vector3d(0.05, 0, 0.02), 2.0,
                              Vector3d(0.1, 0, 0), Rot(0.3, Vector3d(1, 1, 0))));
  m.bodies.push_back(MakeBody("p", 0, JointType::kPrismatic, Vector3d(0, 0.2, 0), 0.0));
  m.bodies.push_back(
      MakeBody("q", 4, JointType::kBall, Vector3d(0, 0.1, 0), 1.0, Vector3d(0, 0.1, 0)));
  m.bodies.push_back(MakeBody("f", 0, JointType::kFixed, Vector3d(0, 0, -0.3), 0.0,
                              Vector3d::Zero(), Rot(0.5, Vector3d(0, 0, 1))));
  m.bodies.push_back(
      MakeBody("g", 6, JointType::kRevolute, Vector3d(0.1, 0, 0), 1.5, Vector3d(0, 0, -0.2)));
  m.bodies.push_back(
      MakeBody("h", 6, JointType::kRevolute, Vector3d(-0.1, 0, 0), 1.5, Vector3d(0, 0, -0.2)));
  m.bodies[1].joint.axis = Vector3d::UnitZ();
  m.bodies[4].joint.axis = Vector3d(0, 1, 0);
  m.bodies[3].joint.axis = Vector3d(0, 0.6, -0.8);
  m.bodies[7].joint.axis = Vector3d::UnitX();
  m.bodies[8].joint.axis = Vector3d::UnitY();
  return Finish(m);
}

// a massless ball link (cannot fold), a massless hinge link with two children, and a massless
// euler3 link above a ball body (3 + 3 dofs fit; a hinge link above that would make 7)
sdk::CharacterModel TinyMass() {
  sdk::CharacterModel m;
  m.name = "tiny_mass";
  m.bodies.push_back(MakeBody("root", -1, JointType::kFree, Vector3d(0, 0, 1), 6.0));
  m.bodies.push_back(MakeBody("ball", 0, JointType::kBall, Vector3d(0.2, 0, 0), 0.0));
  m.bodies.push_back(
      MakeBody("arm", 1, JointType::kRevolute, Vector3d(0.1, 0, 0), 2.0, Vector3d(0.1, 0, 0)));
  m.bodies.push_back(MakeBody("hinge", 0, JointType::kRevolute, Vector3d(0, 0, -0.2), 0.0));
  m.bodies.push_back(
      MakeBody("l", 3, JointType::kRevolute, Vector3d(0.1, 0, 0), 1.0, Vector3d(0, 0, -0.1)));
  m.bodies.push_back(
      MakeBody("r", 3, JointType::kRevolute, Vector3d(-0.1, 0, 0), 1.0, Vector3d(0, 0, -0.1)));
  m.bodies.push_back(MakeBody("h7", 0, JointType::kRevolute, Vector3d(0, 0.2, 0), 0.0));
  m.bodies.push_back(MakeBody("e7", 6, JointType::kEuler3, Vector3d(0, 0.1, 0), 0.0,
                              Vector3d::Zero(), Rot(0.5, Vector3d(1, 0, 0))));
  m.bodies.push_back(
      MakeBody("b7", 7, JointType::kBall, Vector3d(0, 0.1, 0), 1.0, Vector3d(0, 0.1, 0)));
  m.bodies[2].joint.axis = Vector3d::UnitY();
  m.bodies[3].joint.axis = Vector3d::UnitX();
  m.bodies[6].joint.axis = Vector3d::UnitZ();
  return Finish(m);
}

// one hinge about y at the origin; the mass hangs `l` below
sdk::CharacterModel Pendulum(double l) {
  sdk::CharacterModel m;
  m.name = "pendulum";
  sdk::Body b =
      MakeBody("bob", -1, JointType::kRevolute, Vector3d::Zero(), 1.0, Vector3d(0, 0, -l));
  b.inertia = Eigen::Vector3d(1e-3, 1e-3, 1e-3).asDiagonal();
  b.joint.axis = Vector3d::UnitY();
  m.bodies.push_back(b);
  return Finish(m);
}

// random coordinates (unit quaternions) and velocities
void RandomState(const sdk::CharacterModel& model, std::mt19937_64& rng, std::vector<double>& q,
                 std::vector<double>& v) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  q.assign(static_cast<size_t>(model.nq), 0.0);
  v.assign(static_cast<size_t>(model.nv), 0.0);
  for (double& x : q) x = 2.5 * u(rng);
  for (double& x : v) x = 2.0 * u(rng);
  model.NormalizeQuaternions(q.data());
}

MjcfOptions NoGravity() {
  MjcfOptions o;
  o.gravity = Vector3d::Zero();
  o.ground_contact = false;
  return o;
}

struct DataPtr {
  explicit DataPtr(const mjModel* m) : d(mj_makeData(m)) {}
  ~DataPtr() { mj_deleteData(d); }
  mjData* d;
};

struct Errors {
  double pose = 0, axis = 0, mass = 0, com = 0, linear = 0, angular = 0;
};

// MuJoCo's kinematics and momenta at random states against the SDK's
Errors CompareKinematics(const sdk::CharacterModel& model, int trials = 20) {
  Errors e;
  auto built = BuildMujocoModel(model, NoGravity());
  EXPECT_TRUE(built.ok()) << built.status().message();
  if (!built.ok()) return e;
  const MujocoModel& mm = built.value();
  const mjModel* m = mm.model.get();
  EXPECT_EQ(m->nq, model.nq);
  EXPECT_EQ(m->nv, model.nv);
  DataPtr data(m);
  mjData* d = data.d;
  std::mt19937_64 rng(42);
  std::vector<double> q, v;
  sdk::Kinematics<double> kin;
  std::vector<sdk::BodyVelocity<double>> vel;
  for (int t = 0; t < trials; ++t) {
    RandomState(model, rng, q, v);
    for (size_t i = 0; i < q.size(); ++i) d->qpos[mm.qpos_of_q[i]] = q[i];
    for (size_t i = 0; i < v.size(); ++i) d->qvel[mm.dof_of_v[i]] = v[i];
    mj_forward(m, d);
    mj_subtreeVel(m, d);
    sdk::ForwardKinematics(model, q.data(), kin);
    sdk::BodyVelocities(model, kin, v.data(), vel);
    for (size_t b = 0; b < model.bodies.size(); ++b) {
      const int id = mm.body_id[b];
      if (id < 0) continue;
      const Vector3d p(d->xpos + 3 * id);
      const Eigen::Matrix3d R =
          Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * id);
      e.pose = std::max({e.pose, (p - kin.body[b].p).norm(), (R - kin.body[b].R).norm()});
    }
    // every MuJoCo joint: anchor at its character body's origin; hinge and slide axes
    for (const MjcfJoint& j : mm.mjcf.joints) {
      const int id = mj_name2id(m, mjOBJ_JOINT, j.name.c_str());
      const Vector3d anchor(d->xanchor + 3 * id);
      // (a slide's anchor is where the body was before it slid)
      const bool slide = j.nv == 1 && !kin.rotational[static_cast<size_t>(j.v)];
      if (model.bodies[static_cast<size_t>(j.body)].joint.type != JointType::kFree && !slide) {
        e.pose = std::max(e.pose, (anchor - kin.body[static_cast<size_t>(j.body)].p).norm());
      }
      if (j.nv == 1) {
        const Vector3d axis(d->xaxis + 3 * id);
        e.axis = std::max(e.axis, (axis - kin.axis[static_cast<size_t>(j.v)]).norm());
      }
    }
    const double M = model.TotalMass();
    e.mass = std::max(e.mass, std::fabs(m->body_subtreemass[0] - M));
    const Vector3d C(d->subtree_com);
    e.com = std::max(e.com, (C - sdk::CenterOfMass(model, kin)).norm());
    const Vector3d P = Vector3d(d->subtree_linvel) * m->body_subtreemass[0];
    const Vector3d L(d->subtree_angmom);
    e.linear = std::max(e.linear, (P - sdk::LinearMomentum(model, kin, vel)).norm());
    e.angular = std::max(e.angular, (L - sdk::AngularMomentum(model, kin, vel)).norm());
  }
  return e;
}

void ExpectExact(const char* what, const Errors& e) {
  EXPECT_LT(e.pose, 1e-12) << what;
  EXPECT_LT(e.axis, 1e-12) << what;
  EXPECT_LT(e.mass, 1e-12) << what;
  EXPECT_LT(e.com, 1e-12) << what;
  EXPECT_LT(e.linear, 1e-10) << what;
  EXPECT_LT(e.angular, 1e-10) << what;
  std::printf("%-10s pose %.2e axis %.2e mass %.2e com %.2e P %.2e L %.2e\n", what, e.pose, e.axis,
              e.mass, e.com, e.linear, e.angular);
}

TEST(MjcfWriter, Chain3MatchesSdkKinematics) { ExpectExact("chain3", CompareKinematics(Chain3())); }
TEST(MjcfWriter, FreeBallMatchesSdkKinematics) {
  ExpectExact("free_ball", CompareKinematics(FreeBall()));
}
TEST(MjcfWriter, Euler3MatchesSdkKinematics) { ExpectExact("euler3", CompareKinematics(Euler3())); }
TEST(MjcfWriter, FreeEulerMatchesSdkKinematics) {
  ExpectExact("free_euler", CompareKinematics(FreeEuler()));
}

TEST(MjcfWriter, MasslessLinksFoldIntoTheirChild) {
  const sdk::CharacterModel model = Folding();
  const Mjcf mjcf = WriteMjcf(model, NoGravity());
  EXPECT_EQ(mjcf.folded, (std::vector<int>{1, 2, 4}));  // a, b, p; f has two children
  EXPECT_TRUE(mjcf.tiny_mass.empty());
  auto built = BuildMujocoModel(model, NoGravity());
  ASSERT_TRUE(built.ok()) << built.status().message();
  EXPECT_EQ(built.value().model->nbody, 1 + 9 - 3);
  ExpectExact("folding", CompareKinematics(model));
}

TEST(MjcfWriter, UnfoldableMasslessLinksGetATinyMass) {
  const sdk::CharacterModel model = TinyMass();
  const Mjcf mjcf = WriteMjcf(model, NoGravity());
  EXPECT_EQ(mjcf.folded, (std::vector<int>{6}));  // h7 folds into e7, which cannot fold into b7
  EXPECT_EQ(mjcf.tiny_mass, (std::vector<int>{1, 3, 7}));
  const Errors e = CompareKinematics(model);
  EXPECT_LT(e.pose, 1e-12);
  EXPECT_LT(e.axis, 1e-12);
  EXPECT_NEAR(e.mass, 3 * kTinyMass, 1e-15);
  EXPECT_LT(e.com, 1e-9);
  EXPECT_LT(e.linear, 1e-8);
  EXPECT_LT(e.angular, 1e-8);
  std::printf("tiny_mass  pose %.2e axis %.2e mass %.2e com %.2e P %.2e L %.2e\n", e.pose, e.axis,
              e.mass, e.com, e.linear, e.angular);
}

TEST(MjcfWriter, BuiltinCharactersMatchSdkKinematics) {
  for (const std::string& name : sdk::BuiltinCharacterNames()) {
    auto model = sdk::BuiltinCharacter(name);
    ASSERT_TRUE(model.ok()) << model.status().message();
    const Mjcf mjcf = WriteMjcf(model.value(), NoGravity());
    std::printf("%s: %zu bodies, %zu folded, %zu with kTinyMass\n", name.c_str(),
                model.value().bodies.size(), mjcf.folded.size(), mjcf.tiny_mass.size());
    const Errors e = CompareKinematics(model.value(), 5);
    const double M = model.value().TotalMass();
    EXPECT_LT(e.pose, 1e-12) << name;
    EXPECT_LT(e.axis, 1e-12) << name;
    EXPECT_LE(e.mass, kTinyMass * static_cast<double>(mjcf.tiny_mass.size()) + 1e-12 * M) << name;
    if (mjcf.tiny_mass.empty()) ExpectExact(name.c_str(), e);
  }
}

TEST(MjcfWriter, WritesOptionsContactsAndLimits) {
  sdk::CharacterModel model = Euler3();
  model.contacts.push_back({2, Vector3d(0.1, 0, 0), 0.0});
  model.contacts.push_back({0, Vector3d(0, 0, -0.1), 0.03});
  ASSERT_TRUE(model.Validate().ok());
  MjcfOptions o;
  o.timestep = 2.5e-4;
  o.integrator = "implicit";
  o.friction = 0.7;
  auto built = BuildMujocoModel(model, o);
  ASSERT_TRUE(built.ok()) << built.status().message();
  const mjModel* m = built.value().model.get();
  EXPECT_EQ(m->opt.timestep, 2.5e-4);
  EXPECT_EQ(m->opt.integrator, mjINT_IMPLICIT);
  EXPECT_EQ(m->opt.gravity[2], -9.81);
  EXPECT_EQ(m->opt.disableflags & mjDSBL_CONTACT, 0);
  int spheres = 0, planes = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_type[g] == mjGEOM_PLANE) {
      ++planes;
      EXPECT_EQ(m->geom_contype[g], 0);
      EXPECT_EQ(m->geom_conaffinity[g], 1);
    } else if (m->geom_contype[g] == 1) {
      ++spheres;
      EXPECT_EQ(m->geom_type[g], mjGEOM_SPHERE);
      EXPECT_EQ(m->geom_conaffinity[g], 0);
      EXPECT_DOUBLE_EQ(m->geom_friction[3 * g], 0.7);
      EXPECT_GE(m->geom_size[3 * g], kMinContactRadius);
    }
  }
  EXPECT_EQ(planes, 1);
  EXPECT_EQ(spheres, 2);
  int limited = 0;
  for (int j = 0; j < m->njnt; ++j) limited += m->jnt_limited[j];
  EXPECT_EQ(limited, 3);
  o.joint_limits = false;
  o.ground_contact = false;
  auto free = BuildMujocoModel(model, o);
  ASSERT_TRUE(free.ok());
  for (int j = 0; j < free.value().model->njnt; ++j)
    EXPECT_EQ(free.value().model->jnt_limited[j], 0);
  EXPECT_NE(free.value().model->opt.disableflags & mjDSBL_CONTACT, 0);
}

TEST(MjcfWriter, RefusedModelGivesMujocosMessage) {
  auto bad = CompileMjcf(
      "<mujoco><worldbody><body><joint type=\"bogus\"/></body></worldbody></mujoco>", "test");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("MuJoCo refused the model"), std::string::npos);
  EXPECT_NE(bad.status().message().find("bogus"), std::string::npos) << bad.status().message();

  // valid for the SDK, too light for MuJoCo (mass below mjMINVAL)
  sdk::CharacterModel model = Pendulum(1.0);
  model.bodies[0].mass = 1e-20;
  model.bodies[0].inertia = Eigen::Matrix3d::Identity() * 1e-20;
  ASSERT_TRUE(model.Validate().ok());
  try {
    MujocoCharacter c(model, {});
    ADD_FAILURE() << "MuJoCo accepted a body of 1e-20 kg";
  } catch (const sdk::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("character 'pendulum'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("MuJoCo refused the model"), std::string::npos) << msg;
    EXPECT_NE(msg.find("Object name = bob"), std::string::npos) << msg;  // MuJoCo's own text
  }
}

// ---- the simulator ----

struct Stepper {
  explicit Stepper(MujocoCharacter& c) : sim(c) {
    const sdk::StateLayout l = c.Layout();
    q.resize(static_cast<size_t>(l.nq));
    v.resize(static_cast<size_t>(l.nv));
    aux.resize(static_cast<size_t>(l.naux));
    torque.assign(static_cast<size_t>(l.nv), 0.0);
    c.InitState(View());
    ctx.dt = dt;
  }
  sdk::StateView View() { return {q, v, aux}; }
  void Step(int n) {
    for (int i = 0; i < n; ++i) {
      ctx.dt = dt;
      sim.Step(ctx, View(), torque);
      ctx.time += dt;
      ++ctx.step;
    }
  }
  MujocoCharacter& sim;
  std::vector<double> q, v, aux, torque;
  sdk::StepContext ctx;
  double dt = 1e-3;
};

CharacterSettings Settings(double dt, const Vector3d& g, bool contact = false) {
  CharacterSettings s;
  s.dt = dt;
  s.gravity = g;
  s.ground_contact = contact;
  return s;
}

// relative change of the linear and angular momentum over 1 s in zero gravity, from a random state
std::pair<double, double> MomentumDrift(const sdk::CharacterModel& model, double dt) {
  CharacterSettings s = Settings(dt, Vector3d::Zero());
  std::mt19937_64 rng(7);
  RandomState(model, rng, s.q0, s.v0);
  MujocoCharacter sim(model, s);
  Stepper run(sim);
  run.dt = dt;
  run.ctx.gravity = glm::dvec3(0.0);
  const sdk::MomentumSummary before = sdk::ComputeMomentum(model, run.q.data(), run.v.data());
  run.Step(static_cast<int>(std::lround(1.0 / dt)));
  const sdk::MomentumSummary after = sdk::ComputeMomentum(model, run.q.data(), run.v.data());
  EXPECT_GT((after.center_of_mass - before.center_of_mass).norm(), 0.1);  // it did move
  return {(after.linear - before.linear).norm() / before.linear.norm(),
          (after.angular - before.angular).norm() / before.angular.norm()};
}

TEST(MujocoCharacter, ZeroGravityConservesMomentum) {
  // Euler-angle coordinates: MuJoCo's RK4 is 4th order and keeps our momenta to round-off
  const auto [dP, dL] = MomentumDrift(FreeEuler(), 1e-3);
  std::printf("free_euler momentum over 1 s (RK4, dt 1e-3): relative dP %.2e dL %.2e\n", dP, dL);
  EXPECT_LT(dP, 1e-9);
  EXPECT_LT(dL, 1e-9);
}

TEST(MujocoCharacter, QuaternionJointsMakeMujocoRk4SecondOrder) {
  // MuJoCo 2.2's mj_RungeKutta combines the stages' body-frame velocities of ball and free joints
  // without the dexp correction, so with quaternions it converges at order 2, not 4: the drift
  // falls by 4 per halved step (measured 5.3e-8 and 5.3e-7 at dt 1e-3, 1.3e-8, 1.3e-7 at 5e-4)
  const auto [dP1, dL1] = MomentumDrift(FreeBall(), 1e-3);
  const auto [dP2, dL2] = MomentumDrift(FreeBall(), 5e-4);
  std::printf(
      "free_ball momentum over 1 s (RK4): dt 1e-3 dP %.2e dL %.2e; dt 5e-4 dP %.2e dL %.2e\n", dP1,
      dL1, dP2, dL2);
  EXPECT_LT(dP1, 1e-6);
  EXPECT_LT(dL1, 1e-5);
  EXPECT_NEAR(dP1 / dP2, 4.0, 0.5);
  EXPECT_NEAR(dL1 / dL2, 4.0, 0.5);
}

// the time between the first two upward zero crossings of the angle
double MeasuredPeriod(double theta0, double dt, double* out_expected_small) {
  const double l = 1.0, g = 9.81;
  const sdk::CharacterModel model = Pendulum(l);
  CharacterSettings s = Settings(dt, Vector3d(0, 0, -g));
  s.q0 = {theta0};
  MujocoCharacter sim(model, s);
  Stepper run(sim);
  run.dt = dt;
  const double I = 1e-3 + 1.0 * l * l;
  *out_expected_small = 2 * kPi * std::sqrt(I / (1.0 * g * l));
  std::vector<double> crossings;
  double prev = run.q[0];
  while (crossings.size() < 2 && run.ctx.time < 10.0) {
    run.Step(1);
    const double now = run.q[0];
    if (prev < 0.0 && now >= 0.0) crossings.push_back(run.ctx.time - dt * now / (now - prev));
    prev = now;
  }
  return crossings.size() == 2 ? crossings[1] - crossings[0] : 0.0;
}

TEST(MujocoCharacter, PendulumPeriodMatchesTheory) {
  double small = 0;
  const double T_small = MeasuredPeriod(0.02, 1e-4, &small);
  const double rel_small = std::fabs(T_small - small) / small;
  EXPECT_LT(rel_small, 1e-3);
  // released from horizontal: the exact period 4·sqrt(I/mgl)·K(sin(θ0/2)), K by the AGM
  const double theta0 = kPi / 2;
  const double T_big = MeasuredPeriod(theta0, 1e-4, &small);
  double a = 1.0, b = std::cos(theta0 / 2);
  for (int i = 0; i < 30; ++i) {
    const double an = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = an;
  }
  const double exact = small / (2 * kPi) * 4.0 * (kPi / (2 * a));
  const double rel_big = std::fabs(T_big - exact) / exact;
  std::printf(
      "pendulum period: small %.9f vs %.9f (rel %.2e); horizontal %.9f vs %.9f (rel %.2e)\n",
      T_small, small, rel_small, T_big, exact, rel_big);
  EXPECT_LT(rel_big, 1e-5);
}

TEST(MujocoCharacter, AccelerationsAndTorqueCommand) {
  const sdk::CharacterModel model = Pendulum(0.5);
  MujocoCharacter sim(model, Settings(1e-3, Vector3d(0, 0, -9.81)));
  const double I = 1e-3 + 0.25;
  std::vector<double> q{0.7}, v{0.3}, aux(1, 0.0), a(1), tau{0.4};
  sdk::StepContext ctx;
  sim.Accelerations(ctx, sdk::ConstStateView(q, v, aux), tau, a);
  // hinge about +y, mass below: gravity turns it back with -m g l sin θ
  EXPECT_NEAR(a[0], (-1.0 * 9.81 * 0.5 * std::sin(0.7) + 0.4) / I, 1e-12);

  // a free root ignores torques on its velocities; the joint below takes them
  const sdk::CharacterModel fb = FreeBall();
  MujocoCharacter sim2(fb, Settings(1e-3, Vector3d::Zero()));
  Stepper run(sim2);
  run.ctx.gravity = glm::dvec3(0.0);
  std::fill(run.torque.begin(), run.torque.begin() + 6, 100.0);
  run.Step(100);
  const sdk::MomentumSummary m = sdk::ComputeMomentum(fb, run.q.data(), run.v.data());
  EXPECT_LT(m.linear.norm(), 1e-12);
  EXPECT_LT(m.angular.norm(), 1e-12);
  run.torque[6] = 1.0;  // the ball's first velocity
  run.Step(100);
  EXPECT_GT(std::fabs(run.v[6]), 1e-3);

  // the 'root_force' slot after 'torque' pushes the free root: Newton's second law on the
  // linear momentum, F·t (no gravity, no contact, the joint torque off; to O(dt) as the force
  // at the root's origin also turns the body)
  MujocoCharacter sim3(fb, Settings(1e-3, Vector3d::Zero()));
  Stepper push(sim3);
  push.ctx.gravity = glm::dvec3(0.0);
  push.torque.assign(static_cast<size_t>(fb.nv) + 6, 0.0);
  push.torque[static_cast<size_t>(fb.nv) + 0] = 2.0;
  push.torque[static_cast<size_t>(fb.nv) + 2] = -1.0;
  push.Step(100);
  const sdk::MomentumSummary pushed = sdk::ComputeMomentum(fb, push.q.data(), push.v.data());
  EXPECT_NEAR(pushed.linear.x(), 2.0 * 0.1, 1e-4);
  EXPECT_NEAR(pushed.linear.z(), -1.0 * 0.1, 1e-4);
  EXPECT_NEAR(pushed.linear.y(), 0.0, 1e-4);
}

TEST(MujocoCharacter, JointLimitsHold) {
  sdk::CharacterModel model = Pendulum(0.5);
  model.bodies[0].joint.lower = {-0.3};
  model.bodies[0].joint.upper = {0.3};
  ASSERT_TRUE(model.Validate().ok());
  for (bool limits : {true, false}) {
    CharacterSettings s = Settings(1e-3, Vector3d(0, 0, -9.81));
    s.joint_limits = limits;
    s.q0 = {0.25};
    s.v0 = {3.0};
    MujocoCharacter sim(model, s);
    Stepper run(sim);
    double most = 0;
    for (int i = 0; i < 1000; ++i) {
      run.Step(1);
      most = std::max(most, run.q[0]);
    }
    if (limits) {
      EXPECT_LT(most, 0.35);  // MuJoCo's limits are soft (solref 0.02 s)
    } else {
      EXPECT_GT(most, 0.5);
    }
  }
}

// a free box with four contact spheres, dropped onto the ground
sdk::CharacterModel Box() {
  sdk::CharacterModel m;
  m.name = "box";
  m.bodies.push_back(MakeBody("box", -1, JointType::kFree, Vector3d(0, 0, 0.3), 2.0,
                              Vector3d::Zero(), Rot(0.3, Vector3d(1, 1, 0))));
  for (double x : {-0.1, 0.1}) {
    for (double y : {-0.1, 0.1}) m.contacts.push_back({0, Vector3d(x, y, -0.05), 0.02});
  }
  return Finish(m);
}

TEST(MujocoCharacter, BoxComesToRestOnTheGround) {
  const sdk::CharacterModel model = Box();
  MujocoCharacter sim(model, Settings(2e-3, Vector3d(0, 0, -9.81), true));
  Stepper run(sim);
  run.dt = 2e-3;
  run.Step(1500);
  sdk::Kinematics<double> kin;
  sdk::ForwardKinematics(model, run.q.data(), kin);
  for (const sdk::ContactPoint& c : model.contacts) {
    EXPECT_NEAR(sdk::PointPosition(kin, 0, c.position).z(), c.radius, 5e-3);
  }
  double speed = 0;
  for (double x : run.v) speed = std::max(speed, std::fabs(x));
  EXPECT_LT(speed, 1e-2);
}

TEST(MujocoCharacter, StateLayoutHoldsEverything) {
  // contact and the warm-started solver: a fresh object from a saved state continues bit for bit
  const sdk::CharacterModel model = Box();
  const CharacterSettings s = Settings(2e-3, Vector3d(0, 0, -9.81), true);
  MujocoCharacter a(model, s);
  Stepper ra(a);
  ra.dt = 2e-3;
  ra.Step(120);  // in contact by now
  const std::vector<double> q = ra.q, v = ra.v, aux = ra.aux;
  const sdk::StepContext ctx = ra.ctx;
  ra.Step(50);
  MujocoCharacter b(model, s);
  Stepper rb(b);
  rb.dt = 2e-3;
  rb.Step(7);  // different mjData history
  rb.q = q, rb.v = v, rb.aux = aux, rb.ctx = ctx;
  rb.Step(50);
  EXPECT_EQ(ra.q, rb.q);
  EXPECT_EQ(ra.v, rb.v);
  EXPECT_EQ(ra.aux, rb.aux);
}

TEST(MujocoCharacter, InterfaceAndSlots) {
  const sdk::CharacterModel model = FreeBall();
  MujocoCharacter sim(model, Settings(1e-3, Vector3d(0, 0, -9.81)));
  EXPECT_TRUE(sim.SelfIntegrating());
  const sdk::StateLayout l = sim.Layout();
  EXPECT_EQ(l.nq, model.nq);
  EXPECT_EQ(l.nv, model.nv);
  EXPECT_EQ(l.naux, model.nv);
  const auto slots = sim.CommandSlots();
  ASSERT_EQ(slots.size(), 2u);
  EXPECT_EQ(slots[0].name, "torque");
  EXPECT_EQ(slots[0].size, model.nv);
  EXPECT_TRUE(slots[0].additive);
  // the free root's hand of god for tracking (choreo.articulated.pd root = track)
  EXPECT_EQ(slots[1].name, "root_force");
  EXPECT_EQ(slots[1].size, 6);
  EXPECT_TRUE(slots[1].additive);
  EXPECT_EQ(&sim.As<sdk::CharacterAbility>()->Model(), &sim.Model());
  Stepper run(sim);
  std::vector<glm::dvec3> pos;
  sim.Positions(run.View(), pos);
  ASSERT_EQ(pos.size(), model.bodies.size());
  EXPECT_NEAR(pos[0].z, 1.0, 1e-15);
  sdk::Interface iface;
  sim.DescribeInterface(iface);
  EXPECT_FALSE(iface.probes.empty());
  sdk::DrawList list;
  sim.Draw(run.View(), list);
}

}  // namespace
}  // namespace choreo::mujoco
