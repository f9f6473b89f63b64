// Footplant cleanup (digest 003 §4.4 [R], A12): root lowering, per-frame two-bone leg IK and a
// hierarchical cubic B-spline displacement fit of the IK results, after Lee & Shin (1999), "A
// hierarchical approach to interactive motion editing for human-like figures".
#include "cleanup.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "choreo/sdk/ik.h"
#include "choreo/sdk/kinematics.h"
#include "choreo/sdk/manifold.h"
#include "choreo/sdk/plants.h"

namespace choreo::path_warper {
namespace {

using sdk::Body;
using sdk::CharacterModel;
using sdk::JointType;
using sdk::Pose;

// knot spacings and the final pass's ease, in frames at 30 Hz (digest §4.4)
constexpr double kRootSpacing = 8.0;
constexpr double kLevelSpacing = 16.0;
constexpr double kMinSpacing = 2.0;
constexpr double kEaseFrames = 3.0;
// the fit's ridge toward 0, relative to the mean diagonal of BᵀB, so it means the same at any
// frame rate and knot spacing
constexpr double kRidge = 1e-3;
// m: targets this close are met already; no solve runs (far below any tolerance, above rounding)
constexpr double kAlreadyMet = 1e-12;

std::string Mm(double metres) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g mm", metres * 1e3);
  return text;
}

std::string Vec(const Eigen::Vector3d& v) {
  char text[96];
  std::snprintf(text, sizeof(text), "(%g, %g, %g)", v.x(), v.y(), v.z());
  return text;
}

// ---- poses along one body path ----

// Poses of the bodies of `path` (each the parent of the next) into `out`, one per body, the
// first body's parent at `start` (the world by default). `orient` holds every body's orientation
// as a matrix.
void WalkPath(const CharacterModel& model, const std::vector<Eigen::Matrix3d>& orient,
              const std::vector<int>& path, const double* q, std::vector<Pose<double>>& out,
              const Pose<double>& start = {}) {
  out.resize(path.size());
  for (size_t k = 0; k < path.size(); ++k) {
    const size_t b = static_cast<size_t>(path[k]);
    sdk::StepBodyPose(model.bodies[b], orient[b], q + model.q_index[b], k == 0 ? start : out[k - 1],
                      out[k]);
  }
}

// ---- legs ----

// one constrained point of a leg at one frame
struct Entry {
  int target = 0;         // index into the targets
  int k = 0;              // index into its target list
  Eigen::Vector3d local;  // the point in the foot's frame (the joints below the foot never move)
};

struct Leg {
  std::string foot_name;
  int foot = -1, knee = -1, hip = -1;
  sdk::TwoBoneChain chain;  // hip → knee → foot, placing the ankle (the foot's origin)
  double length = 0.0;      // hip–knee + knee–ankle, m
  bool analytic = false;    // the foot hangs from the knee on one ball joint: closed form
  std::vector<int> bodies;  // whose joints are the leg's, hip first
  std::vector<int> vel;     // their velocities
  size_t hip_at = 0;        // the hip's place in chain.path
  size_t knee_at = 0;       // the knee's place in bodies
  // the constrained frames in order, and per frame its entries [start[i], start[i + 1])
  std::vector<int> frames;
  std::vector<size_t> start;
  std::vector<Entry> entries;
  // per constrained frame: the pose of the hip's parent, which only the root's height moves
  std::vector<Pose<double>> base;
};

// v = q1 ⊖ q0 over the leg's joints only
void LegDifference(const CharacterModel& model, const Leg& leg, const double* q0, const double* q1,
                   double* v) {
  int at = 0;
  for (const int b : leg.bodies) {
    const JointType t = model.bodies[static_cast<size_t>(b)].joint.type;
    const int iq = model.q_index[static_cast<size_t>(b)];
    if (t == JointType::kBall) {
      sdk::detail::QuaternionLog(q0 + iq, q1 + iq, v + at);
      at += 3;
    } else {
      for (int k = 0; k < sdk::JointNv(t); ++k) v[at++] = q1[iq + k] - q0[iq + k];
    }
  }
}

// q ← q ⊕ v over the leg's joints; a joint whose part of v is exactly zero keeps its bits
void LegIntegrate(const CharacterModel& model, const Leg& leg, const double* v, double* q) {
  int at = 0;
  for (const int b : leg.bodies) {
    const JointType t = model.bodies[static_cast<size_t>(b)].joint.type;
    const int n = sdk::JointNv(t);
    double* qb = q + model.q_index[static_cast<size_t>(b)];
    bool zero = true;
    for (int k = 0; k < n; ++k) zero = zero && v[at + k] == 0.0;
    if (!zero) {
      if (t == JointType::kBall) {
        sdk::detail::RotateQuaternion(qb, v + at, 1.0);
      } else {
        for (int k = 0; k < n; ++k) qb[k] += v[at + k];
      }
    }
    at += n;
  }
}

// the first ancestor of `body` whose origin is apart from its own at the neutral pose (skipping
// massless links that only carry a second ankle axis)
int JointAbove(const CharacterModel& model, const sdk::Kinematics<double>& neutral, int body) {
  const Eigen::Vector3d& p = neutral.body[static_cast<size_t>(body)].p;
  for (int a = model.bodies[static_cast<size_t>(body)].parent; a >= 0;
       a = model.bodies[static_cast<size_t>(a)].parent) {
    if ((neutral.body[static_cast<size_t>(a)].p - p).norm() > 1e-6) return a;
  }
  return -1;
}

std::string TargetName(const std::vector<sdk::PlantTarget>& targets, size_t t) {
  const sdk::PlantConstraint& c = targets[t].constraint;
  return "target " + std::to_string(t) + " (point '" + c.point.name + "', plant " +
         std::to_string(c.plant) + ", frames " + std::to_string(c.first) + "–" +
         std::to_string(c.last) + ")";
}

// The report's errors and drifts from the constrained points' positions (per target, per frame
// of its interval).
void Score(const std::vector<sdk::PlantTarget>& targets,
           const std::vector<std::vector<Eigen::Vector3d>>& points, CleanupReport& report) {
  report.constraint_error.assign(targets.size(), 0.0);
  report.max_target_error = 0.0;
  report.max_plant_drift = 0.0;
  for (size_t t = 0; t < targets.size(); ++t) {
    const sdk::PlantTarget& pt = targets[t];
    const std::vector<Eigen::Vector3d>& w = points[t];
    // the drift's reference: the plant's instant, within this point's own interval
    const size_t ref = static_cast<size_t>(
        std::clamp(pt.instant, pt.constraint.first, pt.constraint.last) - pt.constraint.first);
    double error = 0.0, drift = 0.0;
    for (size_t k = 0; k < w.size(); ++k) {
      error = std::max(error, (w[k] - pt.target[k]).norm());
      drift = std::max(drift, ((w[k] - w[ref]) - (pt.target[k] - pt.target[ref])).norm());
    }
    report.constraint_error[t] = error;
    report.max_target_error = std::max(report.max_target_error, error);
    report.max_plant_drift = std::max(report.max_plant_drift, drift);
  }
}

// ---- the B-spline displacement fit ----

// A uniform cubic B-spline over frames 0 … n−1 with knots `spacing` frames apart, fitted by least
// squares to samples at some frames, with a ridge toward 0 (digest §4.4 step 4). A coefficient no
// sample touches is exactly 0, so frames far from every sample get exactly no displacement.
class SplineFit {
 public:
  // Fits `dim` channels to values (samples × dim, row-major) at `frames` and writes the fitted
  // displacement at every frame into out (n × dim).
  void Fit(int n, double spacing, const std::vector<int>& frames, const double* values, int dim,
           std::vector<double>& out) {
    spans_ = std::max(1, static_cast<int>(std::ceil((n - 1) / spacing - 1e-9)));
    spacing_ = spacing;
    const int nc = spans_ + 3;
    band_.assign(static_cast<size_t>(nc) * 4, 0.0);
    rhs_.assign(static_cast<size_t>(nc) * static_cast<size_t>(dim), 0.0);
    // normal equations BᵀB c = Bᵀe, banded: band_[4j + d] = A(j, j − d)
    for (size_t s = 0; s < frames.size(); ++s) {
      double b[4];
      const int first = Basis(frames[s], b);
      for (int r = 0; r < 4; ++r) {
        const int j = first + r;
        for (int c = 0; c <= r; ++c) band_[static_cast<size_t>(4 * j + (r - c))] += b[r] * b[c];
        for (int d = 0; d < dim; ++d) {
          rhs_[static_cast<size_t>(j * dim + d)] += b[r] * values[s * static_cast<size_t>(dim) + d];
        }
      }
    }
    double trace = 0.0;
    for (int j = 0; j < nc; ++j) trace += band_[static_cast<size_t>(4 * j)];
    const double ridge = std::max(kRidge * trace / nc, 1e-300);
    for (int j = 0; j < nc; ++j) band_[static_cast<size_t>(4 * j)] += ridge;
    // banded Cholesky A = LLᵀ in place (L keeps A's band)
    for (int j = 0; j < nc; ++j) {
      for (int i = j; i <= std::min(nc - 1, j + 3); ++i) {
        double sum = band_[static_cast<size_t>(4 * i + (i - j))];
        for (int k = std::max(0, i - 3); k < j; ++k) sum -= L(i, k) * L(j, k);
        if (i == j) {
          band_[static_cast<size_t>(4 * j)] = std::sqrt(sum);
        } else {
          band_[static_cast<size_t>(4 * i + (i - j))] = sum / L(j, j);
        }
      }
    }
    // forward and back substitution, every channel at once
    for (int j = 0; j < nc; ++j) {
      for (int k = std::max(0, j - 3); k < j; ++k) {
        for (int d = 0; d < dim; ++d) rhs_[Index(j, d, dim)] -= L(j, k) * rhs_[Index(k, d, dim)];
      }
      for (int d = 0; d < dim; ++d) rhs_[Index(j, d, dim)] /= L(j, j);
    }
    for (int j = nc - 1; j >= 0; --j) {
      for (int k = j + 1; k <= std::min(nc - 1, j + 3); ++k) {
        for (int d = 0; d < dim; ++d) rhs_[Index(j, d, dim)] -= L(k, j) * rhs_[Index(k, d, dim)];
      }
      for (int d = 0; d < dim; ++d) rhs_[Index(j, d, dim)] /= L(j, j);
    }
    // the displacement at every frame
    out.assign(static_cast<size_t>(n) * static_cast<size_t>(dim), 0.0);
    for (int i = 0; i < n; ++i) {
      double b[4];
      const int first = Basis(i, b);
      for (int r = 0; r < 4; ++r) {
        for (int d = 0; d < dim; ++d) {
          out[Index(i, d, dim)] += b[r] * rhs_[Index(first + r, d, dim)];
        }
      }
    }
  }

 private:
  static size_t Index(int row, int d, int dim) {
    return static_cast<size_t>(row) * static_cast<size_t>(dim) + static_cast<size_t>(d);
  }
  double L(int i, int j) const { return band_[static_cast<size_t>(4 * i + (i - j))]; }
  // the four basis values at frame t and the first coefficient they weigh
  int Basis(double t, double* b) const {
    const int s = std::min(static_cast<int>(std::floor(t / spacing_)), spans_ - 1);
    const double u = t / spacing_ - s, v = 1.0 - u;
    b[0] = v * v * v / 6.0;
    b[1] = (3.0 * u * u * u - 6.0 * u * u + 4.0) / 6.0;
    b[2] = (-3.0 * u * u * u + 3.0 * u * u + 3.0 * u + 1.0) / 6.0;
    b[3] = u * u * u / 6.0;
    return s;
  }

  int spans_ = 1;
  double spacing_ = 1.0;
  std::vector<double> band_, rhs_;
};

// ---- the solver ----

class Solver {
 public:
  Solver(const CharacterModel& model, const std::vector<sdk::PlantTarget>& targets,
         const CleanupOptions& options, double fps, int frames)
      : model_(model), targets_(targets), options_(options), fps_(fps), n_(frames) {}

  sdk::Status Prepare(const sdk::Motion& edited);
  // recipe step 1: lowers the root where an ankle target lies beyond `reach` of its hip
  void LowerRoot(std::vector<double>& q, CleanupReport& report);
  // recipe steps 2–4, one level of the hierarchical fit on every leg
  void FitLevel(std::vector<double>& q, double spacing);
  // step 5: the residual IK eased in around the constrained frames
  void FinalPass(std::vector<double>& q);
  // plain per-frame IK, in place
  void PerFrame(std::vector<double>& q);
  // the poses of the hips' parents at every constrained frame of q
  void Bases(const std::vector<double>& q);
  // notes the targets of frame i of the leg as out of reach in this IK pass
  void Unreachable(const Leg& leg, size_t i);
  // the world position of every constrained point, into points_
  void Positions(const std::vector<double>& q);
  // the largest distance of a constrained point from its target
  double MaxError(const std::vector<double>& q);
  // the report's errors and drifts
  void Measure(const std::vector<double>& q, CleanupReport& report);
  // warnings for the targets the last IK pass could not reach
  void Warn(CleanupReport& report) const;

 private:
  // the foot pose that puts this frame's points of the leg on their targets
  void FootGoal(const Leg& leg, size_t i, const Pose<double>& foot, Eigen::Matrix3d& R,
                Eigen::Vector3d& p) const;
  // moves the leg's coordinates of one frame q so its points meet their targets; false when the
  // leg cannot reach them
  bool SolveFrame(const Leg& leg, size_t i, double* q);
  double Spacing(double at30) const { return std::max(kMinSpacing, at30 * fps_ / 30.0); }

  const CharacterModel& model_;
  const std::vector<sdk::PlantTarget>& targets_;
  const CleanupOptions& options_;
  const double fps_;
  const int n_;
  const int nq_ = model_.nq;
  std::vector<Eigen::Matrix3d> orient_;  // per body: its orientation as a matrix
  std::vector<Leg> legs_;
  std::vector<char> unreachable_;  // per target: the last IK pass could not reach it
  std::vector<int> unreachable_frame_;
  std::vector<std::vector<Eigen::Vector3d>> points_;  // per target, per frame: where it is
  // scratch
  std::vector<Pose<double>> poses_;
  std::vector<double> frame_, values_, fit_;
  SplineFit spline_;
  sdk::IkWorkspace ik_;
  std::vector<sdk::IkTarget> ik_targets_;
  sdk::IkOptions ik_options_;
};

sdk::Status Solver::Prepare(const sdk::Motion& edited) {
  const CharacterModel& m = model_;
  const std::string who = "cleanup of " + edited.Describe();
  // the root: a free joint to the world, whose height step 1 may lower
  if (m.bodies.empty() || m.bodies[0].parent != -1 ||
      (m.bodies[0].joint.type != JointType::kFree &&
       m.bodies[0].joint.type != JointType::kFreeEuler)) {
    return sdk::Status::Error(who + ": character '" + m.name +
                              "' has no root translation (its "
                              "first body must hang from the world on a free or free_euler "
                              "joint); the cleanup lowers the root's height");
  }
  sdk::Result<std::vector<sdk::PlantEffector>> feet = sdk::DefaultFeet(m);
  if (!feet.ok()) return sdk::Status::Error(who + ": " + feet.status().message());
  for (const Body& b : m.bodies) orient_.push_back(b.orientation.toRotationMatrix());
  sdk::Kinematics<double> neutral;
  const Eigen::VectorXd q0 = m.NeutralQ();
  sdk::ForwardKinematics(m, q0.data(), neutral);
  std::string foot_list;
  for (const sdk::PlantEffector& e : feet.value()) {
    Leg leg;
    leg.foot_name = e.name;
    leg.foot = m.FindBody(e.name);
    foot_list += (foot_list.empty() ? "" : ", ") + e.name;
    legs_.push_back(std::move(leg));
  }

  // every target on a foot (or a body below one), inside the motion, finite
  std::vector<std::vector<int>> leg_targets(legs_.size());
  for (size_t t = 0; t < targets_.size(); ++t) {
    const sdk::PlantTarget& pt = targets_[t];
    const sdk::PlantConstraint& c = pt.constraint;
    const std::string name = who + ": " + TargetName(targets_, t);
    const int body = c.point.body;
    int owner = -1;
    if (body >= 0 && body < static_cast<int>(m.bodies.size())) {
      for (size_t l = 0; l < legs_.size(); ++l) {
        if (sdk::IsAncestorOrSelf(m, legs_[l].foot, body)) owner = static_cast<int>(l);
      }
    }
    if (owner < 0) {
      const std::string body_name = body >= 0 && body < static_cast<int>(m.bodies.size())
                                        ? "'" + m.bodies[static_cast<size_t>(body)].name + "'"
                                        : std::to_string(body);
      return sdk::Status::Error(name + ": body " + body_name + " is not a foot of character '" +
                                m.name + "' nor below one; the feet are " + foot_list +
                                " (sdk::DefaultFeet)");
    }
    if (c.first < 0 || c.last < c.first || c.last >= n_) {
      return sdk::Status::Error(name + ": the frames " + std::to_string(c.first) + "–" +
                                std::to_string(c.last) + " are not inside the motion's " +
                                std::to_string(n_) + " frames (0–" + std::to_string(n_ - 1) +
                                ", first ≤ last)");
    }
    if (pt.target.size() != static_cast<size_t>(c.last - c.first + 1)) {
      return sdk::Status::Error(name + ": " + std::to_string(pt.target.size()) +
                                " target positions for " + std::to_string(c.last - c.first + 1) +
                                " frames; give one per frame of the interval");
    }
    if (!c.point.local.allFinite()) {
      return sdk::Status::Error(name + ": the point's body-fixed position " + Vec(c.point.local) +
                                " is not finite");
    }
    for (size_t k = 0; k < pt.target.size(); ++k) {
      if (!pt.target[k].allFinite()) {
        return sdk::Status::Error(name + ": the target at frame " +
                                  std::to_string(c.first + static_cast<int>(k)) + " is " +
                                  Vec(pt.target[k]) + "; targets must be finite");
      }
    }
    leg_targets[static_cast<size_t>(owner)].push_back(static_cast<int>(t));
  }

  // the legs with targets: hip and knee, the chain, the constrained frames
  std::vector<Pose<double>> poses;
  for (size_t l = 0; l < legs_.size(); ++l) {
    Leg& leg = legs_[l];
    if (leg_targets[l].empty()) continue;
    leg.knee = JointAbove(m, neutral, leg.foot);
    leg.hip = leg.knee >= 0 ? JointAbove(m, neutral, leg.knee) : -1;
    if (leg.hip < 0) {
      return sdk::Status::Error(who + ": foot '" + leg.foot_name + "' of character '" + m.name +
                                "' has no knee and hip above it to solve its leg with");
    }
    sdk::Result<sdk::TwoBoneChain> chain =
        sdk::ResolveTwoBoneChain(m, m.bodies[static_cast<size_t>(leg.hip)].name,
                                 m.bodies[static_cast<size_t>(leg.knee)].name, leg.foot_name);
    if (!chain.ok()) return sdk::Status::Error(who + ": " + chain.status().message());
    leg.chain = std::move(chain).value();
    for (size_t k = 0; k < leg.chain.path.size(); ++k) {
      if (leg.chain.path[k] == leg.hip) leg.hip_at = k;
    }
    for (size_t k = leg.hip_at; k < leg.chain.path.size(); ++k) {
      const int b = leg.chain.path[k];
      if (b == leg.knee) leg.knee_at = leg.bodies.size();
      leg.bodies.push_back(b);
      const int nv = sdk::JointNv(m.bodies[static_cast<size_t>(b)].joint.type);
      for (int v = 0; v < nv; ++v) leg.vel.push_back(m.v_index[static_cast<size_t>(b)] + v);
    }
    const auto& p = neutral.body;
    leg.length = (p[static_cast<size_t>(leg.knee)].p - p[static_cast<size_t>(leg.hip)].p).norm() +
                 (p[static_cast<size_t>(leg.foot)].p - p[static_cast<size_t>(leg.knee)].p).norm();
    leg.analytic = m.bodies[static_cast<size_t>(leg.foot)].parent == leg.knee &&
                   m.bodies[static_cast<size_t>(leg.foot)].joint.type == JointType::kBall;

    // per frame the leg's entries; each point's position in the foot frame, from the edited
    // motion (the joints below the foot are never changed, so it holds throughout)
    std::vector<std::vector<Entry>> per_frame(static_cast<size_t>(n_));
    for (const int t : leg_targets[l]) {
      const sdk::PlantConstraint& c = targets_[static_cast<size_t>(t)].constraint;
      std::vector<int> below;  // the bodies from the foot's child down to the point's body
      for (int b = c.point.body; b != leg.foot; b = m.bodies[static_cast<size_t>(b)].parent) {
        below.push_back(b);
      }
      std::reverse(below.begin(), below.end());
      for (int f = c.first; f <= c.last; ++f) {
        Eigen::Vector3d local = c.point.local;
        if (!below.empty()) {
          WalkPath(m, orient_, below, edited.frame(static_cast<size_t>(f)), poses);
          local = poses.back().p + poses.back().R * c.point.local;
        }
        per_frame[static_cast<size_t>(f)].push_back({t, f - c.first, local});
      }
    }
    for (int f = 0; f < n_; ++f) {
      const std::vector<Entry>& e = per_frame[static_cast<size_t>(f)];
      if (e.empty()) continue;
      leg.frames.push_back(f);
      leg.start.push_back(leg.entries.size());
      leg.entries.insert(leg.entries.end(), e.begin(), e.end());
    }
    leg.start.push_back(leg.entries.size());
  }
  unreachable_.assign(targets_.size(), 0);
  unreachable_frame_.assign(targets_.size(), -1);
  points_.resize(targets_.size());
  for (size_t t = 0; t < targets_.size(); ++t) points_[t].resize(targets_[t].target.size());
  frame_.resize(static_cast<size_t>(nq_));
  ik_options_.tolerance = 1e-9;
  ik_options_.orientation_tolerance = 1e-9;
  ik_options_.max_iterations = 50;
  Bases(edited.q);
  return sdk::Status::Ok();
}

void Solver::FootGoal(const Leg& leg, size_t i, const Pose<double>& foot, Eigen::Matrix3d& R,
                      Eigen::Vector3d& p) const {
  const size_t a = leg.start[i], e = leg.start[i + 1];
  auto target = [&](const Entry& en) -> const Eigen::Vector3d& {
    return targets_[static_cast<size_t>(en.target)].target[static_cast<size_t>(en.k)];
  };
  if (e - a == 1) {
    // one point (a heel rise: the toe alone): placed, the foot's orientation kept as edited
    R = foot.R;
    p = target(leg.entries[a]) - foot.R * leg.entries[a].local;
    return;
  }
  // heel and toe: the current foot turned the least way that lines it up with its targets
  size_t u = a, v = a + 1;
  double best = -1.0;
  for (size_t x = a; x < e; ++x) {
    for (size_t y = x + 1; y < e; ++y) {
      const double d = (leg.entries[x].local - leg.entries[y].local).squaredNorm();
      if (d > best) best = d, u = x, v = y;
    }
  }
  const Eigen::Vector3d now = foot.R * (leg.entries[v].local - leg.entries[u].local);
  const Eigen::Vector3d want = target(leg.entries[v]) - target(leg.entries[u]);
  R = Eigen::Quaterniond::FromTwoVectors(now, want).toRotationMatrix() * foot.R;
  p = 0.5 * (target(leg.entries[u]) + target(leg.entries[v])) -
      R * (0.5 * (leg.entries[u].local + leg.entries[v].local));
}

bool Solver::SolveFrame(const Leg& leg, size_t i, double* q) {
  const CharacterModel& m = model_;
  WalkPath(m, orient_, leg.bodies, q, poses_, leg.base[i]);
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  FootGoal(leg, i, poses_.back(), R, p);
  if (leg.analytic) {
    // the ankle by the two-bone solver, the knee swivel kept (pole: the current knee), then the
    // ankle joint turns the foot to its goal orientation
    const Eigen::Vector3d pole = poses_[leg.knee_at].p;
    const sdk::TwoBoneReport rep = sdk::SolveTwoBone(m, leg.chain, p, pole, q);
    WalkPath(m, orient_, leg.bodies, q, poses_, leg.base[i]);
    const Eigen::Matrix3d R0 = poses_[leg.knee_at].R * orient_[static_cast<size_t>(leg.foot)];
    Eigen::Quaterniond local(R0.transpose() * R);
    local.normalize();
    double* qf = q + m.q_index[static_cast<size_t>(leg.foot)];
    Eigen::Vector4d nq(local.w(), local.x(), local.y(), local.z());
    if (nq.dot(Eigen::Vector4d(qf[0], qf[1], qf[2], qf[3])) < 0.0) nq = -nq;
    for (int k = 0; k < 4; ++k) qf[k] = nq[k];
    return rep.reachable;
  }
  // any other leg (an ankle of two revolute axes on a massless link, say): damped least squares
  // on the leg's coordinates for the points, and the foot's orientation for a lone point
  ik_targets_.clear();
  const size_t a = leg.start[i], e = leg.start[i + 1];
  for (size_t x = a; x < e; ++x) {
    const Entry& en = leg.entries[x];
    sdk::IkTarget t;
    t.body = leg.foot;
    t.point = en.local;
    t.position = targets_[static_cast<size_t>(en.target)].target[static_cast<size_t>(en.k)];
    ik_targets_.push_back(t);
  }
  if (e - a == 1) {
    ik_targets_[0].has_orientation = true;
    ik_targets_[0].orientation = Eigen::Quaterniond(R);
  }
  ik_options_.active.assign(static_cast<size_t>(m.nv), 0);
  for (const int v : leg.vel) ik_options_.active[static_cast<size_t>(v)] = 1;
  const sdk::IkReport& rep = sdk::SolveIk(m, ik_targets_, ik_options_, q, ik_);
  return rep.max_position_residual <= options_.tolerance;
}

void Solver::LowerRoot(std::vector<double>& q, CleanupReport& report) {
  const CharacterModel& m = model_;
  // the lowering each constrained frame needs, the most over its legs
  std::vector<double> need(static_cast<size_t>(n_), -1.0);
  bool any = false;
  for (const Leg& leg : legs_) {
    const double reach = options_.reach * leg.length;
    for (size_t i = 0; i < leg.frames.size(); ++i) {
      const int f = leg.frames[i];
      WalkPath(m, orient_, leg.chain.path, q.data() + static_cast<size_t>(f) * nq_, poses_);
      Eigen::Matrix3d R;
      Eigen::Vector3d ankle;
      FootGoal(leg, i, poses_.back(), R, ankle);
      // |hip − δ·z − ankle| ≤ reach: the least δ ≥ 0 (none helps when too far horizontally)
      const Eigen::Vector3d d = poses_[leg.hip_at].p - ankle;
      const double flat2 = d.x() * d.x() + d.y() * d.y();
      double delta = 0.0;
      if (flat2 >= reach * reach) {
        delta = std::max(0.0, d.z());
      } else if (d.squaredNorm() > reach * reach) {
        delta = std::max(0.0, d.z() - std::sqrt(reach * reach - flat2));
      }
      double& slot = need[static_cast<size_t>(f)];
      slot = std::max(slot, delta);
      any = any || delta > 0.0;
    }
  }
  if (!any) return;
  std::vector<int> frames;
  values_.clear();
  for (int f = 0; f < n_; ++f) {
    if (need[static_cast<size_t>(f)] < 0.0) continue;
    frames.push_back(f);
    values_.push_back(need[static_cast<size_t>(f)]);
  }
  spline_.Fit(n_, Spacing(kRootSpacing), frames, values_.data(), 1, fit_);
  // world z of the root: a free root holds it directly, a free_euler root along its frame's axes
  const Body& root = m.bodies[0];
  const Eigen::Vector3d along =
      root.joint.type == JointType::kFree
          ? Eigen::Vector3d::UnitZ()
          : Eigen::Vector3d(root.orientation.toRotationMatrix().transpose() *
                            Eigen::Vector3d::UnitZ());
  for (int f = 0; f < n_; ++f) {
    const double lower = fit_[static_cast<size_t>(f)];
    if (lower == 0.0) continue;
    double* qf = q.data() + static_cast<size_t>(f) * nq_;
    for (int k = 0; k < 3; ++k) {
      if (along[k] != 0.0) qf[k] -= lower * along[k];
    }
    report.max_root_lowering = std::max(report.max_root_lowering, lower);
  }
  Bases(q);
}

void Solver::FitLevel(std::vector<double>& q, double spacing) {
  const CharacterModel& m = model_;
  std::fill(unreachable_.begin(), unreachable_.end(), 0);
  for (const Leg& leg : legs_) {
    if (leg.frames.empty()) continue;
    const int dim = static_cast<int>(leg.vel.size());
    values_.resize(leg.frames.size() * static_cast<size_t>(dim));
    // per-frame IK, and its displacement e_i = q_IK ⊖ q
    for (size_t i = 0; i < leg.frames.size(); ++i) {
      const double* qf = q.data() + static_cast<size_t>(leg.frames[i]) * nq_;
      std::copy(qf, qf + nq_, frame_.begin());
      if (!SolveFrame(leg, i, frame_.data())) Unreachable(leg, i);
      LegDifference(m, leg, qf, frame_.data(), values_.data() + i * static_cast<size_t>(dim));
    }
    // the smooth displacement through them, added on the manifold
    spline_.Fit(n_, spacing, leg.frames, values_.data(), dim, fit_);
    for (int f = 0; f < n_; ++f) {
      LegIntegrate(m, leg, fit_.data() + static_cast<size_t>(f) * static_cast<size_t>(dim),
                   q.data() + static_cast<size_t>(f) * nq_);
    }
  }
}

void Solver::FinalPass(std::vector<double>& q) {
  const CharacterModel& m = model_;
  const int window = std::max(1, static_cast<int>(std::lround(kEaseFrames * fps_ / 30.0)));
  std::fill(unreachable_.begin(), unreachable_.end(), 0);
  for (const Leg& leg : legs_) {
    if (leg.frames.empty()) continue;
    const size_t dim = leg.vel.size();
    // the residual IK at every constrained frame
    std::vector<double> e(static_cast<size_t>(n_) * dim, 0.0);
    std::vector<int> at(static_cast<size_t>(n_), -1);  // frame → index in leg.frames
    for (size_t i = 0; i < leg.frames.size(); ++i) {
      const int f = leg.frames[i];
      at[static_cast<size_t>(f)] = static_cast<int>(i);
      const double* qf = q.data() + static_cast<size_t>(f) * nq_;
      std::copy(qf, qf + nq_, frame_.begin());
      if (!SolveFrame(leg, i, frame_.data())) {
        Unreachable(leg, i);
      }
      LegDifference(m, leg, qf, frame_.data(), e.data() + static_cast<size_t>(f) * dim);
    }
    // eased in over `window` frames on either side: w = 3s² − 2s³, s = 1 − d/(window + 1),
    // so the displacement and its slope are continuous; a short gap blends both sides
    auto ease = [&](int d) {
      const double s = 1.0 - static_cast<double>(d) / (window + 1);
      return s * s * (3.0 - 2.0 * s);
    };
    std::vector<double> d(dim);
    for (int f = 0; f < n_; ++f) {
      double* qf = q.data() + static_cast<size_t>(f) * nq_;
      if (at[static_cast<size_t>(f)] >= 0) {
        LegIntegrate(m, leg, e.data() + static_cast<size_t>(f) * dim, qf);
        continue;
      }
      int left = -1, right = -1;
      for (int k = 1; k <= window; ++k) {
        if (left < 0 && f - k >= 0 && at[static_cast<size_t>(f - k)] >= 0) left = f - k;
        if (right < 0 && f + k < n_ && at[static_cast<size_t>(f + k)] >= 0) right = f + k;
      }
      if (left < 0 && right < 0) continue;
      const double wl = left >= 0 ? ease(f - left) : 0.0, wr = right >= 0 ? ease(right - f) : 0.0;
      const double norm = std::max(1.0, wl + wr);
      for (size_t k = 0; k < dim; ++k) {
        d[k] = ((left >= 0 ? wl * e[static_cast<size_t>(left) * dim + k] : 0.0) +
                (right >= 0 ? wr * e[static_cast<size_t>(right) * dim + k] : 0.0)) /
               norm;
      }
      LegIntegrate(m, leg, d.data(), qf);
    }
  }
}

void Solver::Unreachable(const Leg& leg, size_t i) {
  for (size_t x = leg.start[i]; x < leg.start[i + 1]; ++x) {
    const size_t t = static_cast<size_t>(leg.entries[x].target);
    if (!unreachable_[t]) unreachable_frame_[t] = leg.frames[i];
    unreachable_[t] = 1;
  }
}

void Solver::PerFrame(std::vector<double>& q) {
  std::fill(unreachable_.begin(), unreachable_.end(), 0);
  for (const Leg& leg : legs_) {
    for (size_t i = 0; i < leg.frames.size(); ++i) {
      const int f = leg.frames[i];
      if (!SolveFrame(leg, i, q.data() + static_cast<size_t>(f) * nq_)) {
        Unreachable(leg, i);
      }
    }
  }
}

void Solver::Bases(const std::vector<double>& q) {
  for (Leg& leg : legs_) {
    leg.base.resize(leg.frames.size());
    const std::vector<int> above(leg.chain.path.begin(),
                                 leg.chain.path.begin() + static_cast<long>(leg.hip_at));
    for (size_t i = 0; i < leg.frames.size(); ++i) {
      WalkPath(model_, orient_, above, q.data() + static_cast<size_t>(leg.frames[i]) * nq_, poses_);
      leg.base[i] = poses_.back();
    }
  }
}

void Solver::Positions(const std::vector<double>& q) {
  for (const Leg& leg : legs_) {
    for (size_t i = 0; i < leg.frames.size(); ++i) {
      WalkPath(model_, orient_, leg.bodies, q.data() + static_cast<size_t>(leg.frames[i]) * nq_,
               poses_, leg.base[i]);
      const Pose<double>& foot = poses_.back();
      for (size_t x = leg.start[i]; x < leg.start[i + 1]; ++x) {
        const Entry& en = leg.entries[x];
        points_[static_cast<size_t>(en.target)][static_cast<size_t>(en.k)] =
            foot.p + foot.R * en.local;
      }
    }
  }
}

double Solver::MaxError(const std::vector<double>& q) {
  Positions(q);
  double worst = 0.0;
  for (size_t t = 0; t < targets_.size(); ++t) {
    for (size_t k = 0; k < points_[t].size(); ++k) {
      worst = std::max(worst, (points_[t][k] - targets_[t].target[k]).norm());
    }
  }
  return worst;
}

void Solver::Measure(const std::vector<double>& q, CleanupReport& report) {
  Positions(q);
  Score(targets_, points_, report);
}

void Solver::Warn(CleanupReport& report) const {
  for (size_t t = 0; t < targets_.size(); ++t) {
    if (!unreachable_[t] || report.constraint_error[t] <= options_.tolerance) continue;
    report.warnings.push_back(TargetName(targets_, t) + ": the leg cannot reach it at frame " +
                              std::to_string(unreachable_frame_[t]) +
                              " even with the root lowered (" + Mm(report.constraint_error[t]) +
                              " from its target at worst)");
  }
}

}  // namespace

void MeasureTargets(const sdk::Motion& motion, const std::vector<sdk::PlantTarget>& targets,
                    CleanupReport& report) {
  std::vector<int> body(targets.size());
  std::vector<Eigen::Vector3d> local(targets.size());
  for (size_t t = 0; t < targets.size(); ++t) {
    body[t] = targets[t].constraint.point.body;
    local[t] = targets[t].constraint.point.local;
  }
  const std::vector<Eigen::Vector3d> w =
      targets.empty() ? std::vector<Eigen::Vector3d>{} : sdk::PointPositions(motion, body, local);
  const size_t np = targets.size();
  std::vector<std::vector<Eigen::Vector3d>> points(np);
  for (size_t t = 0; t < np; ++t) {
    for (int f = targets[t].constraint.first; f <= targets[t].constraint.last; ++f) {
      points[t].push_back(w[static_cast<size_t>(f) * np + t]);
    }
  }
  Score(targets, points, report);
}

sdk::Result<sdk::Motion> Cleanup(const sdk::Motion& edited,
                                 const std::vector<sdk::PlantTarget>& targets,
                                 const CleanupOptions& options, CleanupReport& report) {
  report = CleanupReport{};
  if (sdk::Status s = edited.Check(); !s.ok()) return s;
  const std::string who = "cleanup of " + edited.Describe();
  if (!(options.tolerance > 0.0) || !std::isfinite(options.tolerance)) {
    return sdk::Status::Error(who + ": tolerance = " + std::to_string(options.tolerance) +
                              " m; it must be positive and finite");
  }
  if (!(options.reach > 0.0 && options.reach <= 1.0)) {
    return sdk::Status::Error(who + ": reach = " + std::to_string(options.reach) +
                              "; it must lie in (0, 1] (a fraction of the leg's length)");
  }
  if (options.max_levels < 0) {
    return sdk::Status::Error(who + ": max_levels = " + std::to_string(options.max_levels) +
                              "; it must be 0 or more");
  }
  const int n = static_cast<int>(edited.frame_count());
  Solver solver(*edited.model, targets, options, edited.fps, n);
  if (sdk::Status s = solver.Prepare(edited); !s.ok()) return s;
  if (options.method == CleanupMethod::kNone || targets.empty()) {
    solver.Measure(edited.q, report);
    return edited;
  }

  // targets the motion already meets (an identity edit) leave it bit for bit as it is
  if (solver.MaxError(edited.q) <= kAlreadyMet) {
    solver.Measure(edited.q, report);
    return edited;
  }
  sdk::Motion out = edited;
  std::vector<double>& q = out.q;
  solver.LowerRoot(q, report);
  if (options.method == CleanupMethod::kPerFrameIk) {
    solver.PerFrame(q);
  } else {
    // the hierarchy: knots 16 frames apart at 30 Hz, halved per level, until within tolerance
    double error = solver.MaxError(q);
    for (int level = 0; level < options.max_levels && error > options.tolerance; ++level) {
      const double spacing =
          std::max(kMinSpacing, kLevelSpacing * edited.fps / 30.0 / std::ldexp(1.0, level));
      solver.FitLevel(q, spacing);
      report.levels = level + 1;
      error = solver.MaxError(q);
    }
    if (options.final_pass) solver.FinalPass(q);
  }
  solver.Measure(q, report);
  solver.Warn(report);
  return out;
}

}  // namespace choreo::path_warper
