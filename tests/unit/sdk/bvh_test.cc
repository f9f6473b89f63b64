// BVH reading and writing, BVH ↔ character conversion, Euler ↔ quaternion joints, LoadCharacter.
#include "choreo/sdk/bvh.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "choreo/sdk/host.h"
#include "choreo/sdk/kinematics.h"

namespace choreo::sdk {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

std::string DataPath(const std::string& name) {
  return std::string(CHOREO_TEST_DATA_DIR) + "/bvh/" + name;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string Join(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

// walk_small.bvh: 21 joints (ROOT Hips with 6 channels, 20 JOINTs with 3), 5 End Sites, 12
// frames; "MOTION" is line 127, "Frames:" 128, "Frame Time:" 129, frame k on line 129 + k.
constexpr int kWalkJoints = 21;
constexpr int kWalkChannels = 66;
constexpr int kWalkFrames = 12;
int WalkFrameLine(int k) { return 129 + k; }

const std::string& WalkText() {
  static const std::string text = ReadText(DataPath("walk_small.bvh"));
  return text;
}

BvhFile ReadWalk() {
  Result<BvhFile> file = ParseBvh(WalkText(), "walk.bvh");
  EXPECT_TRUE(file.ok()) << file.status().message();
  return file.ok() ? file.value() : BvhFile{};
}

uint64_t Bits(double x) {
  uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// The parse error of `text` (as "walk.bvh"), or "" when it parses.
std::string ParseError(const std::string& text) {
  Result<BvhFile> file = ParseBvh(text, "walk.bvh");
  return file.ok() ? std::string() : file.status().message();
}

// ---- an independent BVH forward kinematics, straight from the format's definition ----

Eigen::Matrix3d ChannelRotation(BvhChannel c, double degrees) {
  const int axis = static_cast<int>(c) - 3;
  return Eigen::AngleAxisd(degrees * kPi / 180.0, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

// Global pose of every joint (End Sites included) in the file's frame and units:
// G_root = T(OFFSET + position channels) · ΠR(channel), G_j = G_parent · T(OFFSET) · ΠR(channel).
std::vector<Pose<double>> BvhPoses(const BvhFile& file, size_t frame) {
  std::vector<Pose<double>> poses(file.joints.size());
  const double* row = file.values.data() + frame * file.channel_count();
  size_t col = 0;
  for (size_t j = 0; j < file.joints.size(); ++j) {
    const BvhJoint& joint = file.joints[j];
    Eigen::Vector3d t = joint.offset;
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    for (BvhChannel c : joint.channels) {
      const double v = row[col++];
      if (static_cast<int>(c) < 3) {
        t[static_cast<int>(c)] += v;
      } else {
        R = R * ChannelRotation(c, v);
      }
    }
    Pose<double>& pose = poses[j];
    if (joint.parent < 0) {
      pose.R = R;
      pose.p = t;
    } else {
      const Pose<double>& parent = poses[static_cast<size_t>(joint.parent)];
      pose.R = parent.R * R;
      pose.p = parent.p + parent.R * t;
    }
  }
  return poses;
}

std::array<Eigen::Vector3d, 3> Axes(const char* order) {
  std::array<Eigen::Vector3d, 3> axes;
  for (int k = 0; k < 3; ++k) axes[static_cast<size_t>(k)] = Eigen::Vector3d::Unit(order[k] - 'X');
  return axes;
}

constexpr const char* kOrders[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};

// A chain with one joint per Tait-Bryan order (the root ZYX with positions), random angles.
std::string AllOrdersText(int frames, uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> outer(-179.0, 179.0), middle(-84.0, 84.0),
      pos(-50.0, 50.0);
  std::string s =
      "HIERARCHY\nROOT root\n{\n\tOFFSET 1.5 -2.25 3\n\tCHANNELS 6 Zposition Xposition Yposition "
      "Zrotation Yrotation Xrotation\n";
  std::string close = "}\n";
  for (int k = 0; k < 6; ++k) {
    const std::string o = kOrders[k];
    s += "JOINT j" + o + "\n{\n\tOFFSET " + std::to_string(3 + k) + " " + std::to_string(-1 - k) +
         " 2.5\n";
    s += "\tCHANNELS 3 " + std::string(1, o[0]) + "rotation " + std::string(1, o[1]) + "rotation " +
         std::string(1, o[2]) + "rotation\n";
    close += "}\n";
  }
  s += "End Site\n{\n\tOFFSET 0 0 7.75\n}\n" + close;
  s += "MOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: 0.01\n";
  for (int f = 0; f < frames; ++f) {
    s += std::to_string(pos(rng)) + " " + std::to_string(pos(rng)) + " " + std::to_string(pos(rng));
    for (int j = 0; j < 7; ++j) {
      s += " " + std::to_string(outer(rng)) + " " + std::to_string(middle(rng)) + " " +
           std::to_string(outer(rng));
    }
    s += "\n";
  }
  return s;
}

// Checks that the character's forward kinematics is the BVH's, turned Y-up → Z-up and scaled.
void ExpectSameKinematics(const BvhFile& file, const Motion& character, double scale) {
  const Eigen::Matrix3d up =
      Eigen::AngleAxisd(kPi / 2.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Kinematics<double> kin;
  for (size_t f = 0; f < file.frame_count(); ++f) {
    const std::vector<Pose<double>> bvh = BvhPoses(file, f);
    ForwardKinematics(*character.model, character.frame(f), kin);
    for (size_t j = 0; j < file.joints.size(); ++j) {
      if (file.joints[j].end_site) continue;
      const int b = character.model->FindBody(file.joints[j].name);
      ASSERT_GE(b, 0) << file.joints[j].name;
      const Pose<double>& pose = kin.body[static_cast<size_t>(b)];
      EXPECT_LT((pose.p - up * bvh[j].p * scale).norm(), 1e-12)
          << "frame " << f << " joint " << file.joints[j].name;
      EXPECT_LT((pose.R - up * bvh[j].R).norm(), 1e-12)
          << "frame " << f << " joint " << file.joints[j].name;
    }
  }
}

// ================================== reading ==================================

TEST(BvhParse, ReadsTheWalkFileExactly) {
  const BvhFile file = ReadWalk();
  ASSERT_EQ(file.joints.size(), static_cast<size_t>(kWalkJoints + 5));
  EXPECT_EQ(file.channel_count(), static_cast<size_t>(kWalkChannels));
  EXPECT_EQ(file.frame_count(), static_cast<size_t>(kWalkFrames));
  EXPECT_EQ(file.frame_time, 0.0333333);
  const BvhJoint& root = file.joints[0];
  EXPECT_EQ(root.name, "Hips");
  EXPECT_EQ(root.parent, -1);
  EXPECT_EQ(root.offset, Eigen::Vector3d(0.0, 4.5, 0.0));
  EXPECT_EQ(root.channels,
            (std::vector<BvhChannel>{BvhChannel::kXposition, BvhChannel::kYposition,
                                     BvhChannel::kZposition, BvhChannel::kZrotation,
                                     BvhChannel::kYrotation, BvhChannel::kXrotation}));
  EXPECT_EQ(file.joints[1].name, "Spine");
  EXPECT_EQ(file.joints[4].name, "Head");
  EXPECT_EQ(file.joints[5].name, "Head_end");
  EXPECT_TRUE(file.joints[5].end_site);
  EXPECT_EQ(file.joints[5].parent, 4);
  EXPECT_EQ(file.joints[5].offset, Eigen::Vector3d(0.0, 17.2, 0.0));
  // every value as std::strtod reads the text
  const std::vector<std::string> lines = Lines(WalkText());
  for (int f = 0; f < kWalkFrames; ++f) {
    std::istringstream in(lines[static_cast<size_t>(WalkFrameLine(f + 1) - 1)]);
    std::string token;
    for (int k = 0; k < kWalkChannels; ++k) {
      ASSERT_TRUE(in >> token);
      EXPECT_EQ(Bits(file.values[static_cast<size_t>(f * kWalkChannels + k)]),
                Bits(std::strtod(token.c_str(), nullptr)));
    }
  }
}

TEST(BvhParse, AcceptsGluedBracesCrlfLowercaseChannelsAndFramesWithoutSpace) {
  const std::string text =
      "HIERARCHY\r\nROOT a{\r\nOFFSET 0 +1 -2e0\r\nCHANNELS 3 zrotation XROTATION Yrotation\r\n"
      "End Site{ OFFSET 0 1 0 }}\r\nMOTION\r\nFrames:2\r\nFrame Time: .5\r\n1 2 3\r\n4 5 6\r\n\r\n";
  Result<BvhFile> file = ParseBvh(text, "x.bvh");
  ASSERT_TRUE(file.ok()) << file.status().message();
  EXPECT_EQ(file->joints.size(), 2u);
  EXPECT_EQ(file->joints[0].offset, Eigen::Vector3d(0.0, 1.0, -2.0));
  EXPECT_EQ(file->joints[0].channels,
            (std::vector<BvhChannel>{BvhChannel::kZrotation, BvhChannel::kXrotation,
                                     BvhChannel::kYrotation}));
  EXPECT_EQ(file->frame_time, 0.5);
  EXPECT_EQ(file->values, (std::vector<double>{1, 2, 3, 4, 5, 6}));
}

// ================================== writing ==================================

TEST(BvhWrite, ReadWriteReadReproducesEveryValueBitForBit) {
  const BvhFile a = ReadWalk();
  const std::string text = WriteBvhText(a);
  Result<BvhFile> b = ParseBvh(text, "written.bvh");
  ASSERT_TRUE(b.ok()) << b.status().message();
  ASSERT_EQ(b->values.size(), a.values.size());
  for (size_t i = 0; i < a.values.size(); ++i) {
    EXPECT_EQ(b->values[i], a.values[i]);
    EXPECT_EQ(Bits(b->values[i]), Bits(a.values[i])) << i;
  }
  EXPECT_EQ(Bits(b->frame_time), Bits(a.frame_time));
  ASSERT_EQ(b->joints.size(), a.joints.size());
  for (size_t j = 0; j < a.joints.size(); ++j) {
    EXPECT_EQ(b->joints[j].name, a.joints[j].name);
    EXPECT_EQ(b->joints[j].parent, a.joints[j].parent);
    EXPECT_EQ(b->joints[j].end_site, a.joints[j].end_site);
    EXPECT_EQ(b->joints[j].channels, a.joints[j].channels);
    EXPECT_EQ(b->joints[j].offset, a.joints[j].offset);
  }
  EXPECT_EQ(WriteBvhText(b.value()), text);  // the writer is a fixed point
  // the file's own decimals come back as written ("-1.085315", not "-1.0853150000000001")
  EXPECT_THAT(text, HasSubstr("\n-1.085315 87.45 96.220577 "));
}

TEST(BvhWrite, EveryDoubleRoundTripsWithTheFewestDigits) {
  BvhFile file;
  BvhJoint root;
  root.name = "r";
  root.channels = {BvhChannel::kXrotation};
  file.joints.push_back(root);
  std::mt19937_64 rng(7);
  std::vector<double> specials = {0.0,
                                  -0.0,
                                  0.1,
                                  1.0 / 3.0,
                                  1e-300,
                                  4.9e-324,
                                  2.2250738585072014e-308,
                                  1.7976931348623157e308,
                                  -123456789.125,
                                  1e21,
                                  1e-7,
                                  90.0,
                                  100.0};
  for (double x : specials) file.values.push_back(x);
  for (int i = 0; i < 2000; ++i) {
    // random bit patterns, keeping the finite ones
    uint64_t bits = rng();
    double x;
    std::memcpy(&x, &bits, sizeof x);
    if (std::isfinite(x)) file.values.push_back(x);
    file.values.push_back(std::uniform_real_distribution<double>(-360.0, 360.0)(rng));
  }
  file.frame_time = 1.0 / 120.0;
  Result<BvhFile> back = ParseBvh(WriteBvhText(file), "random.bvh");
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->values.size(), file.values.size());
  for (size_t i = 0; i < file.values.size(); ++i)
    EXPECT_EQ(Bits(back->values[i]), Bits(file.values[i])) << i;
  EXPECT_EQ(Bits(back->frame_time), Bits(file.frame_time));
  const std::vector<std::string> lines = Lines(WriteBvhText(file));
  // fewest digits: 0.1 is "0.1", 90 is "90", 1/3 needs 16
  ASSERT_EQ(lines[8], "Frame Time: 0.008333333333333333");
  EXPECT_EQ(lines[9], "0");
  EXPECT_EQ(lines[10], "-0");
  EXPECT_EQ(lines[11], "0.1");
  EXPECT_EQ(lines[12], "0.3333333333333333");
  EXPECT_EQ(lines[19], "1e-07");
  EXPECT_EQ(lines[20], "90");
  EXPECT_EQ(lines[21], "100");
}

TEST(BvhWrite, UsesTheStandardLayoutWithTabs) {
  Result<BvhFile> file = ParseBvh(
      "HIERARCHY ROOT a { OFFSET 1 2 3 CHANNELS 6 Xposition Yposition Zposition Zrotation "
      "Xrotation Yrotation "
      "JOINT b { OFFSET 0 1 0 CHANNELS 3 Xrotation Yrotation Zrotation End Site { OFFSET 0 0.5 0 } "
      "} } "
      "MOTION Frames: 1 Frame Time: 0.04\n1 2 3 4 5 6 7 8 9",
      "layout.bvh");
  // all on one line, the frame is not: the hierarchy tokens are free-form
  ASSERT_TRUE(file.ok()) << file.status().message();
  EXPECT_EQ(
      WriteBvhText(file.value()),
      "HIERARCHY\nROOT a\n{\n\tOFFSET 1 2 3\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation "
      "Xrotation "
      "Yrotation\n\tJOINT b\n\t{\n\t\tOFFSET 0 1 0\n\t\tCHANNELS 3 Xrotation Yrotation Zrotation\n"
      "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 0.5 0\n\t\t}\n\t}\n}\nMOTION\nFrames: 1\nFrame Time: "
      "0.04\n"
      "1 2 3 4 5 6 7 8 9\n");
}

TEST(BvhWrite, WritesAndReadsAFile) {
  const BvhFile a = ReadWalk();
  const std::string path = testing::TempDir() + "/bvh_test_walk.bvh";
  ASSERT_TRUE(WriteBvh(a, path).ok());
  Result<BvhFile> b = ReadBvh(path);
  ASSERT_TRUE(b.ok()) << b.status().message();
  EXPECT_EQ(b->values, a.values);
  std::remove(path.c_str());
  const Status bad = WriteBvh(a, "/nonexistent_dir/x.bvh");
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.message(), HasSubstr("/nonexistent_dir/x.bvh"));
}

// ================================== malformed files ==================================

TEST(BvhErrors, AMissingFileIsNamed) {
  Result<BvhFile> file = ReadBvh("/no/such/walk.bvh");
  ASSERT_FALSE(file.ok());
  EXPECT_THAT(file.status().message(), HasSubstr("cannot open BVH file '/no/such/walk.bvh'"));
}

TEST(BvhErrors, TruncatedBeforeMotionNamesTheLastLine) {
  std::vector<std::string> lines = Lines(WalkText());
  lines.resize(126);  // the hierarchy only
  EXPECT_EQ(
      ParseError(Join(lines)),
      "walk.bvh:126: the file ends after the hierarchy; expected MOTION, Frames: and Frame Time:");
  lines.resize(113);  // up to RightFoot's CHANNELS
  EXPECT_EQ(ParseError(Join(lines)),
            "walk.bvh:113: the file ends inside joint 'RightFoot'; "
            "expected '}' to close the '{' on line 111");
  lines = Lines(WalkText());
  lines.resize(128);  // no Frame Time
  EXPECT_EQ(
      ParseError(Join(lines)),
      "walk.bvh:128: expected 'Frame Time:' after the frame count, found the end of the file");
}

TEST(BvhErrors, FewerFramesThanDeclared) {
  std::vector<std::string> lines = Lines(WalkText());
  lines.resize(static_cast<size_t>(WalkFrameLine(8)));  // 8 of 12 frames
  EXPECT_EQ(ParseError(Join(lines)),
            "walk.bvh:137: the file ends after 8 frames; 'Frames:' on line 128 declares 12");
  lines = Lines(WalkText());
  lines[127] = "Frames: 11";  // more frames than declared
  EXPECT_EQ(ParseError(Join(lines)),
            "walk.bvh:141: 'Frames:' on line 128 declares 11 frames, but more values follow: '" +
                lines[140].substr(0, lines[140].find(' ')) + "'");
}

TEST(BvhErrors, WrongChannelCountInAFrame) {
  std::vector<std::string> lines = Lines(WalkText());
  std::string& frame3 = lines[static_cast<size_t>(WalkFrameLine(3) - 1)];
  const std::string original = frame3;
  frame3 = frame3.substr(0, frame3.rfind(' '));  // drop the last value
  EXPECT_EQ(ParseError(Join(lines)),
            "walk.bvh:132: frame 3 has 65 values, the hierarchy declares 66 channels");
  frame3 = original + " 1.5";
  EXPECT_EQ(ParseError(Join(lines)),
            "walk.bvh:132: frame 3 has 67 values, the hierarchy declares 66 channels");
  // a frame broken over two lines is two wrong frames, reported at the first
  frame3 = original;
  frame3.replace(frame3.find(' ', 40), 1, "\n");
  EXPECT_THAT(ParseError(Join(lines)), HasSubstr("walk.bvh:132: frame 3 has "));
}

TEST(BvhErrors, BadNumbersNameTheLineAndTheToken) {
  std::vector<std::string> lines = Lines(WalkText());
  const std::vector<std::string> original = lines;
  for (const char* bad : {"abc", "1.2.3", "nan", "inf", "-inf", "0x10", "1e", "--1", "1e999"}) {
    lines = original;
    std::string& frame5 = lines[static_cast<size_t>(WalkFrameLine(5) - 1)];
    const size_t space = frame5.find(' ', frame5.find(' ') + 1);  // replace the third value
    frame5.replace(space + 1, frame5.find(' ', space + 1) - space - 1, bad);
    EXPECT_THAT(
        ParseError(Join(lines)),
        HasSubstr("walk.bvh:134: expected value 3 of frame 5 (a finite decimal number), found '" +
                  std::string(bad) + "'"))
        << bad;
  }
  lines = original;
  lines[19] = "\t\t\t\t\tOFFSET 0.00 9.1O 1.80";  // a letter O in Head's OFFSET
  EXPECT_EQ(
      ParseError(Join(lines)),
      "walk.bvh:20: expected OFFSET y of joint 'Head' (a finite decimal number), found '9.1O'");
  lines = original;
  lines[128] = "Frame Time: 1/30";
  EXPECT_THAT(ParseError(Join(lines)),
              HasSubstr("walk.bvh:129: expected the frame time in seconds (a finite "
                        "decimal number), found '1/30'"));
  lines = original;
  lines[127] = "Frames: twelve";
  EXPECT_THAT(ParseError(Join(lines)),
              HasSubstr("walk.bvh:128: expected the frame count after 'Frames:'"));
}

TEST(BvhErrors, ChannelsThatDoNotMatchTheirCountOrAreUnknown) {
  std::vector<std::string> lines = Lines(WalkText());
  const std::vector<std::string> original = lines;
  lines[8] = "\t\tCHANNELS 3 Zrotation Xrotation";  // Spine lists two
  EXPECT_EQ(ParseError(Join(lines)),
            "walk.bvh:9: CHANNELS of joint 'Spine' declares 3 channels but lists 2 (Zrotation "
            "Xrotation)");
  lines[8] = "\t\tCHANNELS 2 Zrotation Xrotation Yrotation";
  EXPECT_EQ(ParseError(Join(lines)),
            "walk.bvh:9: CHANNELS of joint 'Spine' declares 2 channels but lists 3 (Zrotation "
            "Xrotation Yrotation)");
  lines[8] = "\t\tCHANNELS 3 Zrotation Wrotation Yrotation";
  EXPECT_THAT(ParseError(Join(lines)),
              HasSubstr("walk.bvh:9: unknown channel 'Wrotation' in joint 'Spine'; allowed: "
                        "Xposition Yposition Zposition Xrotation Yrotation Zrotation"));
  lines[8] = "\t\tCHANNELS 3 Zrotation Xrotation Zrotation";
  EXPECT_THAT(ParseError(Join(lines)),
              HasSubstr("walk.bvh:9: channel Zrotation is listed twice in joint 'Spine'"));
  lines[8] = "\t\tCHANNELS three Zrotation Xrotation Yrotation";
  EXPECT_THAT(ParseError(Join(lines)),
              HasSubstr("walk.bvh:9: expected the channel count of joint 'Spine' (0 to 6), "
                        "found 'three'"));
}

TEST(BvhErrors, UnbalancedBraces) {
  std::vector<std::string> lines = Lines(WalkText());
  const std::vector<std::string> original = lines;
  lines.erase(lines.begin() + 125);  // the root's closing brace
  EXPECT_EQ(ParseError(Join(lines)),
            "walk.bvh:126: found MOTION inside joint 'Hips'; expected '}' to close the '{' on line "
            "3 (the braces "
            "are unbalanced)");
  lines = original;
  lines.insert(lines.begin() + 126, "}");  // one too many
  EXPECT_EQ(ParseError(Join(lines)),
            "walk.bvh:127: found '}' with no open ROOT or JOINT; the braces are unbalanced");
  lines = original;
  lines[6] = "";  // Spine's opening brace
  EXPECT_EQ(ParseError(Join(lines)), "walk.bvh:8: expected '{' after JOINT Spine, found 'OFFSET'");
}

TEST(BvhErrors, FrameTimeMustBePositive) {
  std::vector<std::string> lines = Lines(WalkText());
  lines[128] = "Frame Time: 0";
  EXPECT_EQ(ParseError(Join(lines)), "walk.bvh:129: Frame Time 0 s is not allowed; it must be > 0");
  lines[128] = "Frame Time: -0.0333";
  EXPECT_EQ(ParseError(Join(lines)),
            "walk.bvh:129: Frame Time -0.0333 s is not allowed; it must be > 0");
}

TEST(BvhErrors, StructureErrors) {
  EXPECT_EQ(ParseError(""),
            "walk.bvh:1: expected HIERARCHY at the start of a BVH file, found the end of the file");
  EXPECT_EQ(ParseError("HIERARCHY\n\nJOINT a"),
            "walk.bvh:3: expected ROOT after HIERARCHY, found 'JOINT'");
  EXPECT_EQ(ParseError("HIERARCHY\nROOT a\n{\nCHANNELS 0\n}"),
            "walk.bvh:4: expected OFFSET as the first entry of joint 'a', found 'CHANNELS'");
  EXPECT_EQ(ParseError("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 0\nSite\n}"),
            "walk.bvh:6: expected JOINT, End Site or '}' in joint 'a', found 'Site'");
}

// ================================== BVH → character ==================================

TEST(BvhToCharacter, TheWalkFileBecomesAValidCharacter) {
  const BvhFile file = ReadWalk();
  Result<Motion> c = BvhToCharacter(file);
  ASSERT_TRUE(c.ok()) << c.status().message();
  CharacterModel model = *c->model;
  ASSERT_TRUE(model.Validate().ok()) << model.Validate().message();
  EXPECT_EQ(model.nq, kWalkChannels);
  EXPECT_EQ(model.bodies.size(), static_cast<size_t>(kWalkJoints));
  EXPECT_EQ(c->frame_count(), static_cast<size_t>(kWalkFrames));
  EXPECT_DOUBLE_EQ(c->fps, 1.0 / 0.0333333);
  // a person-sized mass from the capsules (1.7 m tall, 1000 kg/m³)
  EXPECT_GT(model.TotalMass(), 10.0);
  EXPECT_LT(model.TotalMass(), 200.0);
  for (size_t j = 0, b = 0; j < file.joints.size(); ++j) {
    if (file.joints[j].end_site) continue;
    EXPECT_EQ(model.bodies[b].name, file.joints[j].name);
    EXPECT_EQ(model.bodies[b].joint.name, file.joints[j].name);
    EXPECT_GT(model.bodies[b].mass, 0.0);
    ++b;
  }
  const Body& hips = model.bodies[0];
  EXPECT_EQ(hips.joint.type, JointType::kFreeEuler);
  EXPECT_EQ(hips.joint.axes[0], Eigen::Vector3d::UnitZ());
  EXPECT_EQ(hips.joint.axes[1], Eigen::Vector3d::UnitY());
  EXPECT_EQ(hips.joint.axes[2], Eigen::Vector3d::UnitX());
  const Body& forearm = model.bodies[static_cast<size_t>(model.FindBody("RightForeArm"))];
  EXPECT_EQ(forearm.joint.type, JointType::kEuler3);
  EXPECT_EQ(forearm.joint.axes[0], Eigen::Vector3d::UnitY());  // YZX
  EXPECT_EQ(forearm.joint.axes[1], Eigen::Vector3d::UnitZ());
  EXPECT_EQ(forearm.joint.axes[2], Eigen::Vector3d::UnitX());
  EXPECT_EQ(forearm.offset, Eigen::Vector3d(-27.6, 0.0, 0.0) * 0.01);
  // root coordinates: the file's numbers, scaled, x y z; then the angles in radians
  const double* q0 = c->frame(0);
  EXPECT_EQ(q0[0], file.values[0] * 0.01);
  EXPECT_EQ(q0[1], file.values[1] * 0.01);
  EXPECT_EQ(q0[2], file.values[2] * 0.01);
  EXPECT_DOUBLE_EQ(q0[3], file.values[3] * kPi / 180.0);
  // contact points at the 5 End Site tips and at the 5 chain ends' origins
  EXPECT_EQ(model.contacts.size(), 10u);
  const int toe = model.FindBody("LeftToeBase");
  int toe_contacts = 0;
  for (const ContactPoint& p : model.contacts) {
    if (p.body != toe) continue;
    ++toe_contacts;
    EXPECT_TRUE(p.position.isZero() || p.position.isApprox(Eigen::Vector3d(0.0, 0.0, 0.052)));
    EXPECT_GE(p.radius, 0.02);
  }
  EXPECT_EQ(toe_contacts, 2);
}

TEST(BvhToCharacter, ForwardKinematicsIsTheBvhHierarchyTurnedZUp) {
  const BvhFile file = ReadWalk();
  Result<Motion> c = BvhToCharacter(file);
  ASSERT_TRUE(c.ok()) << c.status().message();
  ExpectSameKinematics(file, c.value(), 0.01);
  // standing: the head is above the hips above the toes, in +z
  Kinematics<double> kin;
  ForwardKinematics(*c->model, c->frame(0), kin);
  const double head = kin.body[static_cast<size_t>(c->model->FindBody("Head"))].p.z();
  const double hips = kin.body[0].p.z();
  const double toe = kin.body[static_cast<size_t>(c->model->FindBody("LeftToeBase"))].p.z();
  EXPECT_GT(head, hips + 0.4);
  EXPECT_GT(hips, toe + 0.6);
}

TEST(BvhToCharacter, AllSixEulerOrdersImportAndExport) {
  Result<BvhFile> file = ParseBvh(AllOrdersText(20, 11), "orders.bvh");
  ASSERT_TRUE(file.ok()) << file.status().message();
  for (bool y_up : {true, false}) {
    BvhImportOptions options;
    options.y_up = y_up;
    options.scale = 0.025;
    Result<Motion> c = BvhToCharacter(file.value(), options);
    ASSERT_TRUE(c.ok()) << c.status().message();
    for (int k = 0; k < 6; ++k) {
      const Body& body = c->model->bodies[static_cast<size_t>(k + 1)];
      EXPECT_EQ(body.joint.axes, Axes(kOrders[k])) << kOrders[k];
    }
    // the root's translation coordinates are x, y, z though the file lists z x y
    EXPECT_EQ(c->q[0], file->values[1] * 0.025);
    EXPECT_EQ(c->q[1], file->values[2] * 0.025);
    EXPECT_EQ(c->q[2], file->values[0] * 0.025);
    if (y_up) ExpectSameKinematics(file.value(), c.value(), 0.025);
    Result<BvhFile> back = CharacterToBvh(c.value(), options);
    ASSERT_TRUE(back.ok()) << back.status().message();
    ASSERT_EQ(back->joints.size(), file->joints.size());
    for (size_t j = 1; j < file->joints.size(); ++j)
      EXPECT_EQ(back->joints[j].channels, file->joints[j].channels);
    ASSERT_EQ(back->values.size(), file->values.size());
    // the root's positions come back in x y z order
    for (size_t f = 0; f < file->frame_count(); ++f) {
      const double* a = file->values.data() + f * file->channel_count();
      const double* b = back->values.data() + f * back->channel_count();
      EXPECT_NEAR(b[0], a[1], 1e-9);
      EXPECT_NEAR(b[1], a[2], 1e-9);
      EXPECT_NEAR(b[2], a[0], 1e-9);
      for (size_t k = 3; k < file->channel_count(); ++k) EXPECT_NEAR(b[k], a[k], 1e-9) << k;
    }
  }
}

TEST(BvhToCharacter, OneRotationIsRevoluteNoneIsFixed) {
  Result<BvhFile> file = ParseBvh(
      "HIERARCHY\nROOT base\n{\n\tOFFSET 0 0 0\n\tCHANNELS 0\n\tJOINT hinge\n\t{\n\t\tOFFSET 0 10 "
      "0\n"
      "\t\tCHANNELS 1 Yrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 20 0\n\t\t}\n\t}\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.5\n30\n-45.5\n",
      "hinge.bvh");
  ASSERT_TRUE(file.ok()) << file.status().message();
  Result<Motion> c = BvhToCharacter(file.value());
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(c->model->bodies[0].joint.type, JointType::kFixed);
  EXPECT_EQ(c->model->bodies[1].joint.type, JointType::kRevolute);
  EXPECT_EQ(c->model->bodies[1].joint.axis, Eigen::Vector3d::UnitY());
  EXPECT_EQ(c->model->nq, 1);
  EXPECT_DOUBLE_EQ(c->q[1], -45.5 * kPi / 180.0);
  ExpectSameKinematics(file.value(), c.value(), 0.01);
  Result<BvhFile> back = CharacterToBvh(c.value());
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->joints[1].channels, std::vector<BvhChannel>{BvhChannel::kYrotation});
  EXPECT_TRUE(back->joints[0].channels.empty());
  EXPECT_NEAR(back->values[1], -45.5, 1e-12);
  EXPECT_NEAR(back->joints[2].offset.y(), 20.0, 1e-12);
}

TEST(BvhToCharacter, RefusesChannelSetsNoJointHasAndNamesTheJoint) {
  const std::string head =
      "HIERARCHY\nROOT root\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\n\tJOINT elbow\n\t{\n\t\tOFFSET 0 10 0\n\t\tCHANNELS ";
  const std::string tail =
      "\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 5 0\n\t\t}\n\t}\n}\nMOTION\nFrames: 0\nFrame Time: "
      "0.1\n";
  for (const std::string& channels :
       {std::string("2 Zrotation Xrotation"),
        std::string("6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"),
        std::string("1 Xposition")}) {
    Result<BvhFile> file = ParseBvh(head + channels + tail, "bad.bvh");
    ASSERT_TRUE(file.ok()) << file.status().message();
    Result<Motion> c = BvhToCharacter(file.value());
    ASSERT_FALSE(c.ok()) << channels;
    EXPECT_THAT(c.status().message(),
                HasSubstr("BVH joint 'elbow': channels " + channels.substr(2) +
                          " cannot become a joint; allowed: none (fixed), one rotation"));
  }
}

TEST(BvhToCharacter, ABodyWithOnlyAZeroLengthBoneStillHasMass) {
  Result<BvhFile> file = ParseBvh(
      "HIERARCHY\nROOT root\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\tJOINT tip\n\t{\n\t\tOFFSET 0 0 0\n\t\tCHANNELS 0\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 0 "
      "0\n\t\t}\n\t}\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3\n",
      "point.bvh");
  ASSERT_TRUE(file.ok()) << file.status().message();
  Result<Motion> c = BvhToCharacter(file.value());
  ASSERT_TRUE(c.ok()) << c.status().message();
  for (const Body& body : c->model->bodies) {
    EXPECT_NEAR(body.mass, 1000.0 * 4.0 / 3.0 * kPi * 0.02 * 0.02 * 0.02, 1e-15) << body.name;
    EXPECT_NEAR(body.inertia(0, 0), 0.4 * body.mass * 0.02 * 0.02, 1e-18);
    EXPECT_TRUE(body.com.isZero());
  }
  CharacterModel model = *c->model;
  EXPECT_TRUE(model.Validate().ok()) << model.Validate().message();
}

TEST(BvhToCharacter, CapsuleMassAndInertiaAreTheClosedForm) {
  // one bone of 50 cm along x: a capsule of radius 0.12 × 0.5 = 0.06 m
  Result<BvhFile> file = ParseBvh(
      "HIERARCHY\nROOT r\n{\n\tOFFSET 0 0 0\n\tCHANNELS 0\n\tEnd Site\n\t{\n\t\tOFFSET 50 0 "
      "0\n\t}\n}\n"
      "MOTION\nFrames: 0\nFrame Time: 0.1\n",
      "bone.bvh");
  ASSERT_TRUE(file.ok()) << file.status().message();
  BvhImportOptions options;
  options.y_up = false;
  Result<Motion> c = BvhToCharacter(file.value(), options);
  ASSERT_TRUE(c.ok()) << c.status().message();
  const Body& b = c->model->bodies[0];
  const double r = 0.06, L = 0.5, rho = 1000.0;
  const double mc = rho * kPi * r * r * L, mh = rho * 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_NEAR(b.mass, mc + mh, 1e-12);
  EXPECT_TRUE(b.com.isApprox(Eigen::Vector3d(0.25, 0.0, 0.0)));
  EXPECT_NEAR(b.inertia(0, 0), mc * r * r / 2 + mh * 2 * r * r / 5, 1e-14);
  EXPECT_NEAR(b.inertia(1, 1),
              mc * (L * L / 12 + r * r / 4) + mh * (2 * r * r / 5 + L * L / 4 + 3 * L * r / 8),
              1e-14);
  EXPECT_NEAR(b.inertia(2, 2), b.inertia(1, 1), 1e-15);
  ASSERT_EQ(b.shapes.size(), 1u);
  EXPECT_EQ(b.shapes[0].kind, BodyShape::Kind::kCapsule);
  EXPECT_NEAR(b.shapes[0].radius, r, 1e-15);
}

TEST(BvhToCharacter, RefusesBadOptions) {
  const BvhFile file = ReadWalk();
  BvhImportOptions options;
  options.scale = 0.0;
  Result<Motion> c = BvhToCharacter(file, options);
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.status().message(), HasSubstr("scale 0 is not allowed; it must be > 0"));
  options = {};
  options.density = -1.0;
  c = BvhToCharacter(file, options);
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.status().message(), HasSubstr("density -1 kg/m³ is not allowed"));
}

// ================================== character → BVH ==================================

TEST(CharacterToBvh, InvertsBvhToCharacter) {
  const BvhFile file = ReadWalk();
  Result<Motion> c = BvhToCharacter(file);
  ASSERT_TRUE(c.ok()) << c.status().message();
  Result<BvhFile> back = CharacterToBvh(c.value());
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->joints.size(), file.joints.size());
  for (size_t j = 0; j < file.joints.size(); ++j) {
    EXPECT_EQ(back->joints[j].name, file.joints[j].name);
    EXPECT_EQ(back->joints[j].parent, file.joints[j].parent);
    EXPECT_EQ(back->joints[j].end_site, file.joints[j].end_site);
    EXPECT_EQ(back->joints[j].channels, file.joints[j].channels) << file.joints[j].name;
    EXPECT_LT((back->joints[j].offset - file.joints[j].offset).norm(), 1e-9) << file.joints[j].name;
  }
  EXPECT_NEAR(back->frame_time, file.frame_time, 1e-15);
  ASSERT_EQ(back->values.size(), file.values.size());
  for (size_t i = 0; i < file.values.size(); ++i)
    EXPECT_NEAR(back->values[i], file.values[i], 1e-9) << i;
  // and its text reads back as the same skeleton
  Result<BvhFile> again = ParseBvh(WriteBvhText(back.value()), "exported.bvh");
  ASSERT_TRUE(again.ok()) << again.status().message();
  EXPECT_EQ(again->values, back->values);
}

TEST(CharacterToBvh, FoldsABodyOrientationIntoTheAngles) {
  // an euler3 body with a turned rest frame still exports: its angles are re-solved
  Result<Motion> c = BvhToCharacter(ReadWalk());
  ASSERT_TRUE(c.ok());
  Motion turned = c.value();
  auto turned_model = std::make_shared<CharacterModel>(*turned.model);
  const int neck = turned_model->FindBody("Neck");
  turned_model->bodies[static_cast<size_t>(neck)].orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  ASSERT_TRUE(turned_model->Validate().ok());
  turned.model = turned_model;
  Result<BvhFile> file = CharacterToBvh(turned);
  ASSERT_TRUE(file.ok()) << file.status().message();
  Result<Motion> again = BvhToCharacter(file.value());
  ASSERT_TRUE(again.ok());
  Kinematics<double> a, b;
  for (size_t f = 0; f < turned.frame_count(); ++f) {
    ForwardKinematics(*turned.model, turned.frame(f), a);
    ForwardKinematics(*again->model, again->frame(f), b);
    for (size_t k = 0; k < a.body.size(); ++k) {
      EXPECT_LT((a.body[k].p - b.body[k].p).norm(), 1e-12);
      EXPECT_LT((a.body[k].R - b.body[k].R).norm(), 1e-12);
    }
  }
}

TEST(CharacterToBvh, RefusesJointsBvhCannotHold) {
  Result<Motion> c = BvhToCharacter(ReadWalk());
  ASSERT_TRUE(c.ok());
  const Motion q = ToQuaternionJoints(c.value());
  Result<BvhFile> file = CharacterToBvh(q);
  ASSERT_FALSE(file.ok());
  EXPECT_THAT(file.status().message(),
              HasSubstr("body 'Hips', joint 'Hips' (free): BVH has no free joint; allowed: "
                        "fixed, revolute, euler3, free_euler"));
  Motion bad = c.value();
  auto bad_model = std::make_shared<CharacterModel>(*c->model);
  bad_model->bodies[3].joint.axes[1] = -Eigen::Vector3d::UnitX();
  bad.model = bad_model;
  file = CharacterToBvh(bad);
  ASSERT_FALSE(file.ok());
  EXPECT_THAT(file.status().message(),
              HasSubstr("body 'Neck', joint 'Neck' (euler3): axes[1] (-1, 0, 0) cannot be a "
                        "BVH channel; allowed: exactly (1, 0, 0), (0, 1, 0) or (0, 0, 1)"));
  bad_model = std::make_shared<CharacterModel>(*c->model);
  bad_model->bodies[3].joint.type = JointType::kRevolute;
  bad_model->bodies[3].joint.axis = Eigen::Vector3d(1, 1, 0).normalized();
  bad_model->Finalize();
  bad.model = bad_model;
  bad.q.assign(static_cast<size_t>(bad_model->nq), 0.0);
  file = CharacterToBvh(bad);
  ASSERT_FALSE(file.ok());
  EXPECT_THAT(file.status().message(),
              HasSubstr("joint 'Neck' (revolute): axis (0.707107, 0.707107, 0) cannot be a "
                        "BVH channel"));
}

// ================================== Euler ↔ quaternion ==================================

TEST(BvhEulerQuaternion, RoundTripInAllSixOrdersWithin1e12) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> outer(-kPi, kPi), middle(-(kPi / 2 - 0.1), kPi / 2 - 0.1);
  for (const char* order : kOrders) {
    const auto axes = Axes(order);
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d angles(outer(rng), middle(rng), outer(rng));
      const Eigen::Quaterniond q = EulerToQuaternion(axes, angles);
      // the quaternion is the product of the three axis rotations, in order
      const Eigen::Matrix3d R = Eigen::AngleAxisd(angles[0], axes[0]).toRotationMatrix() *
                                Eigen::AngleAxisd(angles[1], axes[1]).toRotationMatrix() *
                                Eigen::AngleAxisd(angles[2], axes[2]).toRotationMatrix();
      ASSERT_LT((q.toRotationMatrix() - R).norm(), 1e-14) << order;
      const Eigen::Vector3d back = QuaternionToEulerPrincipal(axes, q);
      ASSERT_LT((back - angles).cwiseAbs().maxCoeff(), 1e-12)
          << order << " " << angles.transpose() << " → " << back.transpose();
      // the other sign of the quaternion is the same rotation
      const Eigen::Quaterniond neg(-q.w(), -q.x(), -q.y(), -q.z());
      ASSERT_LT((QuaternionToEulerPrincipal(axes, neg) - angles).cwiseAbs().maxCoeff(), 1e-12);
      // a hint near the angles (a previous frame) finds them too
      const Eigen::Vector3d hint =
          angles + Eigen::Vector3d(outer(rng), outer(rng), outer(rng)) * 0.1;
      ASSERT_LT((QuaternionToEuler(axes, q, hint) - angles).cwiseAbs().maxCoeff(), 1e-12) << order;
    }
  }
}

TEST(BvhEulerQuaternion, TheHintPicksTheBranchAndTheWrap) {
  const auto axes = Axes("ZXY");
  const Eigen::Vector3d a(0.4, 0.3, -2.9);
  const Eigen::Quaterniond q = EulerToQuaternion(axes, a);
  // the other branch: (a0 + π, π − a1, a2 + π) gives the same rotation
  const Eigen::Vector3d other(a[0] + kPi, kPi - a[1], a[2] + kPi);
  EXPECT_LT((EulerToQuaternion(axes, other).toRotationMatrix() - q.toRotationMatrix()).norm(),
            1e-14);
  EXPECT_LT((QuaternionToEuler(axes, q, other + Eigen::Vector3d::Constant(0.1)) - other).norm(),
            1e-12);
  // a motion that has turned past π stays continuous: the 2π wrap nearest the hint
  const Eigen::Vector3d wrapped(a[0], a[1], a[2] + 2 * kPi);
  EXPECT_LT((QuaternionToEuler(axes, q, Eigen::Vector3d(0.4, 0.3, 3.3)) - wrapped).norm(), 1e-12);
}

TEST(BvhEulerQuaternion, GimbalLockStillGivesTheRotation) {
  for (const char* order : kOrders) {
    const auto axes = Axes(order);
    for (double middle : {kPi / 2, -kPi / 2}) {
      const Eigen::Quaterniond q = EulerToQuaternion(axes, Eigen::Vector3d(0.7, middle, -0.2));
      const Eigen::Vector3d back = QuaternionToEuler(axes, q, Eigen::Vector3d(0.5, 0.0, 0.0));
      EXPECT_LT((EulerToQuaternion(axes, back).toRotationMatrix() - q.toRotationMatrix()).norm(),
                1e-7)
          << order;
      EXPECT_NEAR(back[0], 0.5, 1e-12) << order;  // the free angle follows the hint
      const Eigen::Vector3d principal = QuaternionToEulerPrincipal(axes, q);
      EXPECT_LT(
          (EulerToQuaternion(axes, principal).toRotationMatrix() - q.toRotationMatrix()).norm(),
          1e-7);
      EXPECT_EQ(principal[0], 0.0);
    }
  }
}

TEST(BvhEulerQuaternion, AxesThatAreNotOrthonormalGiveNaN) {
  const std::array<Eigen::Vector3d, 3> zxz{Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(),
                                           Eigen::Vector3d::UnitZ()};
  EXPECT_TRUE(QuaternionToEuler(zxz, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero())
                  .array()
                  .isNaN()
                  .all());
  EXPECT_TRUE(
      QuaternionToEulerPrincipal(zxz, Eigen::Quaterniond::Identity()).array().isNaN().all());
  // signed axes are fine: −x, z, y
  const std::array<Eigen::Vector3d, 3> signed_axes{
      -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY()};
  const Eigen::Vector3d a(1.0, -0.5, 2.0);
  EXPECT_LT(
      (QuaternionToEuler(signed_axes, EulerToQuaternion(signed_axes, a), Eigen::Vector3d::Zero()) -
       a)
          .norm(),
      1e-12);
}

TEST(BvhQuaternionJoints, ForwardKinematicsAgreesWithTheEulerModel) {
  for (const std::string& text : {WalkText(), AllOrdersText(30, 5)}) {
    Result<BvhFile> file = ParseBvh(text, "f.bvh");
    ASSERT_TRUE(file.ok());
    Result<Motion> e = BvhToCharacter(file.value());
    ASSERT_TRUE(e.ok());
    const Motion q = ToQuaternionJoints(e.value());
    CharacterModel qm = *q.model;
    ASSERT_TRUE(qm.Validate().ok()) << qm.Validate().message();
    EXPECT_EQ(qm.bodies[0].joint.type, JointType::kFree);
    EXPECT_EQ(qm.bodies[1].joint.type, JointType::kBall);
    EXPECT_EQ(qm.nv, e->model->nv);
    EXPECT_EQ(qm.nq, e->model->nq + 1 + static_cast<int>(qm.bodies.size()) - 1);
    ASSERT_EQ(q.frame_count(), e->frame_count());
    Kinematics<double> ke, kq;
    for (size_t f = 0; f < q.frame_count(); ++f) {
      ForwardKinematics(*e->model, e->frame(f), ke);
      ForwardKinematics(qm, q.frame(f), kq);
      for (size_t b = 0; b < ke.body.size(); ++b) {
        EXPECT_LT((ke.body[b].p - kq.body[b].p).norm(), 1e-12) << "frame " << f << " body " << b;
        EXPECT_LT((ke.body[b].R - kq.body[b].R).norm(), 1e-12) << "frame " << f << " body " << b;
      }
    }
  }
}

TEST(BvhQuaternionJoints, BackToEulerRecoversTheAnglesWithin1e12) {
  // the walk: a continuous motion within the principal ranges comes back as it was
  {
    Result<Motion> e = BvhToCharacter(ReadWalk());
    ASSERT_TRUE(e.ok());
    const Motion q = ToQuaternionJoints(e.value());
    const Motion back = ToEulerJoints(q, e->model);
    EXPECT_EQ(back.fps, e->fps);
    ASSERT_EQ(back.q.size(), e->q.size());
    for (size_t i = 0; i < back.q.size(); ++i) EXPECT_NEAR(back.q[i], e->q[i], 1e-12) << i;
  }
  // random poses in all six orders (outer angles within ±179°, middle within ±84°), each one
  // converted alone so its hint is zero
  Result<BvhFile> file = ParseBvh(AllOrdersText(200, 9), "orders.bvh");
  ASSERT_TRUE(file.ok());
  Result<Motion> e = BvhToCharacter(file.value());
  ASSERT_TRUE(e.ok());
  const size_t nq = static_cast<size_t>(e->model->nq);
  for (size_t f = 0; f < e->frame_count(); ++f) {
    Motion one(e->model, e->fps);
    one.q.assign(e->q.begin() + static_cast<long>(f * nq),
                 e->q.begin() + static_cast<long>((f + 1) * nq));
    const Motion q = ToQuaternionJoints(one);
    const Motion back = ToEulerJoints(q, e->model);
    for (size_t i = 0; i < nq; ++i)
      EXPECT_NEAR(back.q[i], one.q[i], 1e-12) << "frame " << f << " " << i;
  }
}

TEST(BvhQuaternionJoints, BackToEulerOfJumpyFramesStillGivesTheSamePoses) {
  // unrelated poses frame after frame: each is the branch nearest the one before, still the pose
  Result<BvhFile> file = ParseBvh(AllOrdersText(50, 13), "orders.bvh");
  ASSERT_TRUE(file.ok());
  Result<Motion> e = BvhToCharacter(file.value());
  ASSERT_TRUE(e.ok());
  const Motion q = ToQuaternionJoints(e.value());
  const Motion back = ToEulerJoints(q, e->model);
  Kinematics<double> a, b;
  for (size_t f = 0; f < e->frame_count(); ++f) {
    ForwardKinematics(*e->model, e->frame(f), a);
    ForwardKinematics(*e->model, back.q.data() + f * static_cast<size_t>(e->model->nq), b);
    for (size_t k = 0; k < a.body.size(); ++k) {
      EXPECT_LT((a.body[k].p - b.body[k].p).norm(), 1e-12);
      EXPECT_LT((a.body[k].R - b.body[k].R).norm(), 1e-12);
    }
  }
}

TEST(BvhQuaternionJoints, ContinuousMotionStaysContinuousPastPi) {
  // one joint turning steadily through ±π about its first axis: the Euler angle keeps growing
  Result<BvhFile> file = ParseBvh(
      "HIERARCHY\nROOT r\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Yrotation Xrotation Zrotation\n"
      "\tEnd Site\n\t{\n\t\tOFFSET 0 10 0\n\t}\n}\nMOTION\nFrames: 0\nFrame Time: 0.1\n",
      "spin.bvh");
  ASSERT_TRUE(file.ok());
  Result<Motion> e = BvhToCharacter(file.value());
  ASSERT_TRUE(e.ok());
  for (int f = 0; f < 50; ++f) {
    e->q.insert(e->q.end(), {0.2 * f, 0.3, -0.1 * f});
  }
  const Motion q = ToQuaternionJoints(e.value());
  const Motion back = ToEulerJoints(q, e->model);
  for (size_t i = 0; i < back.q.size(); ++i) EXPECT_NEAR(back.q[i], e->q[i], 1e-12) << i;
}

// ================================== LoadCharacter ==================================

class NullHost final : public Host {
 public:
  void Log(LogLevel, std::string_view) override {}
  GeometryService& Geometry() override { std::abort(); }
  uint64_t Seed() const override { return 0; }
  const std::string& Name() const override { return name_; }
  Object* Lookup(const ObjectRef&) override { return nullptr; }
  glm::dvec3 Gravity() const override { return {}; }
  double TimeStep() const override { return 0.0; }

 private:
  std::string name_ = "test";
};

TEST(LoadCharacterBvh, LoadsABvhFile) {
  NullHost host;
  Result<CharacterModel> model = LoadCharacter(host, DataPath("walk_small.bvh"));
  ASSERT_TRUE(model.ok()) << model.status().message();
  EXPECT_EQ(model->name, "walk_small");
  EXPECT_EQ(model->source, DataPath("walk_small.bvh"));
  EXPECT_EQ(model->nq, kWalkChannels);
}

TEST(LoadCharacterBvh, AMissingFileNamesThePath) {
  NullHost host;
  Result<CharacterModel> model = LoadCharacter(host, "/no/such/dance.bvh");
  ASSERT_FALSE(model.ok());
  EXPECT_THAT(model.status().message(), HasSubstr("cannot open BVH file '/no/such/dance.bvh'"));
  model = LoadCharacter(host, "/no/such/robot.xml");
  ASSERT_FALSE(model.ok());
  EXPECT_THAT(model.status().message(), HasSubstr("'/no/such/robot.xml'"));
}

TEST(LoadCharacterBvh, AnUnknownNameListsTheBuiltInsAndTheFileTypes) {
  NullHost host;
  Result<CharacterModel> model = LoadCharacter(host, "humanoid");
  ASSERT_FALSE(model.ok());
  std::string names;
  for (const std::string& n : BuiltinCharacterNames()) names += (names.empty() ? "" : ", ") + n;
  EXPECT_EQ(model.status().message(), "model 'humanoid' is neither a built-in character (" + names +
                                          ") nor a file ending in .bvh, .xml or .mjcf");
}

TEST(LoadCharacterBvh, ABuiltInNameGivesTheBuiltIn) {
  NullHost host;
  for (const std::string& n : BuiltinCharacterNames()) {
    Result<CharacterModel> model = LoadCharacter(host, n);
    ASSERT_TRUE(model.ok()) << n << ": " << model.status().message();
    EXPECT_EQ(model->nq, BuiltinCharacter(n)->nq);
  }
}

}  // namespace
}  // namespace choreo::sdk
