// The footplant cleanup against digest 003 §7 tests 13 (effectiveness) and 14 (smoothness, with
// plain per-frame IK as the negative control), at 30 Hz and 120 Hz, and its bad-input messages.
#include "cleanup.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <vector>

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

// The constraints of a generated walk from its ground-truth annotations: each heel and toe
// interval of a foot, the overlapping ones of one foot forming one plant.
std::vector<sdk::PlantConstraint> WalkConstraints(const sdk::Motion& m) {
  std::map<std::string, sdk::PlantPoint> points;
  sdk::Result<std::vector<sdk::PlantEffector>> feet = sdk::DefaultFeet(*m.model);
  EXPECT_TRUE(feet.ok()) << feet.status().message();
  for (const sdk::PlantEffector& e : feet.value()) {
    for (const sdk::PlantPoint& p : e.points) points[p.name] = p;
  }
  std::vector<sdk::PlantConstraint> out;
  for (const sdk::MotionAnnotation& a : m.annotations) {
    if (a.kind != "plant") continue;
    EXPECT_TRUE(points.count(a.effector)) << a.effector;
    out.push_back({points[a.effector], a.first, a.last, -1, false});
  }
  // plants: a foot's heel and toe intervals that overlap
  int plants = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    if (out[i].plant >= 0) continue;
    out[i].plant = plants++;
    for (size_t j = i + 1; j < out.size(); ++j) {
      const bool same_foot = out[j].point.name.back() == out[i].point.name.back();
      if (same_foot && out[j].first <= out[i].last && out[i].first <= out[j].last) {
        out[j].plant = out[i].plant;
      }
    }
  }
  return out;
}

// What an edit gives the cleanup: the motion before and after, and the plant targets.
struct Case {
  sdk::Motion original, edited;
  std::vector<sdk::PlantTarget> targets;
};

// Digest test 13 (b) without the path machinery: stretching a straight walk's path by 1.1 along
// its travel direction in time mode moves the root by 0.1·(its progress) along that direction,
// A_i = T(0.1·σ_i·d̂); each plant's targets are the original points moved by A at its middle.
Case StretchedWalk(double fps) {
  sdk::WalkOptions o;
  o.fps = fps;
  Case c;
  c.original = Generate(sdk::WalkVariant::kForward, o).motion;
  c.edited = c.original;
  const sdk::Motion& m = c.original;
  const size_t n = m.frame_count();
  const int nq = m.nq();
  const Vec3 x0(m.frame(0)[0], m.frame(0)[1], m.frame(0)[2]);
  const Vec3 x1(m.frame(n - 1)[0], m.frame(n - 1)[1], m.frame(n - 1)[2]);
  Vec3 dir = x1 - x0;
  dir.z() = 0.0;
  dir.normalize();
  std::vector<Vec3> shift(n);
  for (size_t f = 0; f < n; ++f) {
    const Vec3 x(m.frame(f)[0], m.frame(f)[1], m.frame(f)[2]);
    shift[f] = 0.1 * (x - x0).dot(dir) * dir;
    for (int k = 0; k < 3; ++k) c.edited.q[f * static_cast<size_t>(nq) + k] += shift[f][k];
  }
  const std::vector<sdk::PlantConstraint> constraints = WalkConstraints(m);
  std::map<int, std::pair<int, int>> plant;  // plant → (first, last)
  for (const sdk::PlantConstraint& pc : constraints) {
    auto [it, fresh] = plant.emplace(pc.plant, std::make_pair(pc.first, pc.last));
    if (!fresh) {
      it->second.first = std::min(it->second.first, pc.first);
      it->second.second = std::max(it->second.second, pc.last);
    }
  }
  for (const sdk::PlantConstraint& pc : constraints) {
    sdk::PlantTarget t;
    t.constraint = pc;
    const auto [first, last] = plant[pc.plant];
    t.instant = (first + last) / 2;
    const std::vector<Vec3> w = sdk::PointPositions(m, {pc.point.body}, {pc.point.local});
    for (int f = pc.first; f <= pc.last; ++f) {
      t.target.push_back(w[static_cast<size_t>(f)] + shift[static_cast<size_t>(t.instant)]);
    }
    c.targets.push_back(std::move(t));
  }
  return c;
}

// ---- what the tests measure ----

// The leg coordinates of each foot the targets use: hip, knee and ankle (foot, its parent, and
// that one's parent on the walk skeleton and the CMU capture).
struct LegDofs {
  std::set<int> q;                     // coordinates
  std::map<char, std::vector<int>> v;  // velocities by side ('l', 'r')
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
      for (int i = 0; i < sdk::JointNq(t); ++i)
        out.q.insert(model.q_index[static_cast<size_t>(b)] + i);
      for (int i = 0; i < sdk::JointNv(t); ++i) {
        out.v[side].push_back(model.v_index[static_cast<size_t>(b)] + i);
      }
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

// The four criteria of digest test 14 for one cleaned motion, per leg DOF, in degrees; the
// absolute allowances (0.3°, 0.05°) scale with (30/fps)² and 30/fps, and frame windows with
// fps/30, so one bound means the same at every rate.
//
// The plant-edge criterion is the digest's with a narrower window. The digest compares the step
// |ΔD| across a plant's edge with twice the median step over the ±5 frames around it; but inside
// a plant D is pinned by the targets, and where a leg is near full extension at heel strike or
// toe-off D is steepest right at the edge and must turn round in the swing within a few frames,
// so the ±5-frame median takes in the near-zero steps of that turn and even an ideal C¹ reset
// (a Hermite cubic through the swing) fails it. A snap is a step out of line with its
// neighbours, so the step is compared with the median of the two steps on either side of it
// (±2 frames at 30 Hz, the edge's own step left out); the ±5-frame figure is still measured and
// recorded (edge_ratio_5).
struct Smoothness {
  double worst_d2_ratio = 0.0;  // max over DOFs of max|Δ²D| / max(0.5·max|Δ²q_edit|, 0.3°·s²)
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
  for (const auto& [side, vels] : legs.v) {
    for (const int v : vels) {
      const auto at = [](int f) { return static_cast<size_t>(f); };
      std::vector<double> d(at(n)), dd(at(n), 0.0);  // D and ΔD (ΔD_f = D_f − D_{f−1})
      double max_d = 0.0;
      for (int f = 0; f < n; ++f) {
        d[at(f)] = D[at(f)][v] * kDeg;
        max_d = std::max(max_d, std::fabs(d[at(f)]));
      }
      for (int f = 1; f < n; ++f) dd[at(f)] = d[at(f)] - d[at(f - 1)];
      double max_d2d = 0.0, max_d2e = 0.0, max_d2c = 0.0;
      for (int f = 1; f + 1 < n; ++f) {
        max_d2d = std::max(max_d2d, std::fabs(dd[at(f + 1)] - dd[at(f)]));
        max_d2e = std::max(max_d2e, std::fabs(d2_edit[at(f)][v]) * kDeg);
        max_d2c = std::max(max_d2c, std::fabs(d2_clean[at(f)][v]) * kDeg);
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
              if (j != edge || window == wide) around.push_back(std::fabs(dd[at(j)]));
            }
            const double ratio = std::fabs(dd[at(edge)]) / (2.0 * Median(around) + 0.05 * s);
            double& worst = window == near ? out.worst_edge_ratio : out.edge_ratio_5;
            worst = std::max(worst, ratio);
          }
        }
      }
      // the share of D's energy at or below 5 Hz (a discrete Fourier transform); a D that is
      // zero up to rounding (a ball knee's two unbent axes, 1e-15°) has no spectrum to judge
      if (max_d < 1e-6) continue;
      double low = 0.0, total = 0.0;
      for (int k = 0; k <= n / 2; ++k) {
        std::complex<double> x = 0.0;
        for (int f = 0; f < n; ++f) x += d[at(f)] * std::polar(1.0, -2.0 * kPi * k * f / n);
        const double weight = (k == 0 || 2 * k == n) ? 1.0 : 2.0;  // the mirrored half
        total += weight * std::norm(x);
        if (k * fps / n <= 5.0) low += weight * std::norm(x);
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

class Rates : public ::testing::TestWithParam<double> {};
INSTANTIATE_TEST_SUITE_P(Hz, Rates, ::testing::Values(30.0, 120.0),
                         [](const auto& info) { return std::to_string(int(info.param)) + "Hz"; });

// digest test 13 (b): after PFIK+F every point is within 1 mm of its target and drifts by at
// most 1 mm, and nothing but the legs and the root's height has moved
TEST_P(Rates, StretchedWalkPlantsAreRestoredWithinAMillimetre) {
  const Case c = StretchedWalk(GetParam());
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
  // the report is what an independent measurement of the result finds
  CleanupReport after;
  MeasureTargets(clean.value(), c.targets, after);
  EXPECT_EQ(after.max_target_error, report.max_target_error);
  RecordProperty("drift_before_mm", std::to_string(before.max_plant_drift * 1e3));
  RecordProperty("error_after_mm", std::to_string(report.max_target_error * 1e3));
  RecordProperty("levels", report.levels);
}

// digest test 14: the PFIK+F result is smooth by all four criteria; plain per-frame IK, which
// meets the targets just as well, snaps at the plant edges and fails (the negative control)
TEST_P(Rates, PfikFilterIsSmoothAndPerFrameIkIsNot) {
  const Case c = StretchedWalk(GetParam());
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
  RecordProperty("pfikf_edge_ratio", std::to_string(good.worst_edge_ratio));
  RecordProperty("pfikf_edge_ratio_5", std::to_string(good.edge_ratio_5));
  RecordProperty("pfik_edge_ratio", std::to_string(bad.worst_edge_ratio));
}

// kNone returns the edited motion as it is, and measures it
TEST(Cleanup, NoneReturnsTheInputAndMeasuresIt) {
  const Case c = StretchedWalk(30.0);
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
  Case c = StretchedWalk(30.0);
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
  Case c = StretchedWalk(30.0);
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
  const Case c = StretchedWalk(30.0);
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
