// The MJCF import checked against MuJoCo itself: the imported CharacterModel must reproduce
// MuJoCo's forward kinematics, centre of mass and momenta coordinate for coordinate (q = qpos,
// v = qvel), on Debian's sample humanoids and on small files for the cases that need a chain of
// massless links, a ref, an off-centre anchor or a rotated inertia.
#ifdef CHOREO_HAVE_MUJOCO

#include "mjcf_import.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "choreo/sdk/character.h"
#include "choreo/sdk/kinematics.h"

namespace choreo::core {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using ModelPtr = std::unique_ptr<mjModel, void (*)(mjModel*)>;
using DataPtr = std::unique_ptr<mjData, void (*)(mjData*)>;

std::string DataFile(const std::string& name) {
  return std::string(CHOREO_TEST_DATA_DIR) + "/mjcf/" + name;
}
std::string SampleFile(const std::string& name) {
  return std::string(CHOREO_MUJOCO_MODEL_DIR) + "/" + name;
}

ModelPtr LoadMujoco(const std::string& path) {
  char err[1024] = "";
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, err, sizeof err), mj_deleteModel);
  EXPECT_NE(m, nullptr) << path << ": " << err;
  return m;
}

Vector3d Vec(const mjtNum* v) { return Vector3d(v[0], v[1], v[2]); }
Matrix3d Mat(const mjtNum* rowmajor) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rowmajor);
}

std::string BodyName(const mjModel* m, int mb) {
  const char* n = mj_id2name(m, mjOBJ_BODY, mb);
  return (n != nullptr && n[0] != '\0') ? std::string(n) : "body" + std::to_string(mb);
}

// Where our frame of MuJoCo body mb sits in its MuJoCo frame: at the anchor of its last joint.
Vector3d FrameShift(const mjModel* m, int mb) {
  const int jn = m->body_jntnum[mb];
  if (jn == 0 || m->jnt_type[m->body_jntadr[mb]] == mjJNT_FREE) return Vector3d::Zero();
  return Vec(m->jnt_pos + 3 * (m->body_jntadr[mb] + jn - 1));
}

// A random configuration: hinge/slide within range (or a generous span), random unit quaternions.
std::vector<double> RandomQpos(const mjModel* m, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> normal;
  std::vector<double> q(m->qpos0, m->qpos0 + m->nq);
  auto quaternion = [&](double* out) {
    double n = 0.0;
    for (int k = 0; k < 4; ++k) {
      out[k] = normal(rng);
      n += out[k] * out[k];
    }
    for (int k = 0; k < 4; ++k) out[k] /= std::sqrt(n);
  };
  for (int j = 0; j < m->njnt; ++j) {
    double* qj = q.data() + m->jnt_qposadr[j];
    const double lo = m->jnt_range[2 * j], hi = m->jnt_range[2 * j + 1];
    switch (m->jnt_type[j]) {
      case mjJNT_HINGE:
        qj[0] = m->jnt_limited[j] ? lo + (hi - lo) * 0.5 * (1.0 + unit(rng)) : M_PI * unit(rng);
        break;
      case mjJNT_SLIDE:
        qj[0] = m->jnt_limited[j] ? lo + (hi - lo) * 0.5 * (1.0 + unit(rng)) : 0.5 * unit(rng);
        break;
      case mjJNT_BALL:
        quaternion(qj);
        break;
      case mjJNT_FREE:
        for (int k = 0; k < 3; ++k) qj[k] += unit(rng);
        quaternion(qj + 3);
        break;
    }
  }
  return q;
}

// The largest differences between our model and MuJoCo at one state.
struct Differences {
  double position = 0.0;      // body frame origins, m
  double rotation = 0.0;      // body rotation matrices, max entry
  double shape = 0.0;         // sphere/capsule geom centres and ends, m
  double com = 0.0;           // whole-body centre of mass, m
  double omega = 0.0;         // body angular velocities, rad/s
  double com_velocity = 0.0;  // body centre-of-mass velocities, m/s
  double linear = 0.0;        // linear momentum, kg·m/s
  double angular = 0.0;       // angular momentum about the centre of mass, kg·m²/s
  void Max(const Differences& o) {
    position = std::max(position, o.position);
    rotation = std::max(rotation, o.rotation);
    shape = std::max(shape, o.shape);
    com = std::max(com, o.com);
    omega = std::max(omega, o.omega);
    com_velocity = std::max(com_velocity, o.com_velocity);
    linear = std::max(linear, o.linear);
    angular = std::max(angular, o.angular);
  }
};

Differences Compare(const mjModel* m, const sdk::CharacterModel& model, const double* qpos,
                    const double* qvel) {
  DataPtr data(mj_makeData(m), mj_deleteData);
  mjData* d = data.get();
  std::copy(qpos, qpos + m->nq, d->qpos);
  std::copy(qvel, qvel + m->nv, d->qvel);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_comVel(m, d);

  // MuJoCo normalises the quaternions in qpos; our kinematics normalises on the fly
  sdk::Kinematics<double> kin;
  sdk::ForwardKinematics(model, qpos, kin);
  std::vector<sdk::BodyVelocity<double>> vel;
  sdk::BodyVelocities(model, kin, qvel, vel);

  Differences diff;
  double mass = 0.0;
  Vector3d com = Vector3d::Zero(), momentum = Vector3d::Zero();
  std::vector<Vector3d> com_velocity(static_cast<size_t>(m->nbody), Vector3d::Zero());
  std::vector<Vector3d> omega(static_cast<size_t>(m->nbody), Vector3d::Zero());
  for (int mb = 1; mb < m->nbody; ++mb) {
    const int b = model.FindBody(BodyName(m, mb));
    EXPECT_GE(b, 0) << "MuJoCo body " << BodyName(m, mb) << " is missing";
    if (b < 0) continue;
    const sdk::Pose<double>& pose = kin.body[static_cast<size_t>(b)];
    const Matrix3d R = Mat(d->xmat + 9 * mb);
    const Vector3d frame = Vec(d->xpos + 3 * mb) + R * FrameShift(m, mb);
    diff.position = std::max(diff.position, (pose.p - frame).norm());
    diff.rotation = std::max(diff.rotation, (pose.R - R).cwiseAbs().maxCoeff());

    // spheres and capsules: the shape list follows the geom order, planes and height fields left
    // out
    const sdk::Body& body = model.bodies[static_cast<size_t>(b)];
    size_t s = 0;
    for (int g = m->body_geomadr[mb]; g >= 0 && g < m->body_geomadr[mb] + m->body_geomnum[mb];
         ++g) {
      if (m->geom_type[g] == mjGEOM_PLANE || m->geom_type[g] == mjGEOM_HFIELD) continue;
      const sdk::BodyShape& shape = body.shapes.at(s++);
      const Vector3d centre = Vec(d->geom_xpos + 3 * g);
      const Vector3d z = Mat(d->geom_xmat + 9 * g).col(2);
      if (m->geom_type[g] == mjGEOM_SPHERE) {
        diff.shape = std::max(diff.shape, (pose.p + pose.R * shape.from - centre).norm());
      } else if (m->geom_type[g] == mjGEOM_CAPSULE) {
        const double h = m->geom_size[3 * g + 1];
        diff.shape = std::max(diff.shape, (pose.p + pose.R * shape.from - (centre - z * h)).norm());
        diff.shape = std::max(diff.shape, (pose.p + pose.R * shape.to - (centre + z * h)).norm());
      }
    }
    EXPECT_EQ(s, body.shapes.size()) << body.name;

    // MuJoCo's body velocity at its centre of mass, world axes: (angular, linear)
    mjtNum v6[6];
    mj_objectVelocity(m, d, mjOBJ_BODY, mb, v6, 0);
    omega[static_cast<size_t>(mb)] = Vec(v6);
    com_velocity[static_cast<size_t>(mb)] = Vec(v6 + 3);
    const sdk::BodyVelocity<double>& bv = vel[static_cast<size_t>(b)];
    diff.omega = std::max(diff.omega, (bv.omega - Vec(v6)).norm());
    if (body.mass > 0.0) {
      const Vector3d ours = bv.v + bv.omega.cross(pose.R * body.com);
      diff.com_velocity = std::max(diff.com_velocity, (ours - Vec(v6 + 3)).norm());
    }
    mass += m->body_mass[mb];
    com += m->body_mass[mb] * Vec(d->xipos + 3 * mb);
    momentum += m->body_mass[mb] * Vec(v6 + 3);
  }
  com /= mass;
  // angular momentum about the centre of mass, summed from MuJoCo's inertial frames
  const Vector3d com_dot = momentum / mass;
  Vector3d angular = Vector3d::Zero();
  for (int mb = 1; mb < m->nbody; ++mb) {
    const Matrix3d Ri = Mat(d->ximat + 9 * mb);
    const Vector3d I = Vec(m->body_inertia + 3 * mb);
    const Vector3d& w = omega[static_cast<size_t>(mb)];
    angular += Ri * I.asDiagonal() * Ri.transpose() * w;
    angular +=
        m->body_mass[mb] *
        (Vec(d->xipos + 3 * mb) - com).cross(com_velocity[static_cast<size_t>(mb)] - com_dot);
  }
  diff.com = (sdk::CenterOfMass(model, kin) - com).norm();
  diff.linear = (sdk::LinearMomentum(model, kin, vel) - momentum).norm();
  diff.angular = (sdk::AngularMomentum(model, kin, vel) - angular).norm();
  return diff;
}

// Imports `path`, checks the layout against MuJoCo's, and compares kinematics and momenta at
// qpos0 and at `samples` random states.
Differences ImportAndCompare(const std::string& path, int samples,
                             sdk::CharacterModel* keep = nullptr) {
  ModelPtr m = LoadMujoco(path);
  if (!m) return {};
  sdk::CharacterModel model;
  const sdk::Status status = ImportMjcf(path, model);
  EXPECT_TRUE(status.ok()) << status.message();
  if (!status.ok()) return {};
  EXPECT_EQ(model.nq, m->nq) << path;
  EXPECT_EQ(model.nv, m->nv) << path;
  double mass = 0.0;
  for (int mb = 1; mb < m->nbody; ++mb) mass += m->body_mass[mb];
  EXPECT_NEAR(model.TotalMass(), mass, 1e-12) << path;

  std::mt19937 rng(20240611);
  std::normal_distribution<double> normal;
  Differences worst;
  std::vector<double> zero(static_cast<size_t>(m->nv), 0.0);
  worst.Max(Compare(m.get(), model, m->qpos0, zero.data()));
  for (int i = 0; i < samples; ++i) {
    const std::vector<double> q = RandomQpos(m.get(), rng);
    std::vector<double> v(static_cast<size_t>(m->nv));
    for (double& x : v) x = normal(rng);
    worst.Max(Compare(m.get(), model, q.data(), v.data()));
  }
  if (keep) *keep = std::move(model);
  return worst;
}

void ExpectAgreement(const Differences& d, const std::string& what) {
  EXPECT_LE(d.position, 1e-12) << what;
  EXPECT_LE(d.rotation, 1e-12) << what;
  EXPECT_LE(d.shape, 1e-12) << what;
  EXPECT_LE(d.com, 1e-12) << what;
  EXPECT_LE(d.omega, 1e-10) << what;
  EXPECT_LE(d.com_velocity, 1e-10) << what;
  EXPECT_LE(d.linear, 1e-10) << what;
  EXPECT_LE(d.angular, 1e-10) << what;
  std::printf(
      "[ measured ] %s: position %.2e rotation %.2e shape %.2e com %.2e omega %.2e "
      "com velocity %.2e linear %.2e angular %.2e\n",
      what.c_str(), d.position, d.rotation, d.shape, d.com, d.omega, d.com_velocity, d.linear,
      d.angular);
}

const sdk::Body& BodyCalled(const sdk::CharacterModel& model, const std::string& name) {
  const int b = model.FindBody(name);
  EXPECT_GE(b, 0) << name;
  static const sdk::Body kNone;
  return b < 0 ? kNone : model.bodies[static_cast<size_t>(b)];
}

// ---- the sample humanoids ----

TEST(MjcfImportTest, HumanoidMapsCoordinateForCoordinate) {
  sdk::CharacterModel model;
  const sdk::Status status = ImportMjcf(SampleFile("humanoid/humanoid.xml"), model);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(model.name, "Humanoid");
  EXPECT_EQ(model.nq, 28);
  EXPECT_EQ(model.nv, 27);
  // 16 MuJoCo bodies plus one massless link for each body with two hinges (waist, feet, arms)
  EXPECT_EQ(model.bodies.size(), 21u);
  EXPECT_EQ(BodyCalled(model, "torso").joint.type, sdk::JointType::kFree);
  EXPECT_EQ(BodyCalled(model, "head").joint.type, sdk::JointType::kFixed);
  const sdk::Body& link = BodyCalled(model, "lower_waist/abdomen_z");
  EXPECT_EQ(link.joint.type, sdk::JointType::kRevolute);
  EXPECT_EQ(link.mass, 0.0);
  const sdk::Body& waist = BodyCalled(model, "lower_waist");
  EXPECT_EQ(waist.parent, model.FindBody("lower_waist/abdomen_z"));
  EXPECT_EQ(waist.joint.name, "abdomen_y");
  EXPECT_GT(waist.mass, 0.0);
  // three hinges on one anchor: one euler3 joint named after their common stem
  const sdk::Body& thigh = BodyCalled(model, "right_thigh");
  ASSERT_EQ(thigh.joint.type, sdk::JointType::kEuler3);
  EXPECT_EQ(thigh.joint.name, "right_hip");
  EXPECT_TRUE(thigh.joint.axes[1].isApprox(Vector3d::UnitZ()));
  ASSERT_EQ(thigh.joint.lower.size(), 3u);
  EXPECT_NEAR(thigh.joint.lower[2], -110.0 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(thigh.joint.upper[0], 5.0 * M_PI / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(thigh.joint.damping, 5.0);
  EXPECT_DOUBLE_EQ(thigh.joint.armature, 0.01);
  const sdk::Body& knee = BodyCalled(model, "right_shin");
  EXPECT_EQ(knee.joint.type, sdk::JointType::kRevolute);
  EXPECT_DOUBLE_EQ(knee.joint.damping, 0.2);
  // the coordinates are named as MuJoCo's qpos, in its order
  const std::vector<std::string> names = model.CoordinateNames();
  ASSERT_EQ(names.size(), 28u);
  EXPECT_EQ(names[0], "root:x");
  EXPECT_EQ(names[7], "abdomen_z");
  EXPECT_EQ(names[8], "abdomen_y");
  EXPECT_EQ(names[9], "abdomen_x");
  EXPECT_EQ(names[10], "right_hip:0");
  EXPECT_EQ(names[13], "right_knee");
  // capsules touch with both ends, spheres with their centre; the floor is not the character's
  EXPECT_FALSE(model.contacts.empty());
  for (const sdk::ContactPoint& c : model.contacts) EXPECT_GT(c.radius, 0.0);
}

TEST(MjcfImportTest, HumanoidMatchesMujocoKinematicsAndMomenta) {
  ExpectAgreement(ImportAndCompare(SampleFile("humanoid/humanoid.xml"), 50), "humanoid.xml");
}

TEST(MjcfImportTest, Humanoid100MatchesMujoco) {
  // the humanoid and 100 free objects (capsules, ellipsoids, boxes, cylinders, spheres)
  sdk::CharacterModel model;
  ExpectAgreement(ImportAndCompare(SampleFile("humanoid100/humanoid100.xml"), 5, &model),
                  "humanoid100.xml");
  EXPECT_EQ(model.nq, 728);
}

TEST(MjcfImportTest, TwentyTwoHumanoidsMatchMujoco) {
  sdk::CharacterModel model;
  ExpectAgreement(ImportAndCompare(SampleFile("humanoid/22_humanoids.xml"), 3, &model),
                  "22_humanoids.xml");
  EXPECT_EQ(model.nq, 616);
  EXPECT_EQ(model.nv, 594);
}

// ---- small files, one case each ----

class MjcfEdgeCaseTest : public testing::TestWithParam<const char*> {};

TEST_P(MjcfEdgeCaseTest, MatchesMujoco) {
  ExpectAgreement(ImportAndCompare(DataFile(GetParam()), 50), GetParam());
}

INSTANTIATE_TEST_SUITE_P(MjcfImportTest, MjcfEdgeCaseTest,
                         testing::Values("two_hinges.xml", "joint_pos.xml", "slide_hinge.xml",
                                         "rotated_inertia.xml", "ball.xml", "shapes.xml",
                                         "hinge_ball_slide.xml"),
                         [](const testing::TestParamInfo<const char*>& info) {
                           std::string n = info.param;
                           n = n.substr(0, n.find('.'));
                           n.erase(std::remove(n.begin(), n.end(), '_'), n.end());
                           return n;
                         });

TEST(MjcfImportTest, TwoHingesBecomeAMasslessLinkAndTheBody) {
  sdk::CharacterModel model;
  const sdk::Status status = ImportMjcf(DataFile("two_hinges.xml"), model);
  ASSERT_TRUE(status.ok()) << status.message();
  ASSERT_EQ(model.bodies.size(), 4u);
  const sdk::Body& link = BodyCalled(model, "arm/shoulder_a");
  const sdk::Body& arm = BodyCalled(model, "arm");
  EXPECT_EQ(link.parent, model.FindBody("base"));
  EXPECT_EQ(arm.parent, model.FindBody("arm/shoulder_a"));
  EXPECT_EQ(link.mass, 0.0);
  EXPECT_TRUE(link.inertia.isZero());
  EXPECT_TRUE(link.shapes.empty());
  EXPECT_EQ(arm.shapes.size(), 1u);
  // both hinges share the anchor, so the second link sits on the first
  EXPECT_LE(arm.offset.norm(), 1e-15);
  EXPECT_TRUE(arm.joint.axis.isApprox(Vector3d(1, 1, 0).normalized()));
  ASSERT_EQ(link.joint.lower.size(), 1u);
  EXPECT_NEAR(link.joint.upper[0], 60.0 * M_PI / 180.0, 1e-12);
  EXPECT_TRUE(arm.joint.lower.empty());
  EXPECT_DOUBLE_EQ(link.joint.damping, 0.5);
  EXPECT_DOUBLE_EQ(link.joint.armature, 0.01);
  EXPECT_DOUBLE_EQ(arm.joint.damping, 0.7);
  // the hand's frame is the body origin; the arm's frame is at the shoulder anchor
  const sdk::Body& hand = BodyCalled(model, "hand");
  EXPECT_TRUE(hand.offset.isApprox(Vector3d(0.3 - 0.02, 0, 0.05), 1e-12));
}

TEST(MjcfImportTest, ThreeHingesOnOneAnchorBecomeEuler3) {
  sdk::CharacterModel model;
  const sdk::Status status = ImportMjcf(DataFile("ball.xml"), model);
  ASSERT_TRUE(status.ok()) << status.message();
  const sdk::Body& chest = BodyCalled(model, "chest");
  ASSERT_EQ(chest.joint.type, sdk::JointType::kEuler3);
  EXPECT_EQ(chest.joint.name, "spine");
  EXPECT_TRUE(chest.joint.axes[2].isApprox(Vector3d(0, 0.3, 1).normalized()));
  ASSERT_EQ(chest.joint.lower.size(), 3u);
  EXPECT_NEAR(chest.joint.lower[1], -20.0 * M_PI / 180.0, 1e-12);
  // spine_z has no limit: unbounded among its limited siblings
  EXPECT_EQ(chest.joint.lower[2], -std::numeric_limits<double>::infinity());
  EXPECT_EQ(chest.joint.upper[2], std::numeric_limits<double>::infinity());
  // the frame moves to the shared anchor; the box geom follows
  EXPECT_TRUE(chest.offset.isApprox(Vector3d(0, 0, 0.15), 1e-12));
  ASSERT_EQ(chest.shapes.size(), 1u);
  EXPECT_TRUE(chest.shapes[0].from.isApprox(Vector3d(0, 0, 0.05), 1e-12));
  // a quarter turn about z swaps the box's x and y extents exactly
  EXPECT_TRUE(chest.shapes[0].half_extents.isApprox(Vector3d(0.1, 0.15, 0.12), 1e-12));
}

TEST(MjcfImportTest, BallAndFreeLimitsAreDropped) {
  sdk::CharacterModel model;
  const sdk::Status status = ImportMjcf(DataFile("ball.xml"), model);
  ASSERT_TRUE(status.ok()) << status.message();
  const sdk::Body& thigh = BodyCalled(model, "thigh");
  EXPECT_EQ(thigh.joint.type, sdk::JointType::kBall);
  EXPECT_TRUE(thigh.joint.lower.empty());
  EXPECT_DOUBLE_EQ(thigh.joint.damping, 2.0);
  EXPECT_EQ(BodyCalled(model, "pelvis").joint.type, sdk::JointType::kFree);
  EXPECT_TRUE(BodyCalled(model, "pelvis").offset.isApprox(Vector3d(0, 0, 1)));
}

TEST(MjcfImportTest, RotatedInertialFramesAreRotatedIntoTheBodyFrame) {
  ModelPtr m = LoadMujoco(DataFile("rotated_inertia.xml"));
  ASSERT_NE(m, nullptr);
  sdk::CharacterModel model;
  const sdk::Status status = ImportMjcf(DataFile("rotated_inertia.xml"), model);
  ASSERT_TRUE(status.ok()) << status.message();
  const sdk::Body& link = BodyCalled(model, "link");
  // fullinertia is given in the body frame: it comes back as given
  Matrix3d full;
  full << 0.02, 0.003, -0.002, 0.003, 0.03, 0.001, -0.002, 0.001, 0.04;
  // MuJoCo diagonalises fullinertia iteratively (mju_eig3), to about 1e-9 relative; the momentum
  // comparison above checks our rotation of its result exactly
  EXPECT_LE((link.inertia - full).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_TRUE(link.com.isApprox(Vector3d(0.1 - 0.03, 0.05 - 0.02, 0.01), 1e-12));
  const sdk::Body& root = BodyCalled(model, "root");
  EXPECT_TRUE(root.com.isApprox(Vector3d(0.05, -0.02, 0.1), 1e-12));
  const Matrix3d Ri = Eigen::Quaterniond(0.8, 0.3, -0.2, 0.4).normalized().toRotationMatrix();
  const Matrix3d expected = Ri * Vector3d(0.3, 0.2, 0.15).asDiagonal() * Ri.transpose();
  EXPECT_LE((root.inertia - expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(MjcfImportTest, GeomsBecomeShapesAndContactPoints) {
  sdk::CharacterModel model;
  const sdk::Status status = ImportMjcf(DataFile("shapes.xml"), model);
  ASSERT_TRUE(status.ok()) << status.message();
  ASSERT_EQ(model.bodies.size(), 2u);  // the floor belongs to the world
  const sdk::Body& post = BodyCalled(model, "post");
  EXPECT_EQ(post.parent, -1);
  EXPECT_EQ(post.joint.type, sdk::JointType::kFixed);
  const sdk::Body& thing = BodyCalled(model, "thing");
  ASSERT_EQ(thing.shapes.size(), 7u);
  using Kind = sdk::BodyShape::Kind;
  EXPECT_EQ(thing.shapes[0].kind, Kind::kSphere);
  EXPECT_EQ(thing.shapes[1].kind, Kind::kCapsule);
  // euler="90 0 0" turns the capsule's z onto -y
  EXPECT_TRUE(thing.shapes[1].from.isApprox(Vector3d(0, 0.3, 0), 1e-12));
  EXPECT_TRUE(thing.shapes[1].to.isApprox(Vector3d(0, -0.1, 0), 1e-12));
  EXPECT_EQ(thing.shapes[2].kind, Kind::kBox);
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  EXPECT_TRUE(thing.shapes[2].half_extents.isApprox(
      Vector3d(0.1 * c + 0.2 * s, 0.1 * s + 0.2 * c, 0.3), 1e-12));
  EXPECT_EQ(thing.shapes[3].kind, Kind::kCapsule);  // cylinder: same radius and length
  EXPECT_DOUBLE_EQ(thing.shapes[3].radius, 0.05);
  EXPECT_NEAR((thing.shapes[3].to - thing.shapes[3].from).norm(), 0.2, 1e-12);
  EXPECT_EQ(thing.shapes[4].kind, Kind::kCapsule);  // ellipsoid: along its longest axis (y)
  EXPECT_DOUBLE_EQ(thing.shapes[4].radius, 0.08);
  EXPECT_NEAR(std::abs((thing.shapes[4].to - thing.shapes[4].from).y()), 2 * 0.12, 1e-12);
  EXPECT_EQ(thing.shapes[5].kind, Kind::kSphere);  // mesh: its bounding sphere
  EXPECT_GT(thing.shapes[5].radius, 0.0);
  // contacts: post box 8; thing sphere 1, capsule 2, box 8, cylinder 2, ellipsoid 2, mesh 1; the
  // sphere with contype = conaffinity = 0 has none
  const int post_index = model.FindBody("post"), thing_index = model.FindBody("thing");
  int post_points = 0, thing_points = 0;
  for (const sdk::ContactPoint& p : model.contacts) {
    post_points += p.body == post_index;
    thing_points += p.body == thing_index;
  }
  EXPECT_EQ(post_points, 8);
  EXPECT_EQ(thing_points, 16);
  // a rotated box keeps its true corners
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 6, Vector3d::UnitZ()).toRotationMatrix();
  const Vector3d corner = Vector3d(0, 0, 0.2) + R * Vector3d(0.1, 0.2, 0.3);
  EXPECT_TRUE(
      std::any_of(model.contacts.begin(), model.contacts.end(), [&](const sdk::ContactPoint& p) {
        return p.body == thing_index && (p.position - corner).norm() < 1e-12 && p.radius == 0.0;
      }));
}

// ---- bad input ----

TEST(MjcfImportTest, SyntaxErrorNamesTheFileAndMujocosMessage) {
  const std::string path = DataFile("syntax_error.xml");
  sdk::CharacterModel model;
  const sdk::Status status = ImportMjcf(path, model);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("cannot import MJCF '" + path + "'"), std::string::npos)
      << status.message();
  EXPECT_NE(status.message().find("MuJoCo says: XML parse error"), std::string::npos)
      << status.message();
  EXPECT_NE(status.message().find("XML_ERROR_MISMATCHED_ELEMENT"), std::string::npos)
      << status.message();
}

TEST(MjcfImportTest, UnknownAttributeNamesTheFileAndMujocosMessage) {
  const std::string path = DataFile("unknown_attribute.xml");
  sdk::CharacterModel model;
  const sdk::Status status = ImportMjcf(path, model);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find(path), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("unrecognized attribute: 'stifness'"), std::string::npos)
      << status.message();
}

TEST(MjcfImportTest, MissingFileNamesThePath) {
  const std::string path = DataFile("no_such_file.xml");
  sdk::CharacterModel model;
  const sdk::Status status = ImportMjcf(path, model);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("cannot import MJCF '" + path + "'"), std::string::npos)
      << status.message();
  EXPECT_NE(status.message().find("does not exist"), std::string::npos) << status.message();
}

TEST(MjcfImportTest, MasslessMovingLeafIsRejectedByMujoco) {
  const std::string path = DataFile("massless_leaf.xml");
  sdk::CharacterModel model;
  const sdk::Status status = ImportMjcf(path, model);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find(path), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("mass and inertia of moving bodies must be larger than mjMINVAL"),
            std::string::npos)
      << status.message();
  EXPECT_NE(status.message().find("Object name = tip"), std::string::npos) << status.message();
}

TEST(MjcfImportTest, MasslessWeldedLeafIsAcceptedAsAMarker) {
  // MuJoCo accepts a welded body without mass (a marker holding a site); so do we: it has no
  // inertia to accelerate, and the bodies around it keep MuJoCo's kinematics
  const std::string path = DataFile("massless_fixed_leaf.xml");
  ModelPtr m = LoadMujoco(path);
  ASSERT_NE(m, nullptr);
  sdk::CharacterModel model;
  const sdk::Status status = ImportMjcf(path, model);
  ASSERT_TRUE(status.ok()) << status.message();
  const int marker = model.FindBody("marker");
  ASSERT_GE(marker, 0);
  EXPECT_EQ(model.bodies[static_cast<size_t>(marker)].mass, 0.0);
  EXPECT_EQ(model.nv, m->nv);
}

}  // namespace
}  // namespace choreo::core

#endif  // CHOREO_HAVE_MUJOCO
