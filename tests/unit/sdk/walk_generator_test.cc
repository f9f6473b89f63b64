// The walk generator against digest 003 §8: the skeleton, the asserts (reach, footprints by FK),
// the pelvis numbers, each variant's geometry, the cyclic clip, the BVH round trip and bad options.
#include "choreo/sdk/walk_generator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "choreo/sdk/kinematics.h"

namespace choreo::sdk {
namespace {

using ::testing::HasSubstr;
using Vec3 = Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

Walk Generate(WalkVariant v, WalkOptions o = {}) {
  Result<Walk> w = GenerateWalk(v, o);
  EXPECT_TRUE(w.ok()) << WalkVariantName(v) << ": " << w.status().message();
  return w.ok() ? std::move(w.value()) : Walk{};
}

// world positions of a body-fixed point over every frame, by the SDK's forward kinematics
std::vector<Vec3> Track(const Motion& m, const std::string& body,
                        const Vec3& local = Vec3::Zero()) {
  const int b = m.model->FindBody(body);
  EXPECT_GE(b, 0) << body;
  std::vector<Vec3> out;
  Kinematics<double> kin;
  for (size_t f = 0; f < m.frame_count(); ++f) {
    ForwardKinematics(*m.model, m.frame(f), kin);
    out.push_back(PointPosition(kin, b, local));
  }
  return out;
}

std::vector<MotionAnnotation> Plants(const Motion& m, const std::string& effector) {
  std::vector<MotionAnnotation> out;
  for (const MotionAnnotation& a : m.annotations) {
    if (a.effector == effector) out.push_back(a);
  }
  return out;
}

TEST(WalkSkeleton, IsTheDigestsBipedAtItsNeutralPose) {
  const CharacterModel model = WalkSkeleton();
  EXPECT_EQ(model.bodies.size(), 21u);  // the root and 20 joints
  for (const char* name : {"Hips", "Spine", "Chest", "Neck", "Head", "LeftUpLeg", "LeftLeg",
                           "LeftFoot", "LeftToeBase", "RightUpLeg", "RightToeBase", "LeftShoulder",
                           "LeftArm", "LeftForeArm", "LeftHand", "RightHand"}) {
    EXPECT_GE(model.FindBody(name), 0) << name;
  }
  EXPECT_EQ(model.bodies[0].joint.type, JointType::kFreeEuler);
  EXPECT_EQ(model.bodies[static_cast<size_t>(model.FindBody("LeftLeg"))].joint.type,
            JointType::kEuler3);
  Kinematics<double> kin;
  Eigen::VectorXd q0 = model.NeutralQ();
  q0[1] = 1.03;  // the root's file y: standing on the ground
  ForwardKinematics(model, q0.data(), kin);
  auto at = [&](const char* name) { return kin.body[static_cast<size_t>(model.FindBody(name))].p; };
  // standing with straight legs the hips are 0.90 + 0.06 + 0.07 = 1.03 m up; world z is file y
  const Vec3 hips(0.0, 0.0, 1.03);
  for (const auto& [name, file] : std::map<std::string, Vec3>{{"LeftUpLeg", {0.09, -0.06, 0.0}},
                                                              {"LeftFoot", {0.09, -0.96, 0.0}},
                                                              {"RightFoot", {-0.09, -0.96, 0.0}},
                                                              {"LeftToeBase", {0.09, -1.02, 0.13}},
                                                              {"Head", {0.0, 0.55, 0.0}},
                                                              {"LeftHand", {0.71, 0.42, 0.0}}}) {
    // file (x, y, z) → world (x, −z, y) (docs/conventions.md)
    const Vec3 world = hips + Vec3(file.x(), -file.z(), file.y());
    EXPECT_LT((at(name.c_str()) - world).norm(), 1e-12)
        << name << " at " << at(name.c_str()).transpose();
  }
  EXPECT_NEAR(at("LeftFoot").z(), 0.07, 1e-12);  // ankle height
  // the virtual heel is on the ground, the toe joint 0.01 m up, and the toes point world −Y
  EXPECT_NEAR(PointPosition(kin, model.FindBody("LeftFoot"), WalkHeelOffset()).z(), 0.0, 1e-12);
  EXPECT_NEAR(at("LeftToeBase").z(), 0.01, 1e-12);
  EXPECT_LT(at("LeftToeBase").y(), at("LeftFoot").y());
  EXPECT_GT(at("LeftFoot").x(), 0.0);  // +X is the walker's left
}

TEST(WalkSkeleton, IsWhatBvhToCharacterBuildsFromItsOwnBvhText) {
  Result<BvhFile> file = ParseBvh(WriteBvhText(WalkSkeletonBvh()), "walk.bvh");
  ASSERT_TRUE(file.ok()) << file.status().message();
  BvhImportOptions options;
  options.scale = 1.0;
  Result<Motion> read = BvhToCharacter(file.value(), options);
  ASSERT_TRUE(read.ok()) << read.status().message();
  const CharacterModel a = WalkSkeleton(), &b = *read->model;
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  EXPECT_EQ(a.CoordinateNames(), b.CoordinateNames());
  for (size_t i = 0; i < a.bodies.size(); ++i) {
    EXPECT_EQ(a.bodies[i].name, b.bodies[i].name);
    EXPECT_EQ(a.bodies[i].offset, b.bodies[i].offset) << a.bodies[i].name;
    EXPECT_EQ(a.bodies[i].mass, b.bodies[i].mass) << a.bodies[i].name;
  }
  EXPECT_EQ(a.contacts.size(), b.contacts.size());
}

// ---- every variant: the digest's asserts, checked again here by forward kinematics ----

class EveryVariant : public ::testing::TestWithParam<std::tuple<WalkVariant, double, bool>> {};

TEST_P(EveryVariant, ReachAndFootprintsHoldOnEveryFrame) {
  const auto [variant, fps, heel_rise] = GetParam();
  WalkOptions o;
  o.fps = fps;
  o.heel_rise = heel_rise;
  const Walk w = Generate(variant, o);
  const Motion& m = w.motion;
  ASSERT_TRUE(m.Check().ok()) << m.Check().message();
  EXPECT_LE(w.max_reach, 0.99 * 0.90);
  EXPECT_LE(w.max_footprint_error, 1e-9);
  // independently: the hip-to-ankle distance of every frame
  for (const char* side : {"Left", "Right"}) {
    const std::vector<Vec3> hip = Track(m, std::string(side) + "UpLeg");
    const std::vector<Vec3> ankle = Track(m, std::string(side) + "Foot");
    double reach = 0.0;
    for (size_t f = 0; f < hip.size(); ++f) reach = std::max(reach, (hip[f] - ankle[f]).norm());
    EXPECT_LE(reach, 0.891 + 1e-12) << side;
  }
  // every planted frame of every point sits exactly on its footprint, on the ground
  for (int side = 0; side < 2; ++side) {
    const std::string s = side == 0 ? "Left" : "Right", suffix = side == 0 ? "_l" : "_r";
    const std::vector<Vec3> heel = Track(m, s + "Foot", WalkHeelOffset());
    const std::vector<Vec3> toe = Track(m, s + "ToeBase");
    const std::vector<Vec3> tip = Track(m, s + "ToeBase", Vec3(0.0, 0.0, 0.06));
    struct Point {
      const char* name;
      const std::vector<Vec3>* track;
      double height;  // m above the ground while planted
      const char* plant;
    };
    for (const Point& point : {Point{"heel", &heel, 0.0, "heel"}, Point{"toe", &toe, 0.01, "toe"},
                               Point{"tip", &tip, 0.01, "toe"}}) {
      const std::string name = point.name;
      const std::vector<Vec3>* track = point.track;
      const double height = point.height;
      const std::string effector = point.plant + suffix;
      const std::vector<MotionAnnotation> plants = Plants(m, effector);
      EXPECT_GE(plants.size(), 2u) << effector;
      for (const MotionAnnotation& a : plants) {
        EXPECT_EQ(a.kind, "plant");
        EXPECT_EQ(a.note, "ground truth");
        for (int f = a.first; f <= a.last; ++f) {
          EXPECT_LT(
              ((*track)[static_cast<size_t>(f)] - (*track)[static_cast<size_t>(a.first)]).norm(),
              1e-9)
              << name << suffix << " frame " << f;
          EXPECT_NEAR((*track)[static_cast<size_t>(f)].z(), height, 1e-9) << name << " " << f;
        }
      }
    }
  }
  // the footprints the generator reports are where FK puts the feet
  const std::vector<Vec3> toe_l = Track(m, "LeftToeBase"), toe_r = Track(m, "RightToeBase");
  for (const Footprint& fp : w.footprints) {
    const auto& toe = fp.side == 0 ? toe_l : toe_r;
    EXPECT_LT((toe[static_cast<size_t>(fp.first)] - fp.toe).norm(), 1e-9);
    EXPECT_LE(fp.heel_last, fp.last);
    EXPECT_NEAR(fp.heel.z(), 0.0, 1e-12);
    EXPECT_NEAR(fp.toe.z(), 0.01, 1e-12);
  }
  // the pelvis: 0.93 ± 0.02 m
  for (const Vec3& p : Track(m, "Hips")) {
    EXPECT_GE(p.z(), 0.91 - 1e-9);
    EXPECT_LE(p.z(), 0.95 + 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Walks, EveryVariant,
                         ::testing::Combine(::testing::ValuesIn(WalkVariants()),
                                            ::testing::Values(30.0, 120.0), ::testing::Bool()),
                         [](const auto& info) {
                           return std::string(WalkVariantName(std::get<0>(info.param))) + "_" +
                                  std::to_string(static_cast<int>(std::get<1>(info.param))) + "Hz" +
                                  (std::get<2>(info.param) ? "_heel_rise" : "");
                         });

// ---- the pelvis and the gait of the forward walk (digest 003 §8.1, §8.3) ----

TEST(WalkGenerator, ForwardWalkHasTheDigestsPelvisAndFootprints) {
  const Walk w = Generate(WalkVariant::kForward);
  const Motion& m = w.motion;
  EXPECT_EQ(m.frame_count(), 180u);  // 6 s at 30 Hz
  EXPECT_EQ(m.fps, 30.0);
  const std::vector<Vec3> hips = Track(m, "Hips");
  double lo = 1e9, hi = -1e9, sum = 0.0, xlo = 1e9, xhi = -1e9;
  for (const Vec3& p : hips) {
    lo = std::min(lo, p.z());
    hi = std::max(hi, p.z());
    sum += p.z();
    xlo = std::min(xlo, p.x());
    xhi = std::max(xhi, p.x());
  }
  // 0.93 + 0.02 cos(2π·2 Hz·(t − t_midstance)): the mean over whole steps is 0.93
  EXPECT_NEAR(sum / static_cast<double>(hips.size()), 0.93, 1e-9);
  EXPECT_NEAR(hi, 0.95, 1e-9);
  EXPECT_NEAR(lo, 0.91, 1e-3);
  // highest at the left midstance (t = 0.3 s, frame 9) and the right's (t = 0.8 s, frame 24)
  EXPECT_NEAR(hips[9].z(), 0.95, 1e-12);
  EXPECT_NEAR(hips[24].z(), 0.95, 1e-12);
  // lateral sway ±0.03 m toward the stance foot (+X is left; the left is in stance at 0.3 s)
  EXPECT_NEAR(xhi, 0.03, 1e-3);
  EXPECT_NEAR(xlo, -0.03, 1e-3);
  EXPECT_NEAR(hips[9].x(), 0.03, 1e-9);
  // 1.2 m/s toward world −Y: one stride per second, the ripple averaging out over each step
  EXPECT_NEAR(hips[30].y() - hips[0].y(), -1.2, 1e-9);
  EXPECT_NEAR(hips[150].y() - hips[0].y(), -6.0, 1e-9);
  // footprints: 12 steps alternating, ±0.09 m from the centreline, 0.6 m apart, after the right
  // foot's stance that the clip opens in
  ASSERT_EQ(w.footprints.size(), 13u);
  EXPECT_EQ(w.footprints[0].side, 1);
  EXPECT_EQ(w.footprints[0].last, 3);
  for (size_t k = 0; k < w.footprints.size(); ++k) {
    const Footprint& f = w.footprints[k];
    const Vec3 ankle = f.toe - Vec3(0.0, -0.13, 0.0);  // the toe joint is 0.13 m ahead
    EXPECT_NEAR(ankle.x(), f.side == 0 ? 0.09 : -0.09, 1e-12);
    if (k > 0) {
      EXPECT_NE(f.side, w.footprints[k - 1].side);
      EXPECT_NEAR(f.toe.y() - w.footprints[k - 1].toe.y(), -0.6, 1e-12);
    }
    EXPECT_NEAR(f.yaw, 0.0, 1e-12);
  }
  // stance 0.6 s = 18 frames + 1, double support 0.1 s at each transition
  const std::vector<MotionAnnotation> left = Plants(m, "toe_l"), right = Plants(m, "toe_r");
  EXPECT_EQ(left[0].first, 0);
  EXPECT_EQ(left[0].last, 18);
  EXPECT_EQ(right[0].first, 0);  // the right foot's last 0.1 s of stance opens the clip
  EXPECT_EQ(right[0].last, 3);
  EXPECT_EQ(right[1].first, 15);
  EXPECT_EQ(right[1].last, 33);
  EXPECT_EQ(left[1].first, 30);
}

TEST(WalkGenerator, BackwardWalkFacesForwardAndTravelsBack) {
  const Walk w = Generate(WalkVariant::kBackward);
  const std::vector<Vec3> hips = Track(w.motion, "Hips");
  // step 0.45 m, cycle 1.1 s: 0.9 m per 1.1 s toward world +Y (file −Z)
  EXPECT_NEAR(hips[33].y() - hips[0].y(), 0.9, 1e-9);
  for (const Footprint& f : w.footprints) {
    EXPECT_NEAR(std::remainder(f.yaw, 2 * kPi), 0.0, 1e-12);  // still facing world −Y
  }
  const Footprint& a = w.footprints[2];
  const Footprint& b = w.footprints[3];
  EXPECT_NEAR(std::abs(b.toe.y() - a.toe.y()), 0.45, 1e-12);
}

TEST(WalkGenerator, SidestepAlternatesStanceWidthsOf020And055) {
  const Walk w = Generate(WalkVariant::kSidestep);
  const Motion& m = w.motion;
  const std::vector<Vec3> hips = Track(m, "Hips");
  // 0.35 m per 1.2 s cycle ≈ 0.29 m/s toward +X, facing world −Y
  EXPECT_NEAR(hips[36].x() - hips[0].x(), 0.35, 1e-9);
  EXPECT_NEAR(hips[36].y() - hips[0].y(), 0.0, 1e-9);
  const std::vector<Vec3> la = Track(m, "LeftFoot"), ra = Track(m, "RightFoot");
  // in every double support both ankles are planted: their distance is 0.20 or 0.55 m
  int narrow = 0, wide = 0;
  for (const MotionAnnotation& l : Plants(m, "toe_l")) {
    for (const MotionAnnotation& r : Plants(m, "toe_r")) {
      const int f = std::max(l.first, r.first);
      if (f > std::min(l.last, r.last)) continue;
      const double width =
          std::abs(la[static_cast<size_t>(f)].x() - ra[static_cast<size_t>(f)].x());
      if (std::abs(width - 0.20) < 1e-9) ++narrow;
      if (std::abs(width - 0.55) < 1e-9) ++wide;
      EXPECT_TRUE(std::abs(width - 0.20) < 1e-9 || std::abs(width - 0.55) < 1e-9) << width;
    }
  }
  EXPECT_GE(narrow, 5);
  EXPECT_GE(wide, 5);
  for (const Footprint& f : w.footprints) EXPECT_NEAR(f.yaw, 0.0, 1e-12);
}

TEST(WalkGenerator, StopAndGoStandsStillInDoubleSupportForOneSecond) {
  const Walk w = Generate(WalkVariant::kStopAndGo);
  const Motion& m = w.motion;
  EXPECT_EQ(m.frame_count(), 150u);
  const std::vector<Vec3> hips = Track(m, "Hips");
  // t = 2 s to 3 s: frames 60 to 90; the pelvis within ±2 mm of where it stands
  for (int f = 60; f <= 90; ++f) {
    EXPECT_LT((hips[static_cast<size_t>(f)] - hips[60]).norm(), 2e-3) << f;
  }
  // both feet planted over the whole stand
  for (const char* e : {"toe_l", "toe_r", "heel_l", "heel_r"}) {
    bool covered = false;
    for (const MotionAnnotation& a : Plants(m, e)) covered |= a.first <= 60 && a.last >= 90;
    EXPECT_TRUE(covered) << e;
  }
  // walking before and after
  EXPECT_LT(hips[45].y() - hips[0].y(), -1.5);
  EXPECT_LT(hips[149].y() - hips[95].y(), -1.5);
}

TEST(WalkGenerator, WeaveZigZagsThreeTenthsOfAMetreEachWay) {
  const Walk w = Generate(WalkVariant::kWeave);
  // the centreline under each footprint: the ankle moved back across by the half width
  double xmax = 0.0;
  for (const Footprint& f : w.footprints) {
    const double yaw = f.yaw;
    // the ankle is the toe joint minus 0.13 m along the foot; left of a foot facing yaw is
    // (cos yaw, sin yaw) in world x, y (yaw 0 faces −Y)
    const Vec3 forward(std::sin(yaw), -std::cos(yaw), 0.0);
    const Vec3 left(std::cos(yaw), std::sin(yaw), 0.0);
    const Vec3 ankle = f.toe - 0.13 * forward;
    const Vec3 centre = ankle - (f.side == 0 ? 0.09 : -0.09) * left;
    EXPECT_LE(std::abs(centre.x()), 0.3 + 1e-9);
    xmax = std::max(xmax, std::abs(centre.x()));
  }
  EXPECT_GT(xmax, 0.2);
  // the pelvis swings across too
  double lo = 1e9, hi = -1e9;
  for (const Vec3& p : Track(w.motion, "Hips")) {
    lo = std::min(lo, p.x());
    hi = std::max(hi, p.x());
  }
  EXPECT_GT(hi, 0.25);
  EXPECT_LT(lo, -0.25);
}

TEST(WalkGenerator, CircleFootprintsLieOnCirclesOfRadiusRPlusMinusHalfWidth) {
  const Walk w = Generate(WalkVariant::kCircle);
  // facing world −Y and turning left (+X) about the centre (3, 0): the left foot is inside
  const Vec3 centre(3.0, 0.0, 0.0);
  ASSERT_GE(w.footprints.size(), 30u);
  for (const Footprint& f : w.footprints) {
    const Vec3 forward(std::sin(f.yaw), -std::cos(f.yaw), 0.0);
    const Vec3 ankle = f.toe - 0.13 * forward;
    const double r = std::hypot(ankle.x() - centre.x(), ankle.y() - centre.y());
    EXPECT_NEAR(r, f.side == 0 ? 2.91 : 3.09, 1e-6);
  }
  // one lap: the walker ends where it started, having turned 2π
  EXPECT_NEAR(w.footprints.back().yaw - w.footprints.front().yaw, 2 * kPi, 0.5);
}

TEST(WalkGenerator, CyclicClipEndsOnItsFirstPoseMovedByTwoStrides) {
  for (double fps : {30.0, 120.0}) {
    WalkOptions o;
    o.fps = fps;
    for (bool quaternions : {true, false}) {
      o.quaternions = quaternions;
      const Walk w = Generate(WalkVariant::kCyclic, o);
      const Motion& m = w.motion;
      ASSERT_EQ(m.frame_count(), static_cast<size_t>(2 * fps + 1));
      const double* first = m.frame(0);
      const double* last = m.frame(m.frame_count() - 1);
      // every coordinate equal but the root's advance: 2.4 m toward world −Y, which is the
      // file's +Z for the BVH-style root and the world's −Y for a free one
      const std::vector<std::string> names = m.model->CoordinateNames();
      for (int k = 0; k < m.nq(); ++k) {
        double advance = 0.0;
        if (quaternions && k == 1) advance = -2.4;
        if (!quaternions && k == 2) advance = 2.4;
        EXPECT_NEAR(last[k] - first[k], advance, 1e-9) << names[static_cast<size_t>(k)];
      }
    }
  }
}

TEST(WalkGenerator, HeelRiseLiftsTheHeelWhileTheToeStaysPlanted) {
  WalkOptions o;
  o.heel_rise = true;
  const Walk w = Generate(WalkVariant::kForward, o);
  const Motion& m = w.motion;
  const std::vector<MotionAnnotation> heel = Plants(m, "heel_l"), toe = Plants(m, "toe_l");
  ASSERT_EQ(heel.size(), toe.size());
  const std::vector<Vec3> h = Track(m, "LeftFoot", WalkHeelOffset());
  for (size_t k = 0; k + 1 < heel.size(); ++k) {
    EXPECT_EQ(heel[k].first, toe[k].first);
    // the heel leaves after 70% of the 0.6 s stance: frame first + 12 (0.42 s) is its last
    EXPECT_EQ(heel[k].last, toe[k].first + 12);
    EXPECT_EQ(toe[k].last, toe[k].first + 18);
    EXPECT_GT(h[static_cast<size_t>(toe[k].last)].z(), 0.03);  // lifted by the 15° pitch
  }
}

TEST(WalkGenerator, NoiseIsSeededAndMovesTheRootByAboutAMillimetre) {
  WalkOptions o;
  o.noise = 0.001;
  const Walk a = Generate(WalkVariant::kForward, o), b = Generate(WalkVariant::kForward, o);
  EXPECT_EQ(a.motion.q, b.motion.q);
  o.seed = 2;
  const Walk c = Generate(WalkVariant::kForward, o);
  EXPECT_NE(a.motion.q, c.motion.q);
  const Walk clean = Generate(WalkVariant::kForward);
  const std::vector<Vec3> p = Track(a.motion, "Hips"), p0 = Track(clean.motion, "Hips");
  double sq = 0.0;
  for (size_t f = 0; f < p.size(); ++f) sq += (p[f] - p0[f]).squaredNorm();
  const double per_axis = std::sqrt(sq / (3.0 * static_cast<double>(p.size())));
  EXPECT_NEAR(per_axis, 0.001, 0.0002);
}

TEST(WalkGenerator, BvhRoundTripKeepsTheMotionAndItsGroundTruth) {
  const Walk w = Generate(WalkVariant::kForward);
  const std::string dir = ::testing::TempDir() + "walk_generator_test";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/forward.bvh";
  ASSERT_TRUE(WriteMotion(w.motion, path).ok());
  Result<Motion> read = ReadMotion(path);
  ASSERT_TRUE(read.ok()) << read.status().message();
  ASSERT_EQ(read->frame_count(), w.motion.frame_count());
  EXPECT_EQ(read->annotations.size(), w.motion.annotations.size());
  for (const char* body : {"Hips", "LeftToeBase", "RightFoot", "LeftHand", "Head"}) {
    const std::vector<Vec3> a = Track(w.motion, body), b = Track(read.value(), body);
    for (size_t f = 0; f < a.size(); ++f) EXPECT_LT((a[f] - b[f]).norm(), 1e-9) << body << f;
  }
  std::filesystem::remove_all(dir);
}

TEST(WalkGenerator, BadOptionsAreRefusedWithTheValueAndWhatIsAllowed) {
  Result<WalkVariant> v = ParseWalkVariant("moonwalk");
  ASSERT_FALSE(v.ok());
  EXPECT_THAT(v.status().message(), HasSubstr("'moonwalk'"));
  EXPECT_THAT(v.status().message(), HasSubstr("stop_and_go"));
  EXPECT_EQ(ParseWalkVariant("weave").value(), WalkVariant::kWeave);
  WalkOptions o;
  o.duty = 0.4;
  Result<Walk> w = GenerateWalk(WalkVariant::kForward, o);
  ASSERT_FALSE(w.ok());
  EXPECT_THAT(w.status().message(), HasSubstr("duty = 0.4"));
  EXPECT_THAT(w.status().message(), HasSubstr("(0.5, 1)"));
  o = {};
  o.fps = 25.0;
  o.cycle = 1.03;
  w = GenerateWalk(WalkVariant::kCyclic, o);
  ASSERT_FALSE(w.ok());
  EXPECT_THAT(w.status().message(), HasSubstr("whole number"));
  o = {};
  o.step_length = 0.9;  // strides of 1.8 m: no 0.9 m leg reaches that far
  w = GenerateWalk(WalkVariant::kForward, o);
  ASSERT_FALSE(w.ok());
  EXPECT_THAT(w.status().message(), HasSubstr("0.99 × 0.90 m"));
  o = {};
  o.fps = -30.0;
  EXPECT_THAT(GenerateWalk(WalkVariant::kForward, o).status().message(), HasSubstr("fps = -30"));
}

}  // namespace
}  // namespace choreo::sdk
