// The built-in characters: every one validates, the rigs carry digest 002 §8's numbers, and the
// human carries de Leva's (1996) masses, stands on the floor at its neutral pose and is symmetric.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "choreo/sdk/character.h"
#include "choreo/sdk/kinematics.h"

namespace choreo::sdk {
namespace {

CharacterModel Load(std::string_view name) {
  Result<CharacterModel> r = BuiltinCharacter(name);
  EXPECT_TRUE(r.ok()) << r.status().message();
  return r.ok() ? r.value() : CharacterModel{};
}

Kinematics<double> Fk(const CharacterModel& m, const Eigen::VectorXd& q) {
  Kinematics<double> kin;
  ForwardKinematics(m, q.data(), kin);
  return kin;
}

// Generalized gravity force Σ_b J_b(com)ᵀ m_b g, g = (0, 0, −9.81).
Eigen::VectorXd GravityForce(const CharacterModel& m, const Kinematics<double>& kin) {
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(m.nv);
  Eigen::Matrix<double, 3, Eigen::Dynamic> J;
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    if (m.bodies[b].mass <= 0.0) continue;
    PointJacobian(m, kin, static_cast<int>(b), m.bodies[b].com, J);
    tau += J.transpose() * Eigen::Vector3d(0.0, 0.0, -9.81 * m.bodies[b].mass);
  }
  return tau;
}

// The right-side name of a left-side body or joint ("clavicle_l_link" → "clavicle_r_link"), or ""
// when `name` is not on the left.
std::string RightOf(const std::string& name) {
  for (size_t at = name.find("_l"); at != std::string::npos; at = name.find("_l", at + 1)) {
    if (at + 2 == name.size() || name[at + 2] == '_') {
      std::string r = name;
      r[at + 1] = 'r';
      return r;
    }
  }
  return "";
}

bool IsRight(const std::string& name) {
  for (size_t at = name.find("_r"); at != std::string::npos; at = name.find("_r", at + 1)) {
    if (at + 2 == name.size() || name[at + 2] == '_') return true;
  }
  return false;
}

TEST(BuiltinCharacters, EveryNameValidatesAndKeepsItsName) {
  const std::vector<std::string> names = BuiltinCharacterNames();
  ASSERT_EQ(names.size(), 4u);
  for (const std::string& n : names) {
    Result<CharacterModel> r = BuiltinCharacter(n);
    ASSERT_TRUE(r.ok()) << n << ": " << r.status().message();
    CharacterModel m = r.value();
    EXPECT_EQ(m.name, n);
    EXPECT_EQ(m.source, "built-in");
    EXPECT_TRUE(m.Validate().ok()) << n;
    EXPECT_EQ(static_cast<int>(m.CoordinateNames().size()), m.nq) << n;
  }
}

// The joint-space mass matrix Σ_b m_b J_cᵀ J_c + J_ωᵀ R I Rᵀ J_ω is positive definite at a
// general pose: no massless link leaves a velocity without inertia.
TEST(BuiltinCharacters, MassMatrixIsPositiveDefinite) {
  for (const std::string& n : BuiltinCharacterNames()) {
    const CharacterModel m = Load(n);
    Eigen::VectorXd q = m.NeutralQ();
    for (int i = 0; i < m.nq; ++i) q[i] += 0.1 * std::sin(1.7 * i + 0.3);  // quaternions renormalise
    const Kinematics<double> kin = Fk(m, q);
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(m.nv, m.nv);
    Eigen::Matrix<double, 6, Eigen::Dynamic> J;
    for (size_t b = 0; b < m.bodies.size(); ++b) {
      const Body& body = m.bodies[b];
      if (body.mass <= 0.0) continue;
      BodyJacobian(m, kin, static_cast<int>(b), J);
      const Eigen::Matrix3d& R = kin.body[b].R;
      const Eigen::Vector3d r = R * body.com;
      Eigen::Matrix3d rx;
      rx << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
      const Eigen::MatrixXd Jw = J.topRows<3>();
      const Eigen::MatrixXd Jc = J.bottomRows<3>() - rx * Jw;
      M += body.mass * Jc.transpose() * Jc + Jw.transpose() * R * body.inertia * R.transpose() * Jw;
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 1e-6) << n;
  }
}

TEST(BuiltinCharacters, UnknownNameListsTheNames) {
  Result<CharacterModel> r = BuiltinCharacter("robot");
  ASSERT_FALSE(r.ok());
  const std::string& msg = r.status().message();
  EXPECT_NE(msg.find("'robot'"), std::string::npos) << msg;
  for (const std::string& n : BuiltinCharacterNames()) EXPECT_NE(msg.find(n), std::string::npos) << msg;
}

TEST(BuiltinRigHinge, GravityTorqueIsMinusMgrSinPhi) {
  const CharacterModel m = Load("rig_hinge");
  ASSERT_EQ(m.nq, 1);
  ASSERT_EQ(m.nv, 1);
  EXPECT_DOUBLE_EQ(m.TotalMass(), 5.0);
  for (const double phi : {-3.0, -1.2, -0.3, 0.0, 0.4, 1.5707963267948966, 2.5, 3.3}) {
    Eigen::VectorXd q(1);
    q << phi;
    const Kinematics<double> kin = Fk(m, q);
    EXPECT_NEAR(GravityForce(m, kin)[0], -14.715 * std::sin(phi), 1e-12) << "phi " << phi;
  }
  // φ = 0 hangs straight down from the pivot 1 m up; φ > 0 swings towards +x
  Eigen::VectorXd q(1);
  q << 0.0;
  EXPECT_TRUE(PointPosition(Fk(m, q), 0, {0, 0, -0.6}).isApprox(Eigen::Vector3d(0, 0, 0.4), 1e-15));
  q << 0.5;
  EXPECT_GT(PointPosition(Fk(m, q), 0, {0, 0, -0.6}).x(), 0.0);
  EXPECT_EQ(m.bodies[0].joint.lower, std::vector<double>{-3.4});
  EXPECT_EQ(m.bodies[0].joint.upper, std::vector<double>{3.4});
  EXPECT_TRUE(m.contacts.empty());
}

TEST(BuiltinRigHinge, InertiaAboutThePivotIsPointSix) {
  const CharacterModel m = Load("rig_hinge");
  const Body& rod = m.bodies[0];
  const Eigen::Vector3d a = rod.joint.axis;
  // parallel-axis theorem: I_pivot = aᵀ I_com a + m |c⊥|², c⊥ = the COM's distance from the axis
  const Eigen::Vector3d c_perp = rod.com - a * a.dot(rod.com);
  EXPECT_NEAR(a.dot(rod.inertia * a) + rod.mass * c_perp.squaredNorm(), 0.6, 1e-15);
}

TEST(BuiltinRigArm2, MassesLengthsAndTip) {
  const CharacterModel m = Load("rig_arm2");
  ASSERT_EQ(m.nv, 2);
  ASSERT_EQ(m.bodies.size(), 2u);
  EXPECT_DOUBLE_EQ(m.bodies[0].mass, 2.0);
  EXPECT_DOUBLE_EQ(m.bodies[1].mass, 1.5);
  EXPECT_EQ(m.bodies[0].parent, -1);
  const Eigen::Vector3d base(0, 0, 1.0), tip_local(0.35, 0, 0);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(2);
  Kinematics<double> kin = Fk(m, q);
  EXPECT_TRUE(kin.body[0].p.isApprox(base));
  EXPECT_TRUE(PointPosition(kin, 1, tip_local).isApprox(base + Eigen::Vector3d(0.65, 0, 0), 1e-15));
  EXPECT_TRUE(PointPosition(kin, 0, m.bodies[0].com).isApprox(base + Eigen::Vector3d(0.15, 0, 0)));
  EXPECT_TRUE(PointPosition(kin, 1, m.bodies[1].com).isApprox(base + Eigen::Vector3d(0.475, 0, 0)));
  // I_com = m l²/12 about the hinge axis
  const Eigen::Vector3d a = m.bodies[0].joint.axis;
  EXPECT_NEAR(a.dot(m.bodies[0].inertia * a), 2.0 * 0.09 / 12.0, 1e-15);
  EXPECT_NEAR(a.dot(m.bodies[1].inertia * a), 1.5 * 0.35 * 0.35 / 12.0, 1e-15);
  // q1 is absolute from horizontal (positive raises the arm), q2 relative
  q << 0.5, 0.7;
  kin = Fk(m, q);
  const Eigen::Vector3d tip = PointPosition(kin, 1, tip_local) - base;
  EXPECT_NEAR(tip.x(), 0.30 * std::cos(0.5) + 0.35 * std::cos(1.2), 1e-15);
  EXPECT_NEAR(tip.y(), 0.0, 1e-15);
  EXPECT_NEAR(tip.z(), 0.30 * std::sin(0.5) + 0.35 * std::sin(1.2), 1e-15);
  // gravity: τ1 = −g cos q1 (m1 c1 + m2 l1) − g m2 c2 cos(q1 + q2), τ2 = −g m2 c2 cos(q1 + q2)
  const Eigen::VectorXd tau = GravityForce(m, kin);
  const double t2 = -9.81 * 1.5 * 0.175 * std::cos(1.2);
  EXPECT_NEAR(tau[1], t2, 1e-12);
  EXPECT_NEAR(tau[0], -9.81 * std::cos(0.5) * (2.0 * 0.15 + 1.5 * 0.30) + t2, 1e-12);
}

TEST(BuiltinRigTorsoArm, HorizontalPlaneNumbers) {
  const CharacterModel m = Load("rig_torso_arm");
  ASSERT_EQ(m.nv, 2);
  const Body& torso = m.bodies[0];
  const Body& arm = m.bodies[1];
  EXPECT_DOUBLE_EQ(torso.mass, 30.0);
  EXPECT_DOUBLE_EQ(arm.mass, 3.5);
  EXPECT_TRUE(torso.com.isZero());
  EXPECT_NEAR(torso.joint.axis.dot(torso.inertia * torso.joint.axis), 1.2, 1e-15);
  EXPECT_NEAR(arm.joint.axis.dot(arm.inertia * arm.joint.axis), 0.105, 1e-15);
  EXPECT_NEAR(arm.offset.norm(), 0.2, 1e-15);
  EXPECT_NEAR(arm.com.norm(), 0.3, 1e-15);
  // gravity does no work at any pose: both axes are vertical
  Eigen::VectorXd q(2);
  q << 0.8, -1.1;
  EXPECT_LT(GravityForce(m, Fk(m, q)).norm(), 1e-12);
  // the arm points radially outwards at q2 = 0 (the geometry CT-13's numbers come from)
  q << 0.0, 0.0;
  const Kinematics<double> kin = Fk(m, q);
  const Eigen::Vector3d sh = kin.body[1].p - kin.body[0].p;
  const Eigen::Vector3d c = PointPosition(kin, 1, arm.com) - kin.body[0].p;
  EXPECT_NEAR(c.norm(), 0.5, 1e-15);
  EXPECT_NEAR(sh.normalized().dot(c.normalized()), 1.0, 1e-15);
}

// ---- the human -----------------------------------------------------------------------------------

TEST(BuiltinHuman, LayoutAndMass) {
  const CharacterModel m = Load("human");
  EXPECT_EQ(m.nv, 46);
  EXPECT_EQ(m.nq, 54);  // 46 + 1 (root quaternion) + 7 ball joints
  EXPECT_EQ(m.bodies.size(), 27u);
  int balls = 0, massless = 0;
  for (const Body& b : m.bodies) {
    balls += b.joint.type == JointType::kBall;
    massless += b.mass == 0.0;
  }
  EXPECT_EQ(balls, 7);
  EXPECT_EQ(massless, 8);
  // every massless link is a revolute with exactly one child and no contact points (what the
  // MuJoCo writer folds into the child exactly; a massless ball would need a made-up tiny mass)
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    if (m.bodies[b].mass != 0.0) continue;
    EXPECT_EQ(m.bodies[b].joint.type, JointType::kRevolute) << m.bodies[b].name;
    int children = 0;
    for (const Body& c : m.bodies) children += c.parent == static_cast<int>(b);
    EXPECT_EQ(children, 1) << m.bodies[b].name;
    for (const ContactPoint& c : m.contacts) EXPECT_NE(c.body, static_cast<int>(b)) << m.bodies[b].name;
  }
  EXPECT_EQ(m.bodies[0].joint.type, JointType::kFree);
  EXPECT_NEAR(m.TotalMass(), 75.0, 1e-9);
  const std::vector<bool> unact = m.UnactuatedVelocities();
  EXPECT_EQ(std::count(unact.begin(), unact.end(), true), 6);
  // the G11 layout, joint by joint
  const std::map<std::string, int> nv = {
      {"root", 6},     {"lumbar", 3},       {"thoracic", 3},     {"neck", 3},    {"head_nod", 1},
      {"clavicle_l_z", 1}, {"clavicle_l_x", 1}, {"shoulder_l", 3}, {"elbow_l", 1}, {"forearm_l", 1},
      {"wrist_l_x", 1}, {"wrist_l_y", 1},   {"hip_l", 3},        {"knee_l", 1},  {"ankle_l_y", 1},
      {"ankle_l_x", 1}};
  int total = 0;
  for (const auto& [name, n] : nv) {
    for (const bool right : {false, true}) {
      const std::string jn = right ? RightOf(name) : name;
      if (jn.empty()) continue;  // a midline joint
      const int b = m.FindJoint(jn);
      ASSERT_GE(b, 0) << jn;
      EXPECT_EQ(JointNv(m.bodies[static_cast<size_t>(b)].joint.type), n) << jn;
      total += n;
    }
  }
  EXPECT_EQ(total, 46);
}

TEST(BuiltinHuman, SegmentMassesAreDeLevaTimes75) {
  const CharacterModel m = Load("human");
  // body → de Leva male mass % (upper trunk less the two 0.15 kg clavicles)
  const std::map<std::string, double> pct = {
      {"abdomen", 16.33},   {"pelvis", 11.17},   {"upper_arm_l", 2.71},
      {"forearm_l", 1.62},  {"hand_l", 0.61},     {"thigh_l", 14.16},  {"shank_l", 4.33},
      {"foot_l", 1.37},     {"upper_arm_r", 2.71}, {"forearm_r", 1.62}, {"hand_r", 0.61},
      {"thigh_r", 14.16},   {"shank_r", 4.33},    {"foot_r", 1.37}};
  for (const auto& [name, p] : pct) {
    const int b = m.FindBody(name);
    ASSERT_GE(b, 0) << name;
    EXPECT_NEAR(m.bodies[static_cast<size_t>(b)].mass, p / 100.0 * 75.0, 1e-12) << name;
  }
  EXPECT_NEAR(m.bodies[static_cast<size_t>(m.FindBody("thigh_l"))].mass, 10.62, 0.005);
  EXPECT_NEAR(m.bodies[static_cast<size_t>(m.FindBody("thorax"))].mass, 0.1596 * 75.0 - 0.30, 1e-12);
  EXPECT_NEAR(m.bodies[static_cast<size_t>(m.FindBody("clavicle_l"))].mass, 0.15, 1e-15);
  // the three trunk parts and the clavicles make de Leva's whole trunk, 43.46 %
  double trunk = 0.0;
  for (const char* n : {"pelvis", "abdomen", "thorax", "clavicle_l", "clavicle_r"}) {
    trunk += m.bodies[static_cast<size_t>(m.FindBody(n))].mass;
  }
  EXPECT_NEAR(trunk, 0.4346 * 75.0, 1e-12);
  // worked-example moments (anthropometry.md): thigh 0.20703, shank transverse 0.03832
  const Body& thigh = m.bodies[static_cast<size_t>(m.FindBody("thigh_l"))];
  EXPECT_NEAR(thigh.inertia(0, 0), 0.20703, 5e-6);
  EXPECT_NEAR(thigh.inertia(2, 2), 0.04246, 5e-6);
  EXPECT_NEAR(m.bodies[static_cast<size_t>(m.FindBody("shank_l"))].inertia(1, 1), 0.03832, 5e-6);
}

// The neck and head bodies together are de Leva's head row: mass, COM and tensor at neutral.
TEST(BuiltinHuman, NeckAndHeadTogetherAreDeLevasHead) {
  const CharacterModel m = Load("human");
  const Kinematics<double> kin = Fk(m, m.NeutralQ());
  const int ids[] = {m.FindBody("neck"), m.FindBody("head")};
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  for (const int b : ids) {
    ASSERT_GE(b, 0);
    const Body& body = m.bodies[static_cast<size_t>(b)];
    mass += body.mass;
    com += body.mass * PointPosition(kin, b, body.com);
  }
  com /= mass;
  EXPECT_NEAR(mass, 0.0694 * 75.0, 1e-12);
  EXPECT_NEAR(com.z(), 1.75 - 0.1221, 5e-5);  // worked example: 0.1221 m below the vertex
  EXPECT_NEAR(com.x(), 0.0, 1e-15);
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  for (const int b : ids) {
    const Body& body = m.bodies[static_cast<size_t>(b)];
    const Eigen::Matrix3d& R = kin.body[static_cast<size_t>(b)].R;
    const Eigen::Vector3d d = PointPosition(kin, b, body.com) - com;
    I += R * body.inertia * R.transpose() +
         body.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  EXPECT_NEAR(I(0, 0), 0.02848, 5e-6);
  EXPECT_NEAR(I(1, 1), 0.03073, 5e-6);
  EXPECT_NEAR(I(2, 2), 0.02116, 5e-6);
  EXPECT_NEAR((I - Eigen::Matrix3d(I.diagonal().asDiagonal())).norm(), 0.0, 1e-15);
}

TEST(BuiltinHuman, NeutralPoseStandsOnTheFloor) {
  const CharacterModel m = Load("human");
  const Eigen::VectorXd q = m.NeutralQ();
  const Kinematics<double> kin = Fk(m, q);
  double lowest = 1e9, highest = -1e9;
  int on_floor = 0;
  for (const ContactPoint& c : m.contacts) {
    const double z = PointPosition(kin, c.body, c.position).z();
    lowest = std::min(lowest, z - c.radius);
    highest = std::max(highest, z + c.radius);
    on_floor += std::fabs(z - c.radius) < 1e-12;
  }
  EXPECT_NEAR(lowest, 0.0, 1e-12);
  EXPECT_EQ(on_floor, 8);  // four corners of each sole
  EXPECT_NEAR(highest, 1.75, 0.02);
  // the head shape reaches the same height
  const int head = m.FindBody("head");
  for (const BodyShape& s : m.bodies[static_cast<size_t>(head)].shapes) {
    EXPECT_NEAR(PointPosition(kin, head, s.from).z() + s.radius, 1.75, 0.02);
  }
  // the root coordinates are the pelvis pose
  EXPECT_NEAR(q[2], kin.body[0].p.z(), 0.0);
  EXPECT_GT(q[2], 0.85);
  EXPECT_LT(q[2], 1.0);
  const double com_z = CenterOfMass(m, kin).z();
  EXPECT_GT(com_z, 0.53 * 1.75);
  EXPECT_LT(com_z, 0.60 * 1.75);
  EXPECT_NEAR(CenterOfMass(m, kin).y(), 0.0, 1e-12);
  // the feet are flat: every sole corner of a foot at the same height at any root height
  int counted = 0;
  for (const ContactPoint& c : m.contacts) {
    if (c.radius == 0.0) {
      EXPECT_NEAR(PointPosition(kin, c.body, c.position).z(), 0.0, 1e-12);
      ++counted;
    }
  }
  EXPECT_EQ(counted, 8);
}

// The mirror image of a left-side pose: revolute angles equal, ball quaternions (w, −x, y, −z).
TEST(BuiltinHuman, LeftAndRightMirrorEachOther) {
  const CharacterModel m = Load("human");
  Eigen::VectorXd q = m.NeutralQ();
  auto check = [&](const char* what) {
    const Kinematics<double> kin = Fk(m, q);
    int pairs = 0;
    for (size_t b = 0; b < m.bodies.size(); ++b) {
      const std::string& n = m.bodies[b].name;
      const std::string rn = RightOf(n);
      if (rn.empty()) {
        // a body on the midline stays there
        if (!IsRight(n)) {
          EXPECT_NEAR(kin.body[b].p.y(), 0.0, 1e-15) << what << " " << n;
        }
        continue;
      }
      const int r = m.FindBody(rn);
      ASSERT_GE(r, 0) << rn;
      const Eigen::Vector3d pl = kin.body[b].p, pr = kin.body[static_cast<size_t>(r)].p;
      EXPECT_TRUE(pr.isApprox(Eigen::Vector3d(pl.x(), -pl.y(), pl.z()), 1e-12)) << what << " " << n;
      const Eigen::Vector3d cl = PointPosition(kin, static_cast<int>(b), m.bodies[b].com);
      const Eigen::Vector3d cr = PointPosition(kin, r, m.bodies[static_cast<size_t>(r)].com);
      EXPECT_TRUE(cr.isApprox(Eigen::Vector3d(cl.x(), -cl.y(), cl.z()), 1e-12)) << what << " " << n;
      const Eigen::Matrix3d S = Eigen::Vector3d(1, -1, 1).asDiagonal();
      EXPECT_TRUE(kin.body[static_cast<size_t>(r)].R.isApprox(S * kin.body[b].R * S, 1e-12)) << what << " " << n;
      EXPECT_NEAR(m.bodies[b].mass, m.bodies[static_cast<size_t>(r)].mass, 0.0) << n;
      ++pairs;
    }
    EXPECT_EQ(pairs, 11) << what;
  };
  check("neutral");
  // a posed left side and its mirror image on the right
  unsigned seed = 7;
  auto rnd = [&] { seed = seed * 1103515245u + 12345u; return ((seed >> 8) & 0xffff) / 65535.0 * 2.0 - 1.0; };
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    const std::string rn = RightOf(m.bodies[b].name);
    if (rn.empty()) continue;
    const size_t r = static_cast<size_t>(m.FindBody(rn));
    const int il = m.q_index[b], ir = m.q_index[r];
    switch (m.bodies[b].joint.type) {
      case JointType::kRevolute: q[il] = q[ir] = 0.8 * rnd(); break;
      case JointType::kBall: {
        Eigen::Vector4d w(1.0, 0.5 * rnd(), 0.5 * rnd(), 0.5 * rnd());
        w.normalize();
        q.segment<4>(il) = w;
        q.segment<4>(ir) << w[0], -w[1], w[2], -w[3];
        break;
      }
      default: break;
    }
  }
  check("posed");
}

TEST(BuiltinHuman, PositiveAnglesMeanTheDocumentedMotions) {
  const CharacterModel m = Load("human");
  const Eigen::VectorXd q0 = m.NeutralQ();
  const Kinematics<double> k0 = Fk(m, q0);
  // moving `joint` by +0.3 rad moves the origin of body `probe` (or a point on it) by `sign`·`axis`
  auto moved = [&](const std::string& joint, const std::string& probe, const Eigen::Vector3d& local) {
    Eigen::VectorXd q = q0;
    q[m.q_index[static_cast<size_t>(m.FindJoint(joint))]] += 0.3;
    const int b = m.FindBody(probe);
    return Eigen::Vector3d(PointPosition(Fk(m, q), b, local) - PointPosition(k0, b, local));
  };
  for (const char* s : {"_l", "_r"}) {
    const std::string side = s;
    const double lateral = side == "_l" ? 1.0 : -1.0;
    EXPECT_LT(moved("knee" + side, "foot" + side, {0, 0, 0}).x(), -0.1) << "knee flexion: foot back";
    EXPECT_GT(moved("elbow" + side, "hand" + side, {0, 0, 0}).x(), 0.05) << "elbow flexion: hand forward";
    EXPECT_GT(moved("clavicle" + side + "_x", "upper_arm" + side, {0, 0, 0}).z(), 0.01) << "elevation";
    EXPECT_GT(moved("clavicle" + side + "_z", "upper_arm" + side, {0, 0, 0}).x(), 0.01) << "protraction";
    EXPECT_GT(moved("ankle" + side + "_y", "foot" + side, {0.2, 0, -0.07}).z(), 0.03) << "dorsiflexion";
    EXPECT_GT(moved("ankle" + side + "_x", "foot" + side, {0.0, -lateral * 0.04, -0.07}).z(), 0.005)
        << "inversion lifts the medial edge";
    EXPECT_LT(lateral * moved("wrist" + side + "_x", "hand" + side, {0, 0, -0.1}).y(), -0.01)
        << "wrist flexion: fingers toward the thigh";
    EXPECT_GT(moved("wrist" + side + "_y", "hand" + side, {0, 0, -0.1}).x(), 0.01) << "radial deviation";
    EXPECT_LT(lateral * moved("forearm" + side, "hand" + side, {0.03, 0, -0.05}).y(), -0.005)
        << "pronation turns the thumb in";
  }
  EXPECT_GT(moved("head_nod", "head", {0, 0, 0.15}).x(), 0.02) << "nod: the top of the head forward";
}

}  // namespace
}  // namespace choreo::sdk
