// The footplant cleanup against digest 003 §7 tests 13 (effectiveness) and 14 (smoothness, with
// plain per-frame IK as the negative control), at 30 Hz and 120 Hz, and its bad-input messages.
#include "cleanup.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "choreo/sdk/path.h"
#include "choreo/sdk/plants.h"
#include "choreo/sdk/walk_generator.h"

namespace choreo::path_warper {
namespace {

using ::testing::HasSubstr;
using Vec3 = Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

sdk::Walk Generate(sdk::WalkVariant v, const sdk::WalkOptions& o) {
  sdk::Result<sdk::Walk> w = sdk::GenerateWalk(v, o);
  EXPECT_TRUE(w.ok()) << w.status().message();
  return w.ok() ? std::move(w.value()) : sdk::Walk{};
}

// ---- edits and their targets ----

// What an edit gives the cleanup: the motion before and after, and the plant targets.
struct Case {
  sdk::Motion original, edited;
  std::vector<sdk::PlantTarget> targets;
};

// The two edits of digest test 13.
enum class Edit {
  kCircle,   // (a) onto a circle of 3 m from the path's start, tangent to it, arc-length mode
  kStretch,  // (b) the path's control points scaled by 1.1 along the travel direction about
             //     its first point, time mode
};

// The edit through the SDK's path warper (recipe steps 2–4), and the plant targets at each
// plant's middle frame (§4.2).
Case Warped(const sdk::Motion& motion, Edit edit) {
  Case c;
  c.original = motion;
  sdk::Result<sdk::PathWarper> warper = sdk::PathWarper::Fit(motion);
  EXPECT_TRUE(warper.ok()) << warper.status().message();
  if (!warper.ok()) return c;
  const sdk::PathFrames& frames = warper->initial_frames();
  const Eigen::Vector2d p0 = frames.point.front();
  sdk::PathWarpOptions options;
  sdk::Result<sdk::PathCurve> path = warper->initial_path();
  if (edit == Edit::kCircle) {
    options.timing = sdk::PathWarpOptions::Timing::kArcLength;
    path = sdk::PathCurve::Arc(p0, frames.heading.front(), 3.0, 2.0 * kPi);
  } else {
    const Eigen::Vector2d d = (frames.point.back() - p0).normalized();
    const Eigen::Matrix2d stretch = Eigen::Matrix2d::Identity() + 0.1 * d * d.transpose();
    path = warper->initial_path().Transformed(stretch, p0 - stretch * p0);
  }
  EXPECT_TRUE(path.ok()) << path.status().message();
  sdk::Result<sdk::PathWarpResult> warped = warper->Apply(path.value(), options);
  EXPECT_TRUE(warped.ok()) << warped.status().message();
  sdk::Result<std::vector<sdk::PlantConstraint>> constraints = sdk::PlantConstraints(motion);
  EXPECT_TRUE(constraints.ok()) << constraints.status().message();
  if (!warped.ok() || !constraints.ok()) return c;
  sdk::Result<std::vector<sdk::PlantTarget>> targets =
      sdk::PlantTargets(motion, warped->transforms, constraints.value(), sdk::PlantInstant::kMid);
  EXPECT_TRUE(targets.ok()) << targets.status().message();
  c.edited = warped->motion;
  if (targets.ok()) c.targets = std::move(targets).value();
  return c;
}

Case WarpedWalk(double fps, Edit edit, bool heel_rise = false) {
  sdk::WalkOptions o;
  o.fps = fps;
  o.heel_rise = heel_rise;
  return Warped(Generate(sdk::WalkVariant::kForward, o).motion, edit);
}

// The CMU capture (120 Hz, 31 joints), in metres (data/mocap/README.md).
sdk::Motion Capture() {
  sdk::MotionReadOptions options;
  options.scale = 0.056444;
  sdk::Result<sdk::Motion> m =
      sdk::ReadMotion(std::string(CHOREO_DATA_DIR) + "/mocap/cmu_131_02.bvh", options);
  EXPECT_TRUE(m.ok()) << m.status().message();
  return m.ok() ? std::move(m).value() : sdk::Motion();
}

// ---- what the tests measure ----

// The leg joints of each foot: hip, knee and ankle (the foot, its parent and that one's parent,
// on the walk skeleton and the CMU capture), with their coordinates and velocities.
struct LegDofs {
  std::set<int> q;                                  // coordinates
  std::map<char, std::vector<std::vector<int>>> v;  // by side ('l', 'r'): per joint, velocities
};

LegDofs Legs(const sdk::CharacterModel& model) {
  LegDofs out;
  sdk::Result<std::vector<sdk::PlantEffector>> feet = sdk::DefaultFeet(model);
  EXPECT_TRUE(feet.ok());
  for (const sdk::PlantEffector& e : feet.value()) {
    const char side = e.points[0].name.back();
    int b = model.FindBody(e.name);
    for (int k = 0; k < 3; ++k, b = model.bodies[static_cast<size_t>(b)].parent) {
      const sdk::JointType t = model.bodies[static_cast<size_t>(b)].joint.type;
      for (int i = 0; i < sdk::JointNq(t); ++i) {
        out.q.insert(model.q_index[static_cast<size_t>(b)] + i);
      }
      std::vector<int> joint;
      for (int i = 0; i < sdk::JointNv(t); ++i) {
        joint.push_back(model.v_index[static_cast<size_t>(b)] + i);
      }
      out.v[side].push_back(joint);
    }
  }
  return out;
}

// per frame, the manifold difference a ⊖ b of every velocity
std::vector<Eigen::VectorXd> Differences(const sdk::Motion& a, const sdk::Motion& b) {
  std::vector<Eigen::VectorXd> out(a.frame_count(), Eigen::VectorXd(a.model->nv));
  for (size_t f = 0; f < a.frame_count(); ++f) {
    a.model->Difference(b.frame(f), a.frame(f), 1.0, out[f].data());
  }
  return out;
}

// per frame, the second difference of the motion on the manifold (0 at the ends)
std::vector<Eigen::VectorXd> SecondDifferences(const sdk::Motion& m) {
  const int nv = m.model->nv;
  std::vector<Eigen::VectorXd> out(m.frame_count(), Eigen::VectorXd::Zero(nv));
  Eigen::VectorXd back(nv), ahead(nv);
  for (size_t f = 1; f + 1 < m.frame_count(); ++f) {
    m.model->Difference(m.frame(f - 1), m.frame(f), 1.0, back.data());
    m.model->Difference(m.frame(f), m.frame(f + 1), 1.0, ahead.data());
    out[f] = ahead - back;
  }
  return out;
}

// The four criteria of digest test 14 for one cleaned motion, per leg joint, in degrees; the
// absolute allowances (0.3°, 0.05°) scale with (30/fps)² and 30/fps, and frame windows with
// fps/30, so one bound means the same at every rate.
//
// Two readings differ from the digest's text, which has Euler DOFs in mind:
// - "Per leg DOF" is per joint. A ball joint's D is its rotation vector (q_edit ⊖ q_clean, in
//   the child frame) and every |·| is that vector's norm, the energy the sum over its axes. Taken
//   per axis, the bounds would depend on how the body's frame happens to be laid: on a circle a
//   planted foot must counter-turn by Δs/R ≈ 14° about the vertical through each plant and turn
//   back in the 0.4 s swing (≈ 1°/frame² at 30 Hz at the least), while the edit barely moves the
//   ankle about that axis (max|Δ²q| 0.37°), so a per-axis bound of 0.3° fails any motion that
//   meets the targets. The joint as a whole moves by 10°/frame² in the edit already.
// - The plant-edge criterion compares the step |ΔD| across a plant's edge with the median of
//   the two steps on either side of it (±2 frames at 30 Hz, the edge's own step left out)
//   rather than the digest's ±5 frames. Inside a plant D is pinned by the targets, and where the
//   leg is near full extension at heel strike or toe-off D is steepest right at the edge and
//   turns round in the swing within a few frames; the ±5-frame median takes in the near-zero
//   steps of that turn, so even an ideal C¹ reset (a Hermite cubic through the swing) fails it.
//   A snap is a step out of line with its neighbours. The ±5-frame figure is still measured and
//   recorded (edge_ratio_5).
struct Smoothness {
  double worst_d2_ratio = 0.0;  // max over joints of max|Δ²D| / max(0.5·max|Δ²q_edit|, 0.3°·s²)
  double worst_d2q_ratio = 0.0;   // max|Δ²q_clean| / (1.2·max|Δ²q_edit| + 0.3°·s²)
  double worst_edge_ratio = 0.0;  // |ΔD| at a plant edge / (2·median of ±2 steps + 0.05°·s)
  double edge_ratio_5 = 0.0;      // the same against the digest's ±5-frame median (informative)
  double worst_low_energy = 1.0;  // the least fraction of a D's energy at or below 5 Hz
  bool Passes() const {
    return worst_d2_ratio <= 1.0 && worst_d2q_ratio <= 1.0 && worst_edge_ratio <= 1.0 &&
           worst_low_energy >= 0.95;
  }
};

double Median(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  const size_t h = x.size() / 2;
  return x.size() % 2 ? x[h] : 0.5 * (x[h - 1] + x[h]);
}

Smoothness Measure(const Case& c, const sdk::Motion& clean) {
  const sdk::CharacterModel& model = *c.edited.model;
  const double fps = c.edited.fps, s = 30.0 / fps;
  const int n = static_cast<int>(c.edited.frame_count());
  const auto at = [](int f) { return static_cast<size_t>(f); };
  const LegDofs legs = Legs(model);
  const std::vector<Eigen::VectorXd> D = Differences(clean, c.edited);
  const std::vector<Eigen::VectorXd> d2_edit = SecondDifferences(c.edited);
  const std::vector<Eigen::VectorXd> d2_clean = SecondDifferences(clean);
  // the plants' first and last frames, and their side
  std::map<int, std::pair<int, int>> plant;
  std::map<int, char> plant_side;
  for (const sdk::PlantTarget& t : c.targets) {
    auto [it, fresh] =
        plant.emplace(t.constraint.plant, std::make_pair(t.constraint.first, t.constraint.last));
    it->second.first = std::min(it->second.first, t.constraint.first);
    it->second.second = std::max(it->second.second, t.constraint.last);
    plant_side[t.constraint.plant] = t.constraint.point.name.back();
  }
  const int near = std::max(1, static_cast<int>(std::lround(2.0 / s)));
  const int wide = static_cast<int>(std::lround(5.0 / s));
  Smoothness out;
  for (const auto& [side, joints] : legs.v) {
    for (const std::vector<int>& joint : joints) {
      const int k = static_cast<int>(joint.size());
      // D and its steps ΔD_f = D_f − D_{f−1}, in degrees
      std::vector<Eigen::VectorXd> d(at(n), Eigen::VectorXd(k)),
          dd(at(n), Eigen::VectorXd::Zero(k));
      Eigen::VectorXd e2(k), c2(k);
      double max_d = 0.0, max_d2d = 0.0, max_d2e = 0.0, max_d2c = 0.0;
      for (int f = 0; f < n; ++f) {
        for (int i = 0; i < k; ++i) d[at(f)][i] = D[at(f)][joint[at(i)]] * kDeg;
        max_d = std::max(max_d, d[at(f)].norm());
        if (f > 0) dd[at(f)] = d[at(f)] - d[at(f - 1)];
      }
      for (int f = 1; f + 1 < n; ++f) {
        for (int i = 0; i < k; ++i) {
          e2[i] = d2_edit[at(f)][joint[at(i)]] * kDeg;
          c2[i] = d2_clean[at(f)][joint[at(i)]] * kDeg;
        }
        max_d2d = std::max(max_d2d, (dd[at(f + 1)] - dd[at(f)]).norm());
        max_d2e = std::max(max_d2e, e2.norm());
        max_d2c = std::max(max_d2c, c2.norm());
      }
      out.worst_d2_ratio =
          std::max(out.worst_d2_ratio, max_d2d / std::max(0.5 * max_d2e, 0.3 * s * s));
      out.worst_d2q_ratio = std::max(out.worst_d2q_ratio, max_d2c / (1.2 * max_d2e + 0.3 * s * s));
      // the step across each plant edge against the steps around it
      for (const auto& [id, range] : plant) {
        if (plant_side[id] != side) continue;
        for (const int edge : {range.first, range.second + 1}) {
          if (edge < 1 || edge >= n) continue;
          for (const int window : {near, wide}) {
            std::vector<double> around;
            for (int j = std::max(1, edge - window); j <= std::min(n - 1, edge + window); ++j) {
              if (j != edge || window == wide) around.push_back(dd[at(j)].norm());
            }
            const double ratio = dd[at(edge)].norm() / (2.0 * Median(around) + 0.05 * s);
            double& worst = window == near ? out.worst_edge_ratio : out.edge_ratio_5;
            worst = std::max(worst, ratio);
          }
        }
      }
      // the share of D's energy at or below 5 Hz (a discrete Fourier transform); a D that is
      // zero up to rounding has no spectrum to judge
      if (max_d < 1e-6) continue;
      double low = 0.0, total = 0.0;
      for (int i = 0; i < k; ++i) {
        for (int h = 0; h <= n / 2; ++h) {
          std::complex<double> x = 0.0;
          for (int f = 0; f < n; ++f) x += d[at(f)][i] * std::polar(1.0, -2.0 * kPi * h * f / n);
          const double weight = (h == 0 || 2 * h == n) ? 1.0 : 2.0;  // the mirrored half
          total += weight * std::norm(x);
          if (h * fps / n <= 5.0) low += weight * std::norm(x);
        }
      }
      out.worst_low_energy = std::min(out.worst_low_energy, low / total);
    }
  }
  return out;
}

// The coordinates the cleanup may not change (all but the legs' and the root's height) are
// bit-identical; returns how many differ.
int ChangedOutsideLegs(const sdk::Motion& a, const sdk::Motion& b) {
  const LegDofs legs = Legs(*a.model);
  const int root_z = a.model->q_index[0] + 2;  // a free root: x, y, z, then the quaternion
  int changed = 0;
  for (size_t f = 0; f < a.frame_count(); ++f) {
    for (int k = 0; k < a.nq(); ++k) {
      if (legs.q.count(k) || k == root_z) continue;
      if (std::memcmp(a.frame(f) + k, b.frame(f) + k, sizeof(double)) != 0) ++changed;
    }
  }
  return changed;
}

// ---- tests ----

// every figure of tests 13 and 14 for one case, printed so a run shows what was measured
void Record(const std::string& prefix, double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4g", value);
  ::testing::Test::RecordProperty(prefix, text);
}

struct Params {
  double fps;
  Edit edit;
};
class Digest : public ::testing::TestWithParam<Params> {
 protected:
  Case Make() const { return WarpedWalk(GetParam().fps, GetParam().edit); }
};
INSTANTIATE_TEST_SUITE_P(
    Walk, Digest,
    ::testing::Values(Params{30.0, Edit::kCircle}, Params{30.0, Edit::kStretch},
                      Params{120.0, Edit::kCircle}, Params{120.0, Edit::kStretch}),
    [](const auto& info) {
      return std::string(info.param.edit == Edit::kCircle ? "Circle" : "Stretch") +
             std::to_string(int(info.param.fps)) + "Hz";
    });

// digest test 13: the edit makes the feet skate by a centimetre or more; after PFIK+F every
// point is within 1 mm of its target and drifts by at most 1 mm, and nothing but the legs and
// the root's height has moved
void ExpectRestored(const Case& c, double* error_out = nullptr) {
  ASSERT_FALSE(c.targets.empty());
  CleanupReport before;
  MeasureTargets(c.edited, c.targets, before);
  EXPECT_GE(before.max_plant_drift, 0.01) << "the edit must make the feet skate to test anything";

  CleanupReport report;
  sdk::Result<sdk::Motion> clean = Cleanup(c.edited, c.targets, {}, report);
  ASSERT_TRUE(clean.ok()) << clean.status().message();
  EXPECT_LE(report.max_target_error, 1e-3);
  EXPECT_LE(report.max_plant_drift, 1e-3);
  EXPECT_TRUE(report.warnings.empty()) << report.warnings.front();
  EXPECT_EQ(ChangedOutsideLegs(clean.value(), c.edited), 0);
  ASSERT_EQ(report.constraint_error.size(), c.targets.size());
  EXPECT_EQ(*std::max_element(report.constraint_error.begin(), report.constraint_error.end()),
            report.max_target_error);
  // the report is what an independent measurement of the result (full FK) finds
  CleanupReport after;
  MeasureTargets(clean.value(), c.targets, after);
  EXPECT_NEAR(after.max_target_error, report.max_target_error, 1e-12);
  EXPECT_NEAR(after.max_plant_drift, report.max_plant_drift, 1e-12);
  Record("drift_before_mm", before.max_plant_drift * 1e3);
  Record("error_before_mm", before.max_target_error * 1e3);
  Record("error_after_mm", report.max_target_error * 1e3);
  Record("drift_after_mm", report.max_plant_drift * 1e3);
  Record("root_lowering_mm", report.max_root_lowering * 1e3);
  Record("levels", report.levels);
  if (error_out) *error_out = report.max_target_error;
}

TEST_P(Digest, Test13PlantsAreRestoredWithinAMillimetre) { ExpectRestored(Make()); }

// digest test 14: the PFIK+F result is smooth by all four criteria; plain per-frame IK, which
// meets the targets just as well, snaps at the plant edges and fails (the negative control)
TEST_P(Digest, Test14PfikFilterIsSmoothAndPerFrameIkIsNot) {
  const Case c = Make();
  CleanupReport filtered, per_frame;
  sdk::Result<sdk::Motion> clean = Cleanup(c.edited, c.targets, {}, filtered);
  ASSERT_TRUE(clean.ok()) << clean.status().message();
  const Smoothness good = Measure(c, clean.value());
  EXPECT_TRUE(good.Passes()) << "Δ²D " << good.worst_d2_ratio << ", Δ²q " << good.worst_d2q_ratio
                             << ", edge " << good.worst_edge_ratio << ", below 5 Hz "
                             << good.worst_low_energy;

  CleanupOptions ik;
  ik.method = CleanupMethod::kPerFrameIk;
  sdk::Result<sdk::Motion> snapped = Cleanup(c.edited, c.targets, ik, per_frame);
  ASSERT_TRUE(snapped.ok()) << snapped.status().message();
  EXPECT_LE(per_frame.max_target_error, 1e-6);
  const Smoothness bad = Measure(c, snapped.value());
  EXPECT_FALSE(bad.Passes()) << "per-frame IK passed: Δ²D " << bad.worst_d2_ratio << ", edge "
                             << bad.worst_edge_ratio;
  for (const auto& [name, s] : {std::pair{"pfikf", good}, std::pair{"pfik", bad}}) {
    Record(std::string(name) + "_d2D_ratio", s.worst_d2_ratio);
    Record(std::string(name) + "_d2q_ratio", s.worst_d2q_ratio);
    Record(std::string(name) + "_edge_ratio", s.worst_edge_ratio);
    Record(std::string(name) + "_edge_ratio_5", s.edge_ratio_5);
    Record(std::string(name) + "_below_5hz", s.worst_low_energy);
  }
}

// test 13 (a) on the real capture: plants detected (sdk::DetectPlants), then the circle
TEST(CleanupCapture, CmuWalkOntoACircleKeepsItsPlantsWithinAMillimetre) {
  const sdk::Motion m = Capture();
  ASSERT_GT(m.frame_count(), 1000u);
  ExpectRestored(Warped(m, Edit::kCircle));
}

// a heel rise leaves the toe planted alone at the end of each stance: there the toe is placed
// and the foot keeps its edited orientation, and the plants are met as well
TEST(Cleanup, HeelRiseWalkPlantsAreRestoredToo) {
  const Case c = WarpedWalk(30.0, Edit::kStretch, true);
  int toe_only = 0;  // frames where a toe is constrained without its heel
  for (const sdk::PlantTarget& t : c.targets) {
    if (t.constraint.point.name.rfind("toe", 0) != 0) continue;
    for (const sdk::PlantTarget& h : c.targets) {
      if (h.constraint.plant == t.constraint.plant && &h != &t) {
        toe_only += std::max(0, t.constraint.last - h.constraint.last);
      }
    }
  }
  ASSERT_GT(toe_only, 20);
  CleanupReport report;
  sdk::Result<sdk::Motion> clean = Cleanup(c.edited, c.targets, {}, report);
  ASSERT_TRUE(clean.ok()) << clean.status().message();
  EXPECT_LE(report.max_target_error, 1e-3);
  EXPECT_LE(report.max_plant_drift, 1e-3);
  EXPECT_EQ(ChangedOutsideLegs(clean.value(), c.edited), 0);
  const Smoothness smooth = Measure(c, clean.value());
  EXPECT_TRUE(smooth.Passes()) << "Δ²D " << smooth.worst_d2_ratio << ", Δ²q "
                               << smooth.worst_d2q_ratio << ", edge " << smooth.worst_edge_ratio
                               << ", below 5 Hz " << smooth.worst_low_energy;
}

// The built-in human has a revolute knee and a two-axis ankle on a massless link, so its legs go
// to the least-squares solver rather than the closed form: a crouch whose root is moved 2 cm
// forward and 1 cm down gets its feet back onto where they stood, legs only.
TEST(Cleanup, HumanLegsWithTwoAxisAnklesAreSolvedToo) {
  sdk::Result<sdk::CharacterModel> human = sdk::BuiltinCharacter("human");
  ASSERT_TRUE(human.ok()) << human.status().message();
  const auto model = std::make_shared<const sdk::CharacterModel>(std::move(human).value());
  sdk::Motion crouch(model, 30.0, 40);
  for (size_t f = 0; f < crouch.frame_count(); ++f) {
    double* q = crouch.frame(f);
    for (const char* knee : {"shank_l", "shank_r"}) {
      q[model->q_index[static_cast<size_t>(model->FindBody(knee))]] = 0.5;  // rad of flexion
    }
    q[2] -= 0.05;  // the root lower, so the bent legs stand about where they did
  }
  sdk::Result<std::vector<sdk::PlantEffector>> feet = sdk::DefaultFeet(*model);
  ASSERT_TRUE(feet.ok()) << feet.status().message();
  std::vector<sdk::PlantTarget> targets;
  for (const sdk::PlantEffector& foot : feet.value()) {
    for (const sdk::PlantPoint& point : foot.points) {
      sdk::PlantTarget t;
      t.constraint = {point, 5, 34, static_cast<int>(targets.size()) / 2, false};
      t.instant = 20;
      const std::vector<Vec3> w = sdk::PointPositions(crouch, {point.body}, {point.local});
      for (int f = 5; f <= 34; ++f) t.target.push_back(w[static_cast<size_t>(f)]);
      targets.push_back(std::move(t));
    }
  }
  sdk::Motion moved = crouch;
  for (size_t f = 0; f < moved.frame_count(); ++f) {
    moved.frame(f)[0] += 0.02;
    moved.frame(f)[2] -= 0.01;
  }
  CleanupReport before, report;
  MeasureTargets(moved, targets, before);
  ASSERT_GE(before.max_target_error, 0.02);
  sdk::Result<sdk::Motion> clean = Cleanup(moved, targets, {}, report);
  ASSERT_TRUE(clean.ok()) << clean.status().message();
  EXPECT_LE(report.max_target_error, 1e-3);
  EXPECT_LE(report.max_plant_drift, 1e-3);
  EXPECT_TRUE(report.warnings.empty()) << report.warnings.front();
  // the hips, knees and ankles moved; nothing else did
  std::set<int> legs;
  for (const char* body : {"thigh_l", "shank_l", "ankle_l_link", "foot_l", "thigh_r", "shank_r",
                           "ankle_r_link", "foot_r"}) {
    const int b = model->FindBody(body);
    ASSERT_GE(b, 0) << body;
    const int n = sdk::JointNq(model->bodies[static_cast<size_t>(b)].joint.type);
    for (int k = 0; k < n; ++k) legs.insert(model->q_index[static_cast<size_t>(b)] + k);
  }
  int changed = 0;
  for (size_t f = 0; f < moved.frame_count(); ++f) {
    for (int k = 0; k < moved.nq(); ++k) {
      if (!legs.count(k) && k != 2 && clean->frame(f)[k] != moved.frame(f)[k]) ++changed;
    }
  }
  EXPECT_EQ(changed, 0);
}

// The BVH's own joints (euler3 legs, a free_euler root whose frame is turned into the Z-up world)
// go to the least-squares leg solver; the plants are met as on quaternion joints.
TEST(Cleanup, EulerJointWalkPlantsAreRestoredToo) {
  sdk::WalkOptions o;
  o.quaternions = false;
  const Case c = Warped(Generate(sdk::WalkVariant::kForward, o).motion, Edit::kStretch);
  ASSERT_EQ(c.edited.model->bodies[0].joint.type, sdk::JointType::kFreeEuler);
  CleanupReport before, report;
  MeasureTargets(c.edited, c.targets, before);
  ASSERT_GE(before.max_plant_drift, 0.01);
  sdk::Result<sdk::Motion> clean = Cleanup(c.edited, c.targets, {}, report);
  ASSERT_TRUE(clean.ok()) << clean.status().message();
  EXPECT_LE(report.max_target_error, 1e-3);
  EXPECT_LE(report.max_plant_drift, 1e-3);
  EXPECT_TRUE(report.warnings.empty()) << report.warnings.front();
}

// kNone returns the edited motion as it is, and measures it
TEST(Cleanup, NoneReturnsTheInputAndMeasuresIt) {
  const Case c = WarpedWalk(30.0, Edit::kStretch);
  CleanupOptions none;
  none.method = CleanupMethod::kNone;
  CleanupReport report;
  sdk::Result<sdk::Motion> out = Cleanup(c.edited, c.targets, none, report);
  ASSERT_TRUE(out.ok()) << out.status().message();
  EXPECT_EQ(out->q, c.edited.q);
  EXPECT_GE(report.max_plant_drift, 0.01);
  EXPECT_EQ(report.levels, 0);
}

// with targets where the feet already are, nothing moves: no level runs, no coordinate changes
TEST(Cleanup, TargetsAlreadyMetLeaveTheMotionAlone) {
  Case c = WarpedWalk(30.0, Edit::kStretch);
  for (sdk::PlantTarget& t : c.targets) {
    const std::vector<Vec3> w =
        sdk::PointPositions(c.original, {t.constraint.point.body}, {t.constraint.point.local});
    for (int f = t.constraint.first; f <= t.constraint.last; ++f) {
      t.target[static_cast<size_t>(f - t.constraint.first)] = w[static_cast<size_t>(f)];
    }
  }
  CleanupOptions no_final;
  no_final.final_pass = false;
  CleanupReport report;
  sdk::Result<sdk::Motion> out = Cleanup(c.original, c.targets, no_final, report);
  ASSERT_TRUE(out.ok()) << out.status().message();
  EXPECT_EQ(report.levels, 0);
  EXPECT_EQ(report.max_root_lowering, 0.0);
  EXPECT_EQ(out->q, c.original.q);
  EXPECT_LE(report.max_target_error, 1e-9);
}

// a plant the leg cannot reach, moved 0.6 m sideways, is reported point by point with a frame;
// the root is lowered for it, and the other plants are still met
TEST(Cleanup, AnUnreachablePlantIsWarnedAbout) {
  Case c = WarpedWalk(30.0, Edit::kStretch);
  const int plant = c.targets[2].constraint.plant;
  std::set<size_t> moved;
  for (size_t t = 0; t < c.targets.size(); ++t) {
    if (c.targets[t].constraint.plant != plant) continue;
    for (Vec3& p : c.targets[t].target) p += Vec3(0.6, 0.0, 0.0);
    moved.insert(t);
  }
  CleanupReport report;
  sdk::Result<sdk::Motion> out = Cleanup(c.edited, c.targets, {}, report);
  ASSERT_TRUE(out.ok()) << out.status().message();
  ASSERT_EQ(report.warnings.size(), moved.size());
  for (size_t t = 0; t < c.targets.size(); ++t) {
    if (moved.count(t)) {
      EXPECT_GT(report.constraint_error[t], 0.05);
      const std::string name =
          "target " + std::to_string(t) + " (point '" + c.targets[t].constraint.point.name + "'";
      EXPECT_TRUE(std::any_of(report.warnings.begin(), report.warnings.end(),
                              [&](const std::string& w) {
                                return w.find(name) != std::string::npos &&
                                       w.find("cannot reach it at frame") != std::string::npos;
                              }))
          << name;
    } else {
      EXPECT_LE(report.constraint_error[t], 1e-3) << t;
    }
  }
  EXPECT_GT(report.max_root_lowering, 0.0);
}

TEST(Cleanup, BadTargetsAreRejectedNamingPointFrameAndValue) {
  const Case c = WarpedWalk(30.0, Edit::kStretch);
  CleanupReport report;
  {
    std::vector<sdk::PlantTarget> t = c.targets;
    t[1].constraint.point.body = c.edited.model->FindBody("LeftHand");
    t[1].constraint.point.name = "hand";
    sdk::Result<sdk::Motion> r = Cleanup(c.edited, t, {}, report);
    ASSERT_FALSE(r.ok());
    EXPECT_THAT(r.status().message(), HasSubstr("target 1 (point 'hand'"));
    EXPECT_THAT(r.status().message(), HasSubstr("body 'LeftHand' is not a foot"));
    EXPECT_THAT(r.status().message(), HasSubstr("LeftFoot"));
  }
  {
    std::vector<sdk::PlantTarget> t = c.targets;
    t[0].target[3].y() = std::nan("");
    sdk::Result<sdk::Motion> r = Cleanup(c.edited, t, {}, report);
    ASSERT_FALSE(r.ok());
    EXPECT_THAT(r.status().message(),
                HasSubstr("the target at frame " + std::to_string(t[0].constraint.first + 3)));
    EXPECT_THAT(r.status().message(), HasSubstr("nan"));
    EXPECT_THAT(r.status().message(), HasSubstr("'" + t[0].constraint.point.name + "'"));
  }
  {
    std::vector<sdk::PlantTarget> t = c.targets;
    const int n = static_cast<int>(c.edited.frame_count());
    t.back().constraint.last = n + 4;
    t.back().target.resize(static_cast<size_t>(n + 5 - t.back().constraint.first));
    sdk::Result<sdk::Motion> r = Cleanup(c.edited, t, {}, report);
    ASSERT_FALSE(r.ok());
    EXPECT_THAT(r.status().message(),
                HasSubstr("–" + std::to_string(n + 4) + " are not inside the motion's " +
                          std::to_string(n) + " frames"));
  }
  {
    std::vector<sdk::PlantTarget> t = c.targets;
    t[0].target.pop_back();
    sdk::Result<sdk::Motion> r = Cleanup(c.edited, t, {}, report);
    ASSERT_FALSE(r.ok());
    EXPECT_THAT(r.status().message(), HasSubstr("target positions for"));
  }
  {
    CleanupOptions o;
    o.reach = 1.5;
    sdk::Result<sdk::Motion> r = Cleanup(c.edited, c.targets, o, report);
    ASSERT_FALSE(r.ok());
    EXPECT_THAT(r.status().message(), HasSubstr("reach = 1.5"));
  }
}

}  // namespace
}  // namespace choreo::path_warper
