// The plant detector (digest 003 §4.3) on motions with known answers: hand-made point motions for
// each threshold, the generated walks against their ground truth, the CMU capture; the stages of
// digest 001 §3.3; the feet it finds on each skeleton; bad input.
#include "choreo/sdk/plants.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "choreo/sdk/bvh.h"
#include "choreo/sdk/kinematics.h"
#include "choreo/sdk/walk_generator.h"

namespace choreo::sdk {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using Vec3 = Eigen::Vector3d;

// the capture shipped in data/mocap
std::string CmuPath() { return std::string(CHOREO_DATA_DIR) + "/mocap/cmu_131_02.bvh"; }

// A single free body whose origin follows `path` (world, m) at `fps`.
Motion PointMotion(const std::vector<Vec3>& path, double fps = 30.0) {
  auto model = std::make_shared<CharacterModel>();
  model->name = "probe";
  Body b;
  b.name = "probe";
  b.joint.name = "root";
  b.joint.type = JointType::kFree;
  b.mass = 1.0;
  b.inertia = Eigen::Matrix3d::Identity() * 0.01;
  model->bodies.push_back(b);
  EXPECT_TRUE(model->Validate().ok());
  Motion m(model, fps, path.size());
  for (size_t f = 0; f < path.size(); ++f) {
    for (int k = 0; k < 3; ++k) m.frame(f)[k] = path[f][k];
  }
  return m;
}

std::vector<PlantInterval> Detect(const Motion& m, const PlantOptions& o = {}) {
  Result<Plants> p = DetectPlants(m, std::vector<std::string>{"probe"}, o);
  EXPECT_TRUE(p.ok()) << p.status().message();
  return p.ok() ? p->effectors.at("probe") : std::vector<PlantInterval>{};
}

// ---- each rule on a point with a known answer ----

TEST(PlantDetector, HysteresisClosesAOneFrameGap) {
  // 2 mm above and below the 4 cm line: slow everywhere (3 cm/s), low but for frame 10
  std::vector<Vec3> path(20, Vec3(0.0, 0.0, 0.039));
  path[10].z() = 0.041;
  EXPECT_THAT(Detect(PointMotion(path)), ElementsAre(PlantInterval{0, 19}));
  PlantOptions strict;
  strict.hysteresis = 0;
  EXPECT_THAT(Detect(PointMotion(path), strict),
              ElementsAre(PlantInterval{0, 9}, PlantInterval{11, 19}));
  // two frames high is more than the hysteresis
  path[11].z() = 0.041;
  EXPECT_THAT(Detect(PointMotion(path)), ElementsAre(PlantInterval{0, 9}, PlantInterval{12, 19}));
}

TEST(PlantDetector, PlantsShorterThanTheMinimumDurationAreDropped) {
  // runs of 2 and 3 low frames: at 30 Hz 0.1 s is 3 frames
  std::vector<Vec3> path(30, Vec3(0.0, 0.0, 0.041));
  for (int f : {10, 11, 20, 21, 22}) path[static_cast<size_t>(f)].z() = 0.039;
  EXPECT_THAT(Detect(PointMotion(path)), ElementsAre(PlantInterval{20, 22}));
  PlantOptions any;
  any.min_duration = 0.0;
  EXPECT_THAT(Detect(PointMotion(path), any),
              ElementsAre(PlantInterval{10, 11}, PlantInterval{20, 22}));
  // at 120 Hz the same 0.1 s is 12 frames
  std::vector<Vec3> fast(60, Vec3(0.0, 0.0, 0.041));
  for (int f = 10; f < 21; ++f) fast[static_cast<size_t>(f)].z() = 0.039;  // 11 frames
  for (int f = 30; f < 42; ++f) fast[static_cast<size_t>(f)].z() = 0.039;  // 12 frames
  EXPECT_THAT(Detect(PointMotion(fast, 120.0)), ElementsAre(PlantInterval{30, 41}));
}

TEST(PlantDetector, SpeedIsTheCentralDifferenceAgainstTheThreshold) {
  // on the ground at 0.1 m/s, then 0.35 m/s, then 0.1 m/s: frame i's speed is the mean of the
  // steps before and after it, so frames 15 and 30 (0.225 m/s) are the first and last fast ones
  std::vector<Vec3> path(45);
  for (size_t f = 1; f < path.size(); ++f) {
    const double v = (f - 1 >= 15 && f - 1 < 30) ? 0.35 : 0.1;
    path[f] = path[f - 1] + Vec3(v / 30.0, 0.0, 0.0);
  }
  EXPECT_THAT(Detect(PointMotion(path)), ElementsAre(PlantInterval{0, 14}, PlantInterval{31, 44}));
  PlantOptions slow;
  slow.speed = 0.05;
  EXPECT_TRUE(Detect(PointMotion(path), slow).empty());
}

TEST(PlantDetector, SpeedWindowSpansTheSameTimeAtEveryRate) {
  // 120 Hz, on the ground at 0.1 m/s with one 4 mm glitch between frames 30 and 31: over ±1
  // frame the glitch reads 0.34 m/s on two frames, more than the hysteresis closes; over the
  // default 1/15 s (±4 frames) it reads 0.16 m/s
  std::vector<Vec3> path(60);
  for (size_t f = 1; f < path.size(); ++f) {
    path[f] = path[f - 1] + Vec3(0.1 / 120.0 + (f == 31 ? 0.004 : 0.0), 0.0, 0.0);
  }
  EXPECT_THAT(Detect(PointMotion(path, 120.0)), ElementsAre(PlantInterval{0, 59}));
  PlantOptions one_frame;
  one_frame.speed_window = 0.0;  // h = 1
  EXPECT_THAT(Detect(PointMotion(path, 120.0), one_frame),
              ElementsAre(PlantInterval{0, 29}, PlantInterval{32, 59}));
}

TEST(PlantDetector, GroundHeightMovesTheHeightThreshold) {
  std::vector<Vec3> path(20, Vec3(0.0, 0.0, 1.02));
  EXPECT_TRUE(Detect(PointMotion(path)).empty());
  PlantOptions raised;
  raised.ground_height = 1.0;
  EXPECT_THAT(Detect(PointMotion(path), raised), ElementsAre(PlantInterval{0, 19}));
}

// ---- stages (digest 001 §3.3) ----

TEST(PlantStages, GroundFlightGroundAndShortFlightsMerged) {
  Plants p;
  p.frame_count = 46;
  p.effectors["foot_l"] = {{0, 15}, {30, 45}};
  p.effectors["foot_r"] = {{0, 10}, {33, 45}};
  const Stages s = DetectStages(p);
  ASSERT_EQ(s.runs.size(), 3u);  // the broad jump of digest 001 §11: [ground, flight, ground]
  EXPECT_TRUE(s.runs[0].ground);
  EXPECT_EQ(s.runs[0].last, 15);
  EXPECT_FALSE(s.runs[1].ground);
  EXPECT_EQ(s.runs[1].first, 16);
  EXPECT_EQ(s.runs[1].last, 29);
  EXPECT_TRUE(s.runs[2].ground);
  EXPECT_EQ(s.support[5], 2);
  EXPECT_EQ(s.support[12], 1);
  EXPECT_EQ(s.support[20], 0);
  ASSERT_EQ(s.double_support.size(), 2u);
  EXPECT_EQ(s.double_support[0].last, 10);
  EXPECT_EQ(s.double_support[1].first, 33);
  ASSERT_EQ(s.single.size(), 2u);
  EXPECT_EQ(s.single[0].first, 11);
  EXPECT_EQ(s.single[1].last, 32);
  // a flight of 2 frames is too short for the ballistic constraint: it is ground
  p.effectors["foot_l"] = {{0, 15}, {18, 45}};
  p.effectors["foot_r"] = {};
  const Stages merged = DetectStages(p);
  ASSERT_EQ(merged.runs.size(), 1u);
  EXPECT_TRUE(merged.runs[0].ground);
  EXPECT_EQ(merged.support[16], 0);
}

// ---- the feet on each skeleton ----

TEST(PlantFeet, WalkSkeletonFeetAreTheGeneratorsHeelAndToe) {
  Result<std::vector<PlantEffector>> feet = DefaultFeet(WalkSkeleton());
  ASSERT_TRUE(feet.ok()) << feet.status().message();
  ASSERT_EQ(feet->size(), 2u);
  const CharacterModel model = WalkSkeleton();
  for (int side = 0; side < 2; ++side) {
    const PlantEffector& f = feet.value()[static_cast<size_t>(side)];
    const std::string s = side == 0 ? "Left" : "Right", x = side == 0 ? "_l" : "_r";
    EXPECT_EQ(f.name, s + "Foot");
    ASSERT_EQ(f.points.size(), 3u);
    EXPECT_EQ(f.points[0].name, "heel" + x);
    EXPECT_EQ(f.points[0].body, model.FindBody(s + "Foot"));
    // the virtual heel of digest 003 §8, in the Y-up skeleton frame the foot's body keeps
    EXPECT_LT((f.points[0].local - WalkHeelOffset()).norm(), 1e-12);
    EXPECT_EQ(f.points[1].name, "toe" + x);
    EXPECT_EQ(f.points[1].body, model.FindBody(s + "ToeBase"));
    EXPECT_EQ(f.points[1].local, Vec3::Zero());
    EXPECT_EQ(f.points[2].name, "toe_tip" + x);
    EXPECT_LT((f.points[2].local - Vec3(0.0, 0.0, 0.06)).norm(), 1e-12);
  }
}

TEST(PlantFeet, HumanFeetStandOnTheirContactPoints) {
  Result<CharacterModel> human = BuiltinCharacter("human");
  ASSERT_TRUE(human.ok());
  Result<std::vector<PlantEffector>> feet = DefaultFeet(human.value());
  ASSERT_TRUE(feet.ok()) << feet.status().message();
  const PlantEffector& left = feet.value()[0];
  EXPECT_EQ(left.name, "foot_l");
  ASSERT_EQ(left.points.size(), 2u);
  // the midpoints of the heel corners and of the toe corners of the sole (builtin_characters.cc)
  EXPECT_LT((left.points[0].local - Vec3(-0.05, 0.0, -0.07)).norm(), 1e-12);
  EXPECT_GT(left.points[1].local.x(), 0.1);
  EXPECT_NEAR(left.points[1].local.z(), -0.07, 1e-12);
  EXPECT_EQ(feet.value()[1].name, "foot_r");
}

TEST(PlantFeet, CmuFeetAreTheAnklesWithAVirtualHeel) {
  MotionReadOptions o;
  o.scale = 0.056444;
  Result<Motion> cmu = ReadMotion(CmuPath(), o);
  ASSERT_TRUE(cmu.ok()) << cmu.status().message();
  Result<std::vector<PlantEffector>> feet = DefaultFeet(*cmu->model);
  ASSERT_TRUE(feet.ok()) << feet.status().message();
  EXPECT_EQ(feet.value()[0].name, "LeftAnkle");
  EXPECT_EQ(feet.value()[1].name, "RightAnkle");
  ASSERT_EQ(feet.value()[0].points.size(), 3u);
  EXPECT_EQ(feet.value()[0].points[1].body, cmu->model->FindBody("LeftToe"));
  // the heel: 0.07 m below the ankle and 0.05 m behind it at the neutral pose
  Kinematics<double> kin;
  const Eigen::VectorXd q0 = cmu->model->NeutralQ();
  ForwardKinematics(*cmu->model, q0.data(), kin);
  const PlantPoint& heel = feet.value()[0].points[0];
  const Vec3 ankle = kin.body[static_cast<size_t>(heel.body)].p;
  const Vec3 h = PointPosition(kin, heel.body, heel.local);
  EXPECT_NEAR(h.z() - ankle.z(), -0.07, 1e-12);
  EXPECT_NEAR(std::hypot(h.x() - ankle.x(), h.y() - ankle.y()), 0.05, 1e-12);
  const Vec3 toe = kin.body[static_cast<size_t>(feet.value()[0].points[1].body)].p;
  EXPECT_LT((h - ankle).head<2>().dot((toe - ankle).head<2>()), 0.0);  // behind, not ahead
}

// ---- the generated walks: detected plants against the ground truth ----

// Per foot, the ground truth merged over heel and toe, without the plants no detector can find
// (cut by the clip's ends to under the minimum duration).
std::vector<PlantInterval> Truth(const Motion& m, const std::vector<std::string>& effectors) {
  std::vector<PlantInterval> all;
  for (const MotionAnnotation& a : m.annotations) {
    for (const std::string& e : effectors) {
      if (a.effector == e && a.kind == "plant") all.push_back({a.first, a.last});
    }
  }
  std::sort(all.begin(), all.end());
  std::vector<PlantInterval> merged;
  for (const PlantInterval& r : all) {
    if (!merged.empty() && r.first <= merged.back().second + 1) {
      merged.back().second = std::max(merged.back().second, r.second);
    } else {
      merged.push_back(r);
    }
  }
  const int min_frames = static_cast<int>(std::ceil(0.1 * m.fps - 1e-9));
  std::erase_if(merged,
                [&](const PlantInterval& r) { return r.second - r.first + 1 < min_frames; });
  return merged;
}

// the largest disagreement at either end of any plant; -1 when the counts differ
int WorstEnd(const std::vector<PlantInterval>& truth, const std::vector<PlantInterval>& found) {
  if (truth.size() != found.size()) return -1;
  int worst = 0;
  for (size_t k = 0; k < truth.size(); ++k) {
    worst = std::max({worst, std::abs(truth[k].first - found[k].first),
                      std::abs(truth[k].second - found[k].second)});
  }
  return worst;
}

std::string Show(const std::vector<PlantInterval>& v) {
  std::string s;
  for (const PlantInterval& r : v)
    s += "(" + std::to_string(r.first) + "," + std::to_string(r.second) + ") ";
  return s;
}

struct WalkCase {
  WalkVariant variant;
  double fps;
  bool heel_rise;
  bool points;  // the heel and toe on their own match too
};

class GeneratedWalks : public ::testing::TestWithParam<WalkCase> {};

TEST_P(GeneratedWalks, DetectedPlantsMatchTheGroundTruthWithinTwoFrames) {
  const WalkCase c = GetParam();
  WalkOptions o;
  o.fps = c.fps;
  o.heel_rise = c.heel_rise;
  Result<Walk> w = GenerateWalk(c.variant, o);
  ASSERT_TRUE(w.ok()) << w.status().message();
  const Motion& m = w->motion;
  Result<Plants> p = DetectPlants(m);
  ASSERT_TRUE(p.ok()) << p.status().message();
  for (int side = 0; side < 2; ++side) {
    const std::string x = side == 0 ? "_l" : "_r";
    const std::string foot = side == 0 ? "LeftFoot" : "RightFoot";
    const std::vector<PlantInterval> truth = Truth(m, {"heel" + x, "toe" + x});
    const std::vector<PlantInterval>& found = p->effectors.at(foot);
    const int worst = WorstEnd(truth, found);
    EXPECT_GE(worst, 0) << foot << ": truth " << Show(truth) << "found " << Show(found);
    EXPECT_LE(worst, 2) << foot << ": truth " << Show(truth) << "found " << Show(found);
    std::printf("  %s %g Hz%s %s: %zu plants, worst end %d frames\n",
                std::string(WalkVariantName(c.variant)).c_str(), c.fps,
                c.heel_rise ? " heel rise" : "", foot.c_str(), found.size(), worst);
    if (!c.points) continue;
    for (const std::string point : {"heel", "toe"}) {
      const std::vector<PlantInterval> t = Truth(m, {point + x});
      const std::vector<PlantInterval>& d = p->points.at(point + x);
      const int e = WorstEnd(t, d);
      EXPECT_GE(e, 0) << point << x << ": truth " << Show(t) << "found " << Show(d);
      EXPECT_LE(e, 2) << point << x << ": truth " << Show(t) << "found " << Show(d);
    }
  }
  // a walk never flies: every frame is ground, in single or double support
  const Stages s = DetectStages(p.value());
  ASSERT_EQ(s.runs.size(), 1u);
  EXPECT_TRUE(s.runs[0].ground);
  EXPECT_FALSE(s.double_support.empty());
  EXPECT_FALSE(s.single.empty());
}

std::vector<WalkCase> Cases() {
  std::vector<WalkCase> out;
  for (WalkVariant v : WalkVariants()) {
    out.push_back({v, 30.0, false, true});
    // the stop-and-go walker stands on a raised heel, which no height and speed test can tell
    // from a planted one: its feet match, its heels on their own do not
    out.push_back({v, 30.0, true, v != WalkVariant::kStopAndGo});
  }
  // at 120 Hz the swing's slow quintic ends spread over more frames: the steady walks match
  for (WalkVariant v : {WalkVariant::kForward, WalkVariant::kBackward, WalkVariant::kCircle,
                        WalkVariant::kCyclic, WalkVariant::kWeave}) {
    out.push_back({v, 120.0, false, true});
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(Walks, GeneratedWalks, ::testing::ValuesIn(Cases()), [](const auto& info) {
  return std::string(WalkVariantName(info.param.variant)) + "_" +
         std::to_string(static_cast<int>(info.param.fps)) + "Hz" +
         (info.param.heel_rise ? "_heel_rise" : "");
});

TEST(PlantDetector, EulerAndQuaternionJointsGiveTheSamePlants) {
  WalkOptions o;
  o.heel_rise = true;
  Result<Walk> q = GenerateWalk(WalkVariant::kCircle, o);
  o.quaternions = false;
  Result<Walk> e = GenerateWalk(WalkVariant::kCircle, o);
  ASSERT_TRUE(q.ok() && e.ok());
  EXPECT_EQ(q->motion.model->bodies[1].joint.type, JointType::kBall);
  EXPECT_EQ(e->motion.model->bodies[1].joint.type, JointType::kEuler3);
  Result<Plants> a = DetectPlants(q->motion), b = DetectPlants(e->motion);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->effectors, b->effectors);
  EXPECT_EQ(a->points, b->points);
}

TEST(PlantDetector, MillimetreNoiseOnTheRootKeepsTheForwardWalksPlants) {
  for (double fps : {30.0, 120.0}) {
    WalkOptions o;
    o.noise = 0.001;
    o.fps = fps;
    Result<Walk> w = GenerateWalk(WalkVariant::kForward, o);
    ASSERT_TRUE(w.ok());
    Result<Plants> p = DetectPlants(w->motion);
    ASSERT_TRUE(p.ok());
    for (const auto& [foot, x] : {std::pair{"LeftFoot", "_l"}, std::pair{"RightFoot", "_r"}}) {
      const std::vector<PlantInterval> truth =
          Truth(w->motion, {std::string("heel") + x, std::string("toe") + x});
      const int worst = WorstEnd(truth, p->effectors.at(foot));
      EXPECT_GE(worst, 0) << fps << " Hz: " << Show(truth) << " vs " << Show(p->effectors.at(foot));
      EXPECT_LE(worst, 2) << fps << " Hz";
    }
  }
}

// ---- the CMU capture ----

TEST(PlantDetector, CmuWalkHasAlternatingPlantsOnBothFeet) {
  MotionReadOptions o;
  o.scale = 0.056444;
  Result<Motion> cmu = ReadMotion(CmuPath(), o);
  ASSERT_TRUE(cmu.ok()) << cmu.status().message();
  ASSERT_EQ(cmu->frame_count(), 1247u);
  Result<Plants> p = DetectPlants(cmu.value());
  ASSERT_TRUE(p.ok()) << p.status().message();
  const std::vector<PlantInterval>& left = p->effectors.at("LeftAnkle");
  const std::vector<PlantInterval>& right = p->effectors.at("RightAnkle");
  std::printf("CMU 131_02 plants: left %zu, right %zu\n  left  %s\n  right %s\n", left.size(),
              right.size(), Show(left).c_str(), Show(right).c_str());
  ::testing::Test::RecordProperty("plants_left", static_cast<int>(left.size()));
  ::testing::Test::RecordProperty("plants_right", static_cast<int>(right.size()));
  // "start, walk, stop": standing on both feet at the first and the last frame
  for (const auto* foot : {&left, &right}) {
    ASSERT_GE(foot->size(), 5u);
    EXPECT_EQ(foot->front().first, 0);
    EXPECT_EQ(foot->back().second, 1246);
    for (const PlantInterval& r : *foot) EXPECT_GE(r.second - r.first + 1, 12);  // ≥ 0.1 s
  }
  // the feet take turns: in the time order of the plants' first frames, most neighbours belong to
  // different feet. This capture slides its feet (the standing foot pivots and glides while the
  // other is lifted high), so the turns are not strict: 19 of 28 neighbours alternate, and 67% of
  // the frames (841) have a foot planted (measured with the digest's thresholds)
  std::vector<std::pair<int, int>> starts;
  for (const PlantInterval& r : left) starts.push_back({r.first, 0});
  for (const PlantInterval& r : right) starts.push_back({r.first, 1});
  std::sort(starts.begin(), starts.end());
  int alternations = 0;
  for (size_t k = 1; k < starts.size(); ++k)
    alternations += starts[k].second != starts[k - 1].second;
  EXPECT_GE(alternations, static_cast<int>(starts.size() - 1) / 2);
  ::testing::Test::RecordProperty("alternations", alternations);
  // stages agree with the plants
  const Stages s = DetectStages(p.value());
  for (size_t f = 0; f < s.support.size(); ++f) {
    int n = 0;
    for (const auto* foot : {&left, &right}) {
      for (const PlantInterval& r : *foot)
        n += r.first <= static_cast<int>(f) && static_cast<int>(f) <= r.second;
    }
    ASSERT_EQ(s.support[f], n) << f;
  }
  int frames = 0;
  for (size_t k = 0; k < s.runs.size(); ++k) {
    frames += s.runs[k].last - s.runs[k].first + 1;
    if (k > 0) {
      EXPECT_NE(s.runs[k].ground, s.runs[k - 1].ground);
    }
  }
  EXPECT_EQ(frames, 1247);
  int supported = 0;
  for (int n : s.support) supported += n > 0;
  std::printf("  %d of 1247 frames supported, %zu stages, %d alternations\n", supported,
              s.runs.size(), alternations);
  EXPECT_GT(supported, 1247 / 2);
}

// ---- effectors by name and bad input ----

TEST(PlantDetector, EffectorsByNameResolveBodiesEndSitesContactsAndFootPoints) {
  Result<Walk> w = GenerateWalk(WalkVariant::kForward);
  ASSERT_TRUE(w.ok());
  const CharacterModel& model = *w->motion.model;
  Result<std::vector<PlantEffector>> e =
      PlantEffectors(model, {"LeftFoot", "heel_r", "LeftToeBase_end", "Hips", "contact0"});
  ASSERT_TRUE(e.ok()) << e.status().message();
  ASSERT_EQ(e->size(), 5u);
  EXPECT_EQ(e.value()[0].points.size(), 3u);  // the whole foot
  EXPECT_EQ(e.value()[1].points.size(), 1u);
  EXPECT_LT((e.value()[2].points[0].local - Vec3(0.0, 0.0, 0.06)).norm(), 1e-12);
  EXPECT_EQ(e.value()[3].points[0].body, 0);
  EXPECT_EQ(e.value()[4].points[0].body, model.contacts[0].body);
  Result<Plants> p = DetectPlants(w->motion, std::vector<std::string>{"LeftToeBase_end", "Hips"});
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->effectors.at("LeftToeBase_end").size(), 6u);
  EXPECT_TRUE(p->effectors.at("Hips").empty());
  // as annotations
  const std::vector<MotionAnnotation> a = PlantAnnotations(p.value());
  ASSERT_EQ(a.size(), 6u);
  EXPECT_EQ(a[0].effector, "LeftToeBase_end");
  EXPECT_EQ(a[0].kind, "plant");
  EXPECT_EQ(a[0].note, "detected");
}

TEST(PlantDetector, UnknownEffectorsAndFootlessCharactersAreNamed) {
  Result<Walk> w = GenerateWalk(WalkVariant::kForward);
  ASSERT_TRUE(w.ok());
  Result<Plants> p = DetectPlants(w->motion, std::vector<std::string>{"LeftFot"});
  ASSERT_FALSE(p.ok());
  EXPECT_THAT(p.status().message(), HasSubstr("effector 'LeftFot'"));
  EXPECT_THAT(p.status().message(), HasSubstr("LeftFoot (heel_l, toe_l, toe_tip_l)"));
  EXPECT_THAT(p.status().message(), HasSubstr("<body>_end"));
  Result<CharacterModel> arm = BuiltinCharacter("rig_arm2");
  ASSERT_TRUE(arm.ok());
  Result<std::vector<PlantEffector>> feet = DefaultFeet(arm.value());
  ASSERT_FALSE(feet.ok());
  EXPECT_THAT(feet.status().message(), HasSubstr("no left foot"));
  EXPECT_THAT(feet.status().message(), HasSubstr("rig_arm2"));
  PlantOptions bad;
  bad.speed = -1.0;
  p = DetectPlants(w->motion, std::vector<PlantEffector>{}, bad);
  ASSERT_FALSE(p.ok());
  EXPECT_THAT(p.status().message(), HasSubstr("speed = -1"));
  Motion empty;
  EXPECT_FALSE(DetectPlants(empty).ok());
}

}  // namespace
}  // namespace choreo::sdk
