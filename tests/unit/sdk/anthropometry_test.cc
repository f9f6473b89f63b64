// de Leva bodies for the skeleton of the CMU capture (data/mocap), the digest-003 §8 skeleton and
// the built-in human. The percentages below are restated from de Leva (1996) Table 4 as transcribed
// in shared/data/anthropometry.md, independently of the table in anthropometry.cc.
//
// Standing height here: in the neutral pose, the top of the highest contact sphere (the head's
// End Site tip or crown, plus its radius) minus the bottom of the lowest (a toe tip or sole
// corner, less its radius): the extent the simulators see. The centre of mass is measured from
// the same lowest point.
#include "choreo/sdk/anthropometry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "choreo/sdk/bvh.h"
#include "choreo/sdk/character.h"
#include "choreo/sdk/kinematics.h"
#include "choreo/sdk/motion.h"

namespace choreo::sdk {
namespace {

using ::testing::HasSubstr;

// mass % of body mass, male and female (Table 4; the head and trunk rows' masses are shared by
// their alternative landmarks)
const std::map<std::string, std::pair<double, double>> kMassPercent = {
    {"head", {6.94, 6.68}},        {"trunk", {43.46, 42.57}},       {"upper_trunk", {15.96, 15.45}},
    {"mid_trunk", {16.33, 14.65}}, {"lower_trunk", {11.17, 12.47}}, {"upper_arm", {2.71, 2.55}},
    {"forearm", {1.62, 1.38}},     {"hand", {0.61, 0.56}},          {"thigh", {14.16, 14.78}},
    {"shank", {4.33, 4.81}},       {"foot", {1.37, 1.29}}};

double Percent(const std::string& segment, DeLevaSex sex) {
  std::string base = segment;
  if (base.ends_with("_l") || base.ends_with("_r")) base.resize(base.size() - 2);
  const auto& p = kMassPercent.at(base);
  return sex == DeLevaSex::kMale ? p.first : p.second;
}

std::string CmuCapture() { return std::string(CHOREO_DATA_DIR) + "/mocap/cmu_131_02.bvh"; }

CharacterModel CmuModel() {
  const std::string path = CmuCapture();
  Result<BvhFile> file = ReadBvh(path);
  EXPECT_TRUE(file.ok()) << file.status().message();
  if (!file.ok()) return {};
  BvhImportOptions opt;
  opt.scale = 0.056444;  // the database's unit (its FAQ)
  Result<Motion> c = BvhToCharacter(file.value(), opt);
  EXPECT_TRUE(c.ok()) << c.status().message();
  return c.ok() ? *c->model : CharacterModel{};
}

struct Heights {
  double standing = 0.0;  // m
  double com = 0.0;       // above the lowest point, m
};

Heights Measure(const CharacterModel& m) {
  Kinematics<double> kin;
  const Eigen::VectorXd q = m.NeutralQ();
  ForwardKinematics(m, q.data(), kin);
  double lo = 1e9, hi = -1e9;
  for (const ContactPoint& c : m.contacts) {
    const double z = PointPosition(kin, c.body, c.position).z();
    lo = std::min(lo, z - c.radius);
    hi = std::max(hi, z + c.radius);
  }
  return {hi - lo, CenterOfMass(m, kin).z() - lo};
}

// total mass exact, each segment's bodies adding up to its share, the centre of mass between
// 0.53 and 0.59 of standing height (issue 11 item 4)
void ExpectDeLeva(const CharacterModel& m, const DeLevaReport& rep, const DeLevaOptions& opt,
                  size_t segments) {
  double total = 0.0;
  for (const Body& b : m.bodies) total += b.mass;
  EXPECT_NEAR(total, opt.total_mass, 1e-12);
  EXPECT_EQ(rep.segments.size(), segments);
  double pct_sum = 0.0;
  for (const DeLevaSegment& s : rep.segments) pct_sum += Percent(s.name, opt.sex);
  EXPECT_NEAR(pct_sum, opt.sex == DeLevaSex::kMale ? 100.0 : 99.99, 1e-9);
  for (const DeLevaSegment& s : rep.segments) {
    double sum = 0.0;
    for (const int b : s.bodies) sum += m.bodies[static_cast<size_t>(b)].mass;
    EXPECT_NEAR(sum, opt.total_mass * Percent(s.name, opt.sex) / pct_sum, 1e-12) << s.name;
    EXPECT_NEAR(s.mass, sum, 1e-12) << s.name;
  }
  const Heights h = Measure(m);
  ::testing::Test::RecordProperty("com_height_ratio", std::to_string(h.com / h.standing));
  EXPECT_GE(h.com, 0.53 * h.standing);
  EXPECT_LE(h.com, 0.59 * h.standing);
}

TEST(DeLeva, BodiesForTheSkeletonOfTheCmuCapture) {
  CharacterModel m = CmuModel();
  ASSERT_FALSE(m.bodies.empty());
  const DeLevaOptions opt;  // 75 kg, male
  Result<DeLevaReport> rep = ApplyDeLevaBodies(m, opt);
  ASSERT_TRUE(rep.ok()) << rep.status().message();
  EXPECT_EQ(rep->mapping, "cmu");
  ExpectDeLeva(m, rep.value(), opt, 16);
  const Heights h = Measure(m);
  RecordProperty("standing_height_m", std::to_string(h.standing));

  // the thigh's length is the LeftKnee OFFSET of the file; its centre of mass lies 40.95 % of
  // the way from the hip to the knee
  const DeLevaSegment* thigh = nullptr;
  for (const DeLevaSegment& s : rep->segments) {
    if (s.name == "thigh_l") thigh = &s;
  }
  ASSERT_NE(thigh, nullptr);
  EXPECT_NEAR(thigh->length, 0.056444 * Eigen::Vector3d(2.49329, -6.85026, 0.0).norm(), 1e-12);
  Kinematics<double> kin;
  const Eigen::VectorXd q = m.NeutralQ();
  ForwardKinematics(m, q.data(), kin);
  const int hip = m.FindBody("LeftHip"), knee = m.FindBody("LeftKnee");
  const Eigen::Vector3d expected =
      kin.body[static_cast<size_t>(hip)].p +
      0.4095 * (kin.body[static_cast<size_t>(knee)].p - kin.body[static_cast<size_t>(hip)].p);
  EXPECT_LT((PointPosition(kin, hip, m.bodies[static_cast<size_t>(hip)].com) - expected).norm(),
            1e-12);
  // the zero-offset joints and the toes carry their folded share, the rest its segment
  EXPECT_NEAR(m.bodies[static_cast<size_t>(m.FindBody("LeftToe"))].mass, 0.05 * 75 * 0.0137, 1e-12);
  EXPECT_NEAR(m.bodies[static_cast<size_t>(m.FindBody("LeftAnkle"))].mass, 0.95 * 75 * 0.0137,
              1e-12);
}

TEST(DeLeva, AMotionGetsANewModelWithTheSameCoordinates) {
  Result<BvhFile> file = ReadBvh(CmuCapture());
  ASSERT_TRUE(file.ok()) << file.status().message();
  BvhImportOptions opt;
  opt.scale = 0.056444;
  Result<Motion> motion = BvhToCharacter(file.value(), opt);
  ASSERT_TRUE(motion.ok());
  DeLevaReport report;
  DeLevaOptions de_leva;
  de_leva.total_mass = 68.0;
  Result<Motion> heavy = WithDeLevaBodies(motion.value(), de_leva, &report);
  ASSERT_TRUE(heavy.ok()) << heavy.status().message();
  EXPECT_NE(heavy->model, motion->model);
  EXPECT_EQ(heavy->q, motion->q);
  EXPECT_NEAR(heavy->model->TotalMass(), 68.0, 1e-12);
  EXPECT_EQ(report.segments.size(), 16u);
  EXPECT_NE(motion->model->TotalMass(), 68.0);  // the original model is untouched
}

TEST(DeLeva, AJointNoSegmentListsIsAnErrorNamingItAndTheSegmentsLeft) {
  CharacterModel m = CmuModel();
  ASSERT_FALSE(m.bodies.empty());
  m.bodies[static_cast<size_t>(m.FindBody("LeftKnee"))].name = "LeftKneeExtra";
  const CharacterModel before = m;
  Result<DeLevaReport> rep = ApplyDeLevaBodies(m);
  ASSERT_FALSE(rep.ok());
  const std::string& msg = rep.status().message();
  EXPECT_THAT(msg, HasSubstr("1 body is in no segment: LeftKneeExtra"));
  EXPECT_THAT(msg, HasSubstr("segments left without a body: shank_l"));
  EXPECT_THAT(msg, HasSubstr("give a mapping"));
  EXPECT_EQ(m.bodies[3].mass, before.bodies[3].mass);  // unchanged on error

  // an explicit mapping with a misspelt segment and a body that does not exist
  DeLevaOptions opt;
  opt.mapping = DeLevaMapping("cmu");
  opt.mapping[0].first = "skull";
  rep = ApplyDeLevaBodies(m, opt);
  ASSERT_FALSE(rep.ok());
  EXPECT_THAT(rep.status().message(), HasSubstr("segment 'skull' is not a de Leva segment"));
  EXPECT_THAT(rep.status().message(), HasSubstr("body 'LeftKnee' does not exist"));
}

// the digest 003 §8 skeleton (Y-up, facing +Z, +X left), with End Sites the digest leaves open:
// a head top 0.17 m above the Head joint, hands 0.18 m long
constexpr const char* kDigest003Bvh = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Spine
  {
    OFFSET 0 0.10 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT Chest
    {
      OFFSET 0 0.15 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT Neck
      {
        OFFSET 0 0.20 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT Head
        {
          OFFSET 0 0.10 0
          CHANNELS 3 Zrotation Xrotation Yrotation
          End Site
          {
            OFFSET 0 0.17 0
          }
        }
      }
      JOINT LeftShoulder
      {
        OFFSET 0.04 0.17 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT LeftArm
        {
          OFFSET 0.14 0 0
          CHANNELS 3 Zrotation Xrotation Yrotation
          JOINT LeftForeArm
          {
            OFFSET 0.28 0 0
            CHANNELS 3 Zrotation Xrotation Yrotation
            JOINT LeftHand
            {
              OFFSET 0.25 0 0
              CHANNELS 3 Zrotation Xrotation Yrotation
              End Site
              {
                OFFSET 0.18 0 0
              }
            }
          }
        }
      }
      JOINT RightShoulder
      {
        OFFSET -0.04 0.17 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT RightArm
        {
          OFFSET -0.14 0 0
          CHANNELS 3 Zrotation Xrotation Yrotation
          JOINT RightForeArm
          {
            OFFSET -0.28 0 0
            CHANNELS 3 Zrotation Xrotation Yrotation
            JOINT RightHand
            {
              OFFSET -0.25 0 0
              CHANNELS 3 Zrotation Xrotation Yrotation
              End Site
              {
                OFFSET -0.18 0 0
              }
            }
          }
        }
      }
    }
  }
  JOINT LeftUpLeg
  {
    OFFSET 0.09 -0.06 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT LeftLeg
    {
      OFFSET 0 -0.45 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT LeftFoot
      {
        OFFSET 0 -0.45 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT LeftToeBase
        {
          OFFSET 0 -0.06 0.13
          CHANNELS 3 Zrotation Xrotation Yrotation
          End Site
          {
            OFFSET 0 0 0.06
          }
        }
      }
    }
  }
  JOINT RightUpLeg
  {
    OFFSET -0.09 -0.06 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT RightLeg
    {
      OFFSET 0 -0.45 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT RightFoot
      {
        OFFSET 0 -0.45 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT RightToeBase
        {
          OFFSET 0 -0.06 0.13
          CHANNELS 3 Zrotation Xrotation Yrotation
          End Site
          {
            OFFSET 0 0 0.06
          }
        }
      }
    }
  }
}
MOTION
Frames: 1
Frame Time: 0.0333333
)";

CharacterModel Digest003Model() {
  // one frame: the root 1.03 m up (straight legs), every angle 0; 6 + 20 × 3 channels
  std::string text = kDigest003Bvh;
  text += "0 1.03 0";
  for (int k = 3; k < 66; ++k) text += " 0";
  text += "\n";
  Result<BvhFile> file = ParseBvh(text, "digest003.bvh");
  EXPECT_TRUE(file.ok()) << file.status().message();
  BvhImportOptions opt;
  opt.scale = 1.0;
  Result<Motion> c = BvhToCharacter(file.value(), opt);
  EXPECT_TRUE(c.ok()) << c.status().message();
  return *c->model;
}

TEST(DeLeva, BodiesForTheDigest003SkeletonMaleAndFemale) {
  for (const DeLevaSex sex : {DeLevaSex::kMale, DeLevaSex::kFemale}) {
    CharacterModel m = Digest003Model();
    DeLevaOptions opt;
    opt.sex = sex;
    opt.total_mass = 62.5;
    Result<DeLevaReport> rep = ApplyDeLevaBodies(m, opt);
    ASSERT_TRUE(rep.ok()) << rep.status().message();
    EXPECT_EQ(rep->mapping, "digest003");
    ExpectDeLeva(m, rep.value(), opt, 16);
    // thigh 0.45 m and shank 0.45 m, as the digest builds them
    for (const DeLevaSegment& s : rep->segments) {
      if (s.name == "thigh_r" || s.name == "shank_r") {
        EXPECT_NEAR(s.length, 0.45, 1e-12);
      }
    }
  }
}

TEST(DeLeva, AnExplicitMappingCoversOtherNames) {
  CharacterModel m = Digest003Model();
  m.bodies[static_cast<size_t>(m.FindBody("Spine"))].name = "Abdomen";
  EXPECT_FALSE(ApplyDeLevaBodies(m).ok());
  DeLevaOptions opt;
  opt.mapping = DeLevaMapping("digest003");
  for (auto& [segment, bodies] : opt.mapping) {
    if (segment == "mid_trunk") bodies = {"Abdomen"};
  }
  Result<DeLevaReport> rep = ApplyDeLevaBodies(m, opt);
  ASSERT_TRUE(rep.ok()) << rep.status().message();
  EXPECT_EQ(rep->mapping, "explicit");
  ExpectDeLeva(m, rep.value(), opt, 16);

  // the whole trunk instead of its three parts
  opt.mapping.erase(std::remove_if(opt.mapping.begin(), opt.mapping.end(),
                                   [](const auto& s) { return s.first.ends_with("_trunk"); }),
                    opt.mapping.end());
  opt.mapping.push_back({"trunk", {"Chest", "Hips", "Abdomen", "LeftShoulder", "RightShoulder"}});
  CharacterModel whole = Digest003Model();
  whole.bodies[static_cast<size_t>(whole.FindBody("Spine"))].name = "Abdomen";
  rep = ApplyDeLevaBodies(whole, opt);
  ASSERT_TRUE(rep.ok()) << rep.status().message();
  ExpectDeLeva(whole, rep.value(), opt, 14);
}

TEST(DeLeva, TheBuiltInHumanKeepsItsCentreOfMass) {
  const CharacterModel builtin = BuiltinCharacter("human").value();
  CharacterModel m = builtin;
  const DeLevaOptions opt;
  Result<DeLevaReport> rep = ApplyDeLevaBodies(m, opt);
  ASSERT_TRUE(rep.ok()) << rep.status().message();
  EXPECT_EQ(rep->mapping, "human");
  ExpectDeLeva(m, rep.value(), opt, 16);
  // the built-in human was made from the same table by hand, with the sternum (SUPR) rows for
  // the trunk and a neck joint at the sternum; read as the cervicale (C7) rows assume, that neck
  // base lowers the re-derived head and upper trunk, and the centre of mass with them (measured:
  // 1.9 cm lower, 0.983 m against 1.002 m)
  const Heights a = Measure(builtin), b = Measure(m);
  EXPECT_NEAR(a.com, b.com, 0.025);
  RecordProperty("com_height_builtin_m", std::to_string(a.com));
  RecordProperty("com_height_de_leva_m", std::to_string(b.com));
}

}  // namespace
}  // namespace choreo::sdk
