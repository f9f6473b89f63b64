// sdk::Motion: reading the CMU capture, forward kinematics checked by an independent composition
// of the file's channels, BVH → Motion → BVH, slicing, concatenation, resampling, blending,
// velocities, momenta and annotation files.
#include "choreo/sdk/motion.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "choreo/sdk/bvh.h"
#include "choreo/sdk/kinematics.h"

namespace choreo::sdk {
namespace {

using ::testing::HasSubstr;

constexpr double kCmuScale = 0.056444;  // metres per unit of the CMU database (its FAQ)
constexpr double kPi = 3.14159265358979323846;

std::string CmuPath() { return std::string(CHOREO_DATA_DIR) + "/mocap/cmu_131_02.bvh"; }

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("choreo_motion_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

Motion ReadCmu(bool quaternions = true) {
  MotionReadOptions options;
  options.scale = kCmuScale;
  options.quaternions = quaternions;
  Result<Motion> m = ReadMotion(CmuPath(), options);
  EXPECT_TRUE(m.ok()) << m.status().message();
  return m.ok() ? m.value() : Motion{};
}

// A joint's world transform composed straight from the file: T = T_parent · Trans(offset) ·
// R(channels in file order), the root translated by its position channels, then the Y-up file
// turned into the Z-up world by Rx(+90°) and scaled. Nothing of the SDK's kinematics is used.
Eigen::Vector3d FileJointPosition(const BvhFile& file, size_t frame, const std::string& name,
                                  double scale) {
  const size_t nc = file.channel_count();
  std::vector<Eigen::Affine3d> world(file.joints.size());
  size_t col = 0;
  for (size_t j = 0; j < file.joints.size(); ++j) {
    const BvhJoint& bj = file.joints[j];
    Eigen::Affine3d local = Eigen::Affine3d::Identity();
    local.translate(bj.offset);
    for (BvhChannel c : bj.channels) {
      const double v = file.values[frame * nc + col++];
      switch (c) {
        case BvhChannel::kXposition:
          local.translate(Eigen::Vector3d(v, 0, 0));
          break;
        case BvhChannel::kYposition:
          local.translate(Eigen::Vector3d(0, v, 0));
          break;
        case BvhChannel::kZposition:
          local.translate(Eigen::Vector3d(0, 0, v));
          break;
        case BvhChannel::kXrotation:
          local.rotate(Eigen::AngleAxisd(v * kPi / 180, Eigen::Vector3d::UnitX()));
          break;
        case BvhChannel::kYrotation:
          local.rotate(Eigen::AngleAxisd(v * kPi / 180, Eigen::Vector3d::UnitY()));
          break;
        case BvhChannel::kZrotation:
          local.rotate(Eigen::AngleAxisd(v * kPi / 180, Eigen::Vector3d::UnitZ()));
          break;
      }
    }
    world[j] = bj.parent < 0 ? local : world[static_cast<size_t>(bj.parent)] * local;
    if (bj.name == name) {
      const Eigen::Vector3d p = world[j].translation() * scale;
      return Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()) * p;
    }
  }
  ADD_FAILURE() << "no joint " << name;
  return Eigen::Vector3d::Zero();
}

TEST(Motion, ReadsTheCmuCaptureAsQuaternionJoints) {
  const Motion m = ReadCmu();
  ASSERT_TRUE(m.model);
  EXPECT_TRUE(m.Check().ok()) << m.Check().message();
  EXPECT_EQ(m.frame_count(), 1247u);
  EXPECT_NEAR(m.fps, 120.0, 1e-2);  // "Frame Time: .0083333"
  EXPECT_EQ(m.model->name, "cmu_131_02");
  EXPECT_EQ(m.model->bodies[0].joint.type, JointType::kFree);
  EXPECT_EQ(m.model->bodies[1].joint.type, JointType::kBall);
  EXPECT_EQ(m.model->nv, 6 + 3 * (static_cast<int>(m.model->bodies.size()) - 1));
}

TEST(Motion, ForwardKinematicsOfTheCmuCaptureMatchesTheFileComposedByHand) {
  Result<BvhFile> file = ReadBvh(CmuPath());
  ASSERT_TRUE(file.ok());
  for (bool quaternions : {true, false}) {
    const Motion m = ReadCmu(quaternions);
    const std::vector<std::string> joints = {"LeftKnee", "RightAnkle", "Head", "lhand", "RightToe"};
    std::vector<int> bodies;
    for (const std::string& j : joints) bodies.push_back(m.model->FindBody(j));
    for (int b : bodies) ASSERT_GE(b, 0);
    const std::vector<Eigen::Vector3d> p = BodyPositions(m, bodies);
    double worst = 0.0;
    for (size_t f : {size_t{0}, size_t{311}, size_t{700}, size_t{1246}}) {
      for (size_t k = 0; k < joints.size(); ++k) {
        const Eigen::Vector3d expected = FileJointPosition(file.value(), f, joints[k], kCmuScale);
        worst = std::max(worst, (p[f * joints.size() + k] - expected).norm());
      }
    }
    EXPECT_LT(worst, 1e-12) << (quaternions ? "quaternion" : "euler") << " joints";
  }
  // and the skeleton stands upright in the Z-up world: the head is over a metre above the toes
  const Motion m = ReadCmu();
  const std::vector<Eigen::Vector3d> p =
      BodyPositions(m, {m.model->FindBody("Head"), m.model->FindBody("LeftToe")});
  EXPECT_GT(p[0].z() - p[1].z(), 1.0);
  EXPECT_LT((p[0] - p[1]).head<2>().norm(), 0.5);
}

TEST(Motion, BvhToMotionToBvhKeepsEveryChannel) {
  Result<BvhFile> original = ReadBvh(CmuPath());
  ASSERT_TRUE(original.ok());
  const Motion m = ReadCmu();
  const std::string path = TempPath("roundtrip.bvh");
  ASSERT_TRUE(WriteMotion(m, path, kCmuScale).ok());
  Result<BvhFile> back = ReadBvh(path);
  ASSERT_TRUE(back.ok()) << back.status().message();
  std::remove(path.c_str());
  const BvhFile& a = original.value();
  const BvhFile& b = back.value();
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (size_t j = 0; j < a.joints.size(); ++j) {
    EXPECT_EQ(a.joints[j].end_site, b.joints[j].end_site) << a.joints[j].name;
    if (!a.joints[j].end_site) {
      EXPECT_EQ(a.joints[j].name, b.joints[j].name);
      EXPECT_EQ(a.joints[j].channels, b.joints[j].channels) << a.joints[j].name;
    }
    EXPECT_LT((a.joints[j].offset - b.joints[j].offset).norm(), 1e-12) << a.joints[j].name;
  }
  ASSERT_EQ(a.values.size(), b.values.size());
  EXPECT_DOUBLE_EQ(a.frame_time, b.frame_time);
  // Through quaternions every rotation comes back, but not always as the same Euler angles: the
  // capture itself jumps between the two Euler branches near gimbal lock (LeftToe, frames
  // 198–201: (−99.7°, −77.3°, −112.8°) where the continuous solution is (80.3°, 257.3°, 67.2°)).
  // So the quaternion reading is checked by the poses the written file gives.
  BvhImportOptions import;
  import.scale = kCmuScale;
  Result<Motion> ma = BvhToCharacter(a, import), mb = BvhToCharacter(b, import);
  ASSERT_TRUE(ma.ok() && mb.ok());
  const std::vector<Eigen::Vector3d> pa = BodyPositions(ma.value()), pb = BodyPositions(mb.value());
  const std::vector<Eigen::Quaterniond> ra = BodyOrientations(ma.value()),
                                        rb = BodyOrientations(mb.value());
  double worst = 0.0, worst_angle = 0.0;
  for (size_t i = 0; i < pa.size(); ++i) {
    worst = std::max(worst, (pa[i] - pb[i]).norm());
    worst_angle = std::max(worst_angle, ra[i].angularDistance(rb[i]));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(worst_angle, 1e-9);
  // the Euler reading keeps the channels themselves (degrees → radians → degrees: rounding only)
  const Motion e = ReadCmu(false);
  ASSERT_TRUE(WriteMotion(e, path, kCmuScale).ok());
  Result<BvhFile> exact = ReadBvh(path);
  std::remove(path.c_str());
  ASSERT_TRUE(exact.ok());
  ASSERT_EQ(exact.value().values.size(), a.values.size());
  double worst_value = 0.0;
  for (size_t i = 0; i < a.values.size(); ++i)
    worst_value = std::max(worst_value, std::abs(exact.value().values[i] - a.values[i]));
  EXPECT_LT(worst_value, 1e-11);
}

TEST(Motion, SlicesConcatenateBackToTheWhole) {
  Motion m = ReadCmu();
  m.annotations = {{"LeftToe", "plant", 100, 300, "test"}, {"", "mark", 5, 5, ""}};
  const size_t n = m.frame_count();
  Result<Motion> head = Slice(m, 0, 200), tail = Slice(m, 200, n - 200);
  ASSERT_TRUE(head.ok() && tail.ok());
  EXPECT_EQ(head->annotations.size(), 2u);
  ASSERT_EQ(tail->annotations.size(), 1u);
  EXPECT_EQ(tail->annotations[0].first, 0);
  EXPECT_EQ(tail->annotations[0].last, 100);
  Result<Motion> whole = Concatenate(head.value(), tail.value());
  ASSERT_TRUE(whole.ok());
  EXPECT_EQ(whole->q, m.q);
  Result<Motion> past = Slice(m, n - 10, 11);
  ASSERT_FALSE(past.ok());
  EXPECT_THAT(past.status().message(), HasSubstr("lie outside its 1247 frames"));
  // motions of different characters do not concatenate
  Motion arm(std::make_shared<const CharacterModel>(BuiltinCharacter("rig_arm2").value()), m.fps,
             3);
  Result<Motion> mixed = Concatenate(m, arm);
  ASSERT_FALSE(mixed.ok());
  EXPECT_THAT(mixed.status().message(), HasSubstr("are not motions of the same character"));
}

TEST(Motion, ResamplingUpAndBackDownReturnsTheFrames) {
  Result<Motion> slice = Slice(ReadCmu(), 0, 241);
  ASSERT_TRUE(slice.ok());
  Result<Motion> m30 = Resample(slice.value(), 30.0);
  ASSERT_TRUE(m30.ok());
  Result<Motion> m120 = Resample(m30.value(), 120.0);
  ASSERT_TRUE(m120.ok());
  Result<Motion> back = Resample(m120.value(), 30.0);
  ASSERT_TRUE(back.ok());
  ASSERT_EQ(back->frame_count(), m30->frame_count());
  EXPECT_EQ(m120->frame_count(), 4 * (m30->frame_count() - 1) + 1);
  double worst = 0.0;
  for (size_t i = 0; i < back->q.size(); ++i)
    worst = std::max(worst, std::abs(back->q[i] - m30->q[i]));
  EXPECT_LT(worst, 1e-12);
}

TEST(Motion, ResamplingSlerpsBallJoints) {
  // two frames of one ball joint 90° apart about z: the midpoint is the 45° rotation, unit length
  CharacterModel model;
  model.name = "ball";
  Body b;
  b.name = "b";
  b.joint.name = "b";
  b.joint.type = JointType::kBall;
  b.mass = 1.0;
  b.inertia = Eigen::Matrix3d::Identity() * 0.01;
  model.bodies.push_back(b);
  ASSERT_TRUE(model.Validate().ok());
  Motion m(std::make_shared<const CharacterModel>(model), 1.0, 2);
  const Eigen::Quaterniond q1(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
  m.frame(1)[0] = q1.w();
  m.frame(1)[1] = q1.x();
  m.frame(1)[2] = q1.y();
  m.frame(1)[3] = q1.z();
  Result<Motion> r = Resample(m, 4.0);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->frame_count(), 5u);
  for (size_t k = 0; k < 5; ++k) {
    const Eigen::Quaterniond e(
        Eigen::AngleAxisd(kPi / 2 * static_cast<double>(k) / 4.0, Eigen::Vector3d::UnitZ()));
    const double* q = r->frame(k);
    EXPECT_NEAR(q[0], e.w(), 1e-14);
    EXPECT_NEAR(q[3], e.z(), 1e-14);
  }
}

TEST(Motion, BlendingAMotionIntoItselfChangesNothing) {
  Result<Motion> a = Slice(ReadCmu(), 0, 100);
  ASSERT_TRUE(a.ok());
  Result<Motion> b = Slice(ReadCmu(), 80, 100);
  ASSERT_TRUE(b.ok());
  // a's last 20 frames are b's first 20: the blend of equal poses is the pose
  Result<Motion> blend = Blend(a.value(), b.value(), 20);
  ASSERT_TRUE(blend.ok());
  Result<Motion> expected = Slice(ReadCmu(), 0, 180);
  ASSERT_EQ(blend->q.size(), expected->q.size());
  double worst = 0.0;
  for (size_t i = 0; i < blend->q.size(); ++i)
    worst = std::max(worst, std::abs(blend->q[i] - expected->q[i]));
  EXPECT_LT(worst, 1e-12);
  Result<Motion> too_long = Blend(a.value(), b.value(), 101);
  ASSERT_FALSE(too_long.ok());
  EXPECT_THAT(too_long.status().message(), HasSubstr("window 101 frames is longer than"));
}

TEST(Motion, VelocitiesAndMomentaOfARigidGlide) {
  // the human glides at u = (0.5, −0.2, 0.1) m/s without turning: v is u on the root, zero
  // elsewhere; P = M u; L about the centre of mass = 0
  auto human = std::make_shared<const CharacterModel>(BuiltinCharacter("human").value());
  Motion m(human, 50.0, 6);
  const Eigen::Vector3d u(0.5, -0.2, 0.1);
  for (size_t f = 0; f < 6; ++f) {
    for (int k = 0; k < 3; ++k) m.frame(f)[k] += u[k] * static_cast<double>(f) / 50.0;
  }
  const std::vector<double> v = Velocities(m);
  const size_t nv = static_cast<size_t>(human->nv);
  for (size_t f = 0; f < 6; ++f) {
    for (size_t k = 0; k < nv; ++k) EXPECT_NEAR(v[f * nv + k], k < 3 ? u[k] : 0.0, 1e-12);
  }
  Result<MomentumTrajectory> p = MomentumOf(m);
  ASSERT_TRUE(p.ok());
  for (size_t f = 0; f < 6; ++f) {
    EXPECT_LT((p->linear[f] - human->TotalMass() * u).norm(), 1e-11);
    EXPECT_LT(p->angular[f].norm(), 1e-11);
  }
  Result<std::vector<Eigen::Vector3d>> com = CenterOfMassTrajectory(m);
  ASSERT_TRUE(com.ok());
  EXPECT_LT(((com.value()[5] - com.value()[0]) - u * 0.1).norm(), 1e-12);
}

TEST(Motion, AnnotationFilesRoundTripAndReportMistakes) {
  Motion m = ReadCmu();
  m.annotations = {{"LeftToe", "plant", 10, 40, "detected"}, {"", "mark", 7, 9, "a \"quote\""}};
  const std::string path = TempPath("notes.bvh");
  ASSERT_TRUE(WriteMotion(m, path, kCmuScale).ok());
  EXPECT_EQ(AnnotationPath(path), path.substr(0, path.size() - 4) + ".annotations.json");
  MotionReadOptions options;
  options.scale = kCmuScale;
  Result<Motion> back = ReadMotion(path, options);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->annotations, m.annotations);
  // a hand edit that breaks an entry is reported with the file, the entry and the field
  const std::string side = AnnotationPath(path);
  std::ofstream(side)
      << "{\"version\": 1, \"annotations\": [\n"
         "  {\"effector\": \"LeftToe\", \"kind\": \"plant\", \"first\": 3, "
         "\"last\": 40},\n  {\"effector\": \"x\", \"kind\": \"plant\", \"first\": 9}\n]}\n";
  Result<std::vector<MotionAnnotation>> bad = ReadAnnotations(side);
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.status().message(), HasSubstr("entry 1: the field \"last\" is missing"));
  EXPECT_THAT(bad.status().message(), HasSubstr(side));
  std::ofstream(side)
      << "{\"annotations\": [{\"kind\": \"plant\", \"first\": 3, \"last\": 99999}]}";
  Result<Motion> outside = ReadMotion(path, options);
  ASSERT_FALSE(outside.ok());
  EXPECT_THAT(outside.status().message(),
              HasSubstr("covers frames 3–99999; it must lie within 0–1246"));
  std::remove(path.c_str());
  std::remove(side.c_str());
}

TEST(Motion, CheckNamesTheFrameAndCoordinate) {
  Motion m = ReadCmu();
  m.frame(12)[4] = std::nan("");
  const Status s = m.Check();
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("frame 12, coordinate 'Hips:qx' is nan"));
  EXPECT_THAT(s.message(), HasSubstr("cmu_131_02.bvh"));
}

}  // namespace
}  // namespace choreo::sdk
