// The static balance controller on the built-in human, through the plugin's own class: with the
// CoP under the CoM the planned ground reactions hold the standing body in static equilibrium
// (Σf = m g, and the root's generalised force of the reactions equals the root's generalised
// gravity, so nothing is left for the unactuated root); the margin is the CoM's distance to the
// heel edge; the CoP moves against a CoM error and velocity by the linear inverted pendulum's
// law, saturates at the polygon's edge less the margin, and with ankle_hip the rest becomes a
// horizontal force; the feed-forward torques are inverse dynamics at rest with the plan's forces;
// bad targets and feet are refused with messages naming them.
#include "../static_balance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "choreo/sdk/dynamics.h"
#include "choreo/sdk/kinematics.h"

namespace choreo::balance {
namespace {

constexpr double kG = 9.81;

class FakeCharacter final : public sdk::Object, public sdk::CharacterAbility {
 public:
  explicit FakeCharacter(sdk::CharacterModel model) : model_(std::move(model)) {}
  const sdk::CharacterModel& Model() const override { return model_; }

 protected:
  sdk::Ability* FindAbility(std::string_view id) override {
    return id == sdk::CharacterAbility::kAbilityId ? static_cast<sdk::CharacterAbility*>(this)
                                                   : nullptr;
  }

 private:
  sdk::CharacterModel model_;
};

class TestHost final : public sdk::Host {
 public:
  explicit TestHost(sdk::Object* object) : object_(object) {}
  void Log(sdk::LogLevel, std::string_view message) override { log += std::string(message) + "\n"; }
  sdk::GeometryService& Geometry() override { std::abort(); }
  uint64_t Seed() const override { return 0; }
  const std::string& Name() const override { return name_; }
  sdk::Object* Lookup(const sdk::ObjectRef& ref) override {
    return ref.name == "human" ? object_ : nullptr;
  }
  glm::dvec3 Gravity() const override { return {0.0, 0.0, -kG}; }
  double TimeStep() const override { return 1e-3; }
  std::string log;

 private:
  sdk::Object* object_;
  std::string name_ = "balance";
};

// the controller's view of a scene holding the character (world object 0, command 'torque')
class OneCharacter final : public sdk::PrepareContext, public sdk::WorldAccess {
 public:
  OneCharacter(const std::vector<double>* q, const std::vector<double>* v, int nv)
      : q_(q), v_(v), nv_(nv) {}
  sdk::Result<sdk::CommandBinding> BindCommand(const sdk::ObjectRef&,
                                               std::string_view slot) override {
    if (slot == "torque") return sdk::CommandBinding{0, nv_};
    return sdk::Status::Error("no slot " + std::string(slot));
  }
  sdk::Result<sdk::Simulator*> SimulatorOf(const sdk::ObjectRef&) override {
    return sdk::Status::Error("not used");
  }
  sdk::Result<uint32_t> IndexOf(const sdk::ObjectRef&) override { return 0u; }
  sdk::ConstStateView StateOf(uint32_t) const override { return {*q_, *v_, {}}; }

 private:
  const std::vector<double>* q_;
  const std::vector<double>* v_;
  int32_t nv_;
};

sdk::CharacterModel Human() {
  auto m = sdk::BuiltinCharacter("human");
  EXPECT_TRUE(m.ok()) << m.status().message();
  return std::move(m).value();
}

sdk::ObjectRef Ref(const std::string& name) {
  sdk::ObjectRef r;
  r.name = name;
  return r;
}

// the human, a balance on it, and one Compute at a state (q, v)
struct Rig {
  FakeCharacter body{Human()};
  TestHost host{&body};
  const sdk::CharacterModel& model = body.Model();
  std::vector<double> q, v, aux, torque;
  OneCharacter scene;
  StaticBalance balance;

  explicit Rig(StaticBalanceSettings s = {})
      : scene(&q, &v, body.Model().nv), balance(WithTarget(s), host) {
    const Eigen::VectorXd q0 = model.NeutralQ();
    q.assign(q0.data(), q0.data() + q0.size());
    v.assign(static_cast<size_t>(model.nv), 0.0);
    aux.assign(static_cast<size_t>(balance.Layout().naux), 0.0);
    torque.assign(static_cast<size_t>(model.nv), 0.0);
    balance.InitState({{}, {}, aux});
    EXPECT_TRUE(balance.Prepare(scene).ok());
  }
  static StaticBalanceSettings WithTarget(StaticBalanceSettings s) {
    s.target = Ref("human");
    return s;
  }
  void Compute() {
    sdk::StepContext ctx;
    ctx.dt = 1e-3;
    ctx.gravity = {0.0, 0.0, -kG};
    ctx.world = &scene;
    std::fill(torque.begin(), torque.end(), 0.0);
    const sdk::BoundCommand bound[1] = {{torque, "torque", "human"}};
    balance.Compute(ctx, {{}, {}, aux}, sdk::CommandView(bound));
  }
  std::vector<sdk::ExternalForce<double>> Forces(bool with_own = true) const {
    sdk::ForceQuery query;
    query.q = q.data();
    if (with_own) query.own = {{}, {}, aux};
    sdk::ForceReport report;
    balance.ForcesAt(query, report);
    return report.forces;
  }
  Eigen::Vector3d Com() const {
    return sdk::ComputeMomentum(model, q.data(), v.data()).center_of_mass;
  }
  Eigen::Vector2d Cop() const { return {aux[BalanceAux::kCop], aux[BalanceAux::kCop + 1]}; }
  // leans the whole body forward by `angle` about the ankles' line: the root pitched, the ankles
  // dorsiflexed by as much, so the feet stay flat (and within a few mm of the ground)
  void Lean(double angle) {
    q[3] = std::cos(0.5 * angle);
    q[5] = std::sin(0.5 * angle);  // root quaternion w x y z: about +y, head forward
    for (const char* j : {"ankle_l_y", "ankle_r_y"}) {
      q[static_cast<size_t>(model.q_index[static_cast<size_t>(model.FindJoint(j))])] = angle;
    }
  }
  // the support polygon's corners: heel and toe x, from the foot's contact points (foot frame at
  // the ankle, which stands at x = 0 in the neutral pose)
  double HeelX() const { return ContactX(true); }
  double ToeX() const { return ContactX(false); }
  // the polygon's centroid x at the neutral pose: a trapezoid from the heel (width 2·0.12) to the
  // toe (2·0.13)
  double CentroidX() const {
    const double a = 0.24, b = 0.26;
    return HeelX() + (ToeX() - HeelX()) * (a + 2.0 * b) / (3.0 * (a + b));
  }
  double ContactX(bool heel) const {
    double x = heel ? 1e9 : -1e9;
    for (const sdk::ContactPoint& c : model.contacts) {
      if (model.bodies[static_cast<size_t>(c.body)].name != "foot_l") continue;
      x = heel ? std::min(x, c.position.x()) : std::max(x, c.position.x());
    }
    return x;
  }
};

Eigen::Vector3d TotalForce(const std::vector<sdk::ExternalForce<double>>& forces) {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (const auto& e : forces) f += e.force;
  return f;
}

Eigen::Vector3d MomentAbout(const std::vector<sdk::ExternalForce<double>>& forces,
                            const Eigen::Vector3d& c) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (const auto& e : forces) n += (e.point - c).cross(e.force) + e.torque;
  return n;
}

// the root's part of Σ Jᵀf against the root's generalised gravity
void ExpectRootBalanced(const Rig& rig, const std::vector<sdk::ExternalForce<double>>& forces) {
  const sdk::CharacterModel& m = rig.model;
  sdk::DynamicsWorkspace<double> ws;
  std::vector<double> jf(static_cast<size_t>(m.nv), 0.0);
  sdk::AddGeneralizedForce(m, rig.q.data(), forces, ws, jf.data());
  const Eigen::VectorXd g =
      sdk::GeneralizedGravity<double>(m, rig.q.data(), Eigen::Vector3d(0.0, 0.0, -kG));
  const std::vector<bool> root = m.UnactuatedVelocities();
  int checked = 0;
  for (int i = 0; i < m.nv; ++i) {
    if (!root[static_cast<size_t>(i)]) continue;
    EXPECT_NEAR(jf[static_cast<size_t>(i)], g[i], 1e-9) << "root velocity " << i;
    ++checked;
  }
  EXPECT_EQ(checked, 6);
}

TEST(StaticBalance, StandingPlanBalancesGravityExactly) {
  // zero gains: the CoP stays under the CoM, the ground reactions of a body at rest
  StaticBalanceSettings s;
  s.stiffness = 0.0;
  s.damping = 0.0;
  for (double lean : {0.0, 0.06}) {
    Rig rig(s);
    rig.Lean(lean);
    rig.Compute();
    const auto forces = rig.Forces();
    ASSERT_EQ(forces.size(), 2u) << "lean " << lean;  // one per foot
    const double mg = rig.model.TotalMass() * kG;
    const Eigen::Vector3d f = TotalForce(forces);
    EXPECT_NEAR(f.x(), 0.0, 1e-9);
    EXPECT_NEAR(f.y(), 0.0, 1e-9);
    EXPECT_NEAR(f.z(), mg, 1e-9);
    const Eigen::Vector3d com = rig.Com();
    EXPECT_LT(MomentAbout(forces, com).norm(), 1e-9);
    ExpectRootBalanced(rig, forces);
    // the same without the controller's state: the CoP under the CoM
    ExpectRootBalanced(rig, rig.Forces(false));
    // the symmetric stance shares the weight equally
    EXPECT_NEAR(forces[0].force.z(), 0.5 * mg, 1e-9);
    EXPECT_NEAR(rig.Cop().x(), com.x(), 1e-12);
  }
}

TEST(StaticBalance, SupportPolygonAndMarginOfTheStandingHuman) {
  Rig rig;
  rig.Compute();
  // both soles: 8 points, whose hull is the trapezoid heel corners → toe corners (4 vertices)
  EXPECT_EQ(rig.aux[BalanceAux::kHullCount], 4.0);
  // the neutral CoM stands over the ankles, nearest the heel edge: the margin is its distance
  const Eigen::Vector3d com = rig.Com();
  EXPECT_NEAR(com.y(), 0.0, 1e-12);
  EXPECT_NEAR(rig.aux[BalanceAux::kMargin], com.x() - rig.HeelX(), 1e-12);
  EXPECT_GT(rig.aux[BalanceAux::kMargin], 0.0);
  // the CoP lies in the polygon, at least the margin inside
  std::vector<Eigen::Vector2d> hull;
  for (int i = 0; i < 4; ++i) {
    hull.emplace_back(rig.aux[BalanceAux::kHull + 2 * i], rig.aux[BalanceAux::kHull + 2 * i + 1]);
  }
  EXPECT_GE(SignedDistance(hull, rig.Cop()), 0.02 - 1e-12);
  // the probe pads the polygon with its last vertex
  sdk::Interface iface;
  rig.balance.DescribeInterface(iface);
  for (const sdk::Probe& p : iface.probes) {
    if (p.name != "support") continue;
    sdk::ProbeValue v;
    p.read({{}, {}, rig.aux}, v);
    ASSERT_EQ(v.shape, (std::vector<int64_t>{8, 3}));
    EXPECT_EQ(v.data[3 * 7], v.data[3 * 3]);
  }
}

TEST(StaticBalance, CopMovesAgainstComErrorAndVelocity) {
  // linear inverted pendulum: the CoP offset p − c = (k_p (c − c_ref) + k_d ċ) / ω0², ω0² = g/h;
  // k_p = 1 keeps the neutral pose's CoP off the heel edge (the default 4 saturates there)
  StaticBalanceSettings soft;
  soft.stiffness = 1.0;
  soft.damping = 0.0;
  Rig rig(soft);
  rig.Compute();
  const Eigen::Vector3d com = rig.Com();
  const double omega0_sq = kG / com.z();
  const double offset = rig.Cop().x() - com.x();
  EXPECT_NEAR(offset, 1.0 * (com.x() - rig.CentroidX()) / omega0_sq, 1e-9);
  // the neutral CoM is behind the centroid, so the CoP goes further behind (it pushes forward)
  EXPECT_LT(offset, -0.005);
  EXPECT_NEAR(rig.Cop().y(), 0.0, 1e-12);

  // moving forward at 0.1 m/s moves the CoP forward by k_d · 0.1 / ω0²
  StaticBalanceSettings damped;
  damped.stiffness = 0.0;
  damped.damping = 4.0;
  Rig moving(damped);
  moving.v[0] = 0.1;  // the free root's world linear velocity x
  moving.Compute();
  EXPECT_NEAR(moving.Cop().x() - com.x(), 4.0 * 0.1 / omega0_sq, 1e-9);

  // leaning forward (CoM ahead of the centroid) puts the CoP ahead of the CoM
  Rig lean;
  lean.Lean(0.12);
  lean.Compute();
  EXPECT_GT(lean.Cop().x() - lean.Com().x(), 0.005);
  // and the planned forces push the CoM back: the horizontal reaction points backward
  EXPECT_LT(TotalForce(lean.Forces()).x(), 0.0);
}

TEST(StaticBalance, CopSaturatesAtTheEdgeAndAnkleHipAsksForTheRest) {
  for (Strategy strategy : {Strategy::kAnkle, Strategy::kAnkleHip}) {
    StaticBalanceSettings s;
    s.strategy = strategy;
    Rig rig(s);
    rig.v[0] = 2.0;  // far more than the feet can stop by the CoP alone
    rig.Compute();
    EXPECT_NEAR(rig.Cop().x(), rig.ToeX() - 0.02, 1e-12);
    EXPECT_NEAR(rig.Cop().y(), 0.0, 1e-12);
    const auto forces = rig.Forces();
    const Eigen::Vector3d com = rig.Com();
    const double m = rig.model.TotalMass();
    const Eigen::Vector3d f = TotalForce(forces);
    EXPECT_NEAR(f.z(), m * kG, 1e-9);
    const double h = com.z();
    if (strategy == Strategy::kAnkle) {
      // the force line runs through the CoM: no moment, the pendulum's push from the toe
      EXPECT_LT(MomentAbout(forces, com).norm(), 1e-9);
      EXPECT_NEAR(f.x(), m * kG * (com.x() - rig.Cop().x()) / h, 1e-9);
    } else {
      // the whole wanted CoM acceleration −k_p (c − c_ref) − k_d ċ, and a pitching moment
      const double wanted = -4.0 * (com.x() - rig.CentroidX()) - 4.0 * 2.0;
      EXPECT_NEAR(f.x() / m, wanted, 1e-9);
      EXPECT_GT(std::abs(MomentAbout(forces, com).y()), 1.0);
    }
  }
}

TEST(StaticBalance, FeedforwardTorquesAreInverseDynamicsWithThePlannedForces) {
  StaticBalanceSettings s;
  s.feedforward = true;
  Rig rig(s);
  rig.Lean(0.03);
  rig.Compute();
  const auto forces = rig.Forces();
  const Eigen::VectorXd tau = sdk::InverseDynamics<double>(
      rig.model, rig.q.data(), nullptr, nullptr, Eigen::Vector3d(0.0, 0.0, -kG), forces);
  double largest = 0.0;
  for (int i = 0; i < rig.model.nv; ++i) {
    EXPECT_NEAR(rig.torque[static_cast<size_t>(i)], tau[i], 1e-9) << "velocity " << i;
    largest = std::max(largest, std::abs(tau[i]));
  }
  EXPECT_GT(largest, 10.0);  // the hips and ankles carry real loads
}

TEST(StaticBalance, GeometryHelpers) {
  std::vector<Eigen::Vector2d> pts = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0.5, 0}};
  std::vector<Eigen::Vector2d> hull;
  ConvexHull(pts, hull);
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_NEAR(SignedDistance(hull, {0.5, 0.5}), 0.5, 1e-15);
  EXPECT_NEAR(SignedDistance(hull, {0.5, 0.1}), 0.1, 1e-15);
  EXPECT_NEAR(SignedDistance(hull, {2.0, 0.5}), -1.0, 1e-15);
  EXPECT_NEAR(SignedDistance(hull, {2.0, 2.0}), -std::sqrt(2.0), 1e-15);
  const Eigen::Vector2d c = ClampToPolygon(hull, {3.0, 0.5}, 0.1);
  EXPECT_NEAR(c.x(), 0.9, 1e-15);
  EXPECT_NEAR(c.y(), 0.5, 1e-15);
  const Eigen::Vector2d corner = ClampToPolygon(hull, {3.0, 3.0}, 0.1);
  EXPECT_NEAR(corner.x(), 0.9, 1e-15);
  EXPECT_NEAR(corner.y(), 0.9, 1e-15);
  // a margin wider than the polygon leaves its centroid
  const Eigen::Vector2d mid = ClampToPolygon(hull, {3.0, 3.0}, 0.7);
  EXPECT_NEAR(mid.x(), 0.5, 1e-15);
  EXPECT_NEAR(mid.y(), 0.5, 1e-15);
}

TEST(StaticBalance, BadInputIsRefusedWithClearMessages) {
  auto arm = sdk::BuiltinCharacter("rig_arm2");
  ASSERT_TRUE(arm.ok());
  FakeCharacter fixed(std::move(arm).value());
  TestHost fixed_host(&fixed);
  StaticBalanceSettings s;
  s.target = Ref("human");
  try {
    StaticBalance b(s, fixed_host);
    FAIL() << "a fixed-base target was accepted";
  } catch (const sdk::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("parameter 'target' = 'human'"), std::string::npos) << m;
    EXPECT_NE(m.find("has no free root"), std::string::npos) << m;
    EXPECT_NE(m.find("model='human'"), std::string::npos) << m;
  }

  FakeCharacter human(Human());
  TestHost host(&human);
  s.target = Ref("nobody");
  try {
    StaticBalance b(s, host);
    FAIL() << "a missing target was accepted";
  } catch (const sdk::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'nobody' is not a character simulator"),
              std::string::npos)
        << e.what();
  }
  s.target = Ref("human");
  s.feet = "foot_l, hoof_r";
  try {
    StaticBalance b(s, host);
    FAIL() << "an unknown foot was accepted";
  } catch (const sdk::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("parameter 'feet' = 'foot_l, hoof_r'"), std::string::npos) << m;
    EXPECT_NE(m.find("has no body 'hoof_r'"), std::string::npos) << m;
    EXPECT_NE(m.find("foot_r"), std::string::npos) << m;  // the bodies are listed
  }
  s.feet = "thigh_l foot_r";
  try {
    StaticBalance b(s, host);
    FAIL() << "a foot without contact points was accepted";
  } catch (const sdk::Error& e) {
    EXPECT_NE(std::string(e.what()).find("body 'thigh_l' of model 'human' has no contact points"),
              std::string::npos)
        << e.what();
  }
  // the feet named explicitly are the default ones
  s.feet = "foot_l foot_r";
  StaticBalance named(s, host);
  s.feet = "";
  StaticBalance defaults(s, host);
  EXPECT_EQ(named.FootBodies(), defaults.FootBodies());
}

}  // namespace
}  // namespace choreo::balance
