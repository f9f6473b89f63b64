// Motion path editing after digest 003 (Gleicher 2001): curves, the arc-length table, the
// least-squares path fit with arc-length knots, the minimum-norm drag, the path-relative
// decomposition and Eq. 1, and the footplant targets. Z-up throughout (see path.h).
#include "choreo/sdk/path.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <tuple>

#include "choreo/sdk/bvh.h"
#include "choreo/sdk/kinematics.h"
#include "number_text.h"

namespace choreo::sdk {

namespace {

using detail::Num;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;
// below this tangent length the heading is held from the previous frame (digest §2.4, A5)
constexpr double kTangentEpsilon = 1e-9;
// a heading jump larger than this between frames is a cusp (A17)
constexpr double kCuspAngle = kPi / 4;

double Wrap(double a) {
  a = std::remainder(a, 2 * kPi);
  return a == -kPi ? kPi : a;  // (−π, π]
}

std::string Point2(const Vector2d& p) { return "(" + Num(p.x()) + ", " + Num(p.y()) + ")"; }

bool Finite(const Vector2d& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

// ---- cubic B-spline basis on the clamped uniform knots {0,0,0,0,1,…,U,U,U,U} ----

double Knot(int i, int domain) { return std::clamp(static_cast<double>(i - 3), 0.0, 1.0 * domain); }

// The nonzero basis functions of degree p at span s: N_{s−p..s, p}(u) (The NURBS Book, A2.2).
template <int p>
void BasisFunctions(int s, double u, int domain, double n[p + 1]) {
  double left[p + 1], right[p + 1];
  n[0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - Knot(s + 1 - j, domain);
    right[j] = Knot(s + j, domain) - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double temp = n[r] / (right[r + 1] + left[j - r]);
      n[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    n[j] = saved;
  }
}

// The knot span s holding u (t_s ≤ u < t_{s+1}, the last span closed), the four nonzero cubic
// basis values N_{s−3..s}(u) and their derivatives, from the quadratic ones:
// N′_{i,3} = 3·(N_{i,2}/(t_{i+3} − t_i) − N_{i+1,2}/(t_{i+4} − t_{i+1})).
int CubicBasis(double u, int domain, double n[4], double dn[4]) {
  const int s = 3 + std::clamp(static_cast<int>(std::floor(u)), 0, domain - 1);
  BasisFunctions<3>(s, u, domain, n);
  double n2[3];
  BasisFunctions<2>(s, u, domain, n2);
  for (int r = 0; r <= 3; ++r) {
    const int i = s - 3 + r;
    double d = 0.0;
    if (r >= 1) d += n2[r - 1] / (Knot(i + 3, domain) - Knot(i, domain));
    if (r <= 2) d -= n2[r] / (Knot(i + 4, domain) - Knot(i + 1, domain));
    dn[r] = 3.0 * d;
  }
  return s;
}

// ---- the root of a motion ----

// The motion's root: body 0 on a free or free_euler joint to the world.
Status CheckRoot(const Motion& motion) {
  const Status ok = motion.Check();
  if (!ok.ok()) return ok;
  const CharacterModel& model = *motion.model;
  if (model.bodies.empty() || model.bodies[0].parent != -1 ||
      (model.bodies[0].joint.type != JointType::kFree &&
       model.bodies[0].joint.type != JointType::kFreeEuler)) {
    const std::string joint = model.bodies.empty()
                                  ? std::string("no bodies")
                                  : "its first body '" + model.bodies[0].name + "' on a " +
                                        std::string(JointTypeName(model.bodies[0].joint.type)) +
                                        " joint";
    return Status::Error(motion.Describe() + " has no root translation (" + joint +
                         "): the path warper moves the root, a free or free_euler joint to the "
                         "world");
  }
  if (motion.frame_count() < 2) {
    return Status::Error(motion.Describe() + " has " + std::to_string(motion.frame_count()) +
                         " frame(s); a path needs at least 2");
  }
  return Status::Ok();
}

struct RootPose {
  Eigen::Quaterniond rotation;
  Vector3d position;
};

Eigen::Quaterniond QuatAt(const double* q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]); }

std::array<Vector3d, 3> Axes(const Joint& joint) {
  return {joint.axes[0], joint.axes[1], joint.axes[2]};
}

RootPose RootOf(const CharacterModel& model, const double* q) {
  const Body& root = model.bodies[0];
  if (root.joint.type == JointType::kFree) {
    return {QuatAt(q + 3), Vector3d(q[0], q[1], q[2])};
  }
  // free_euler: translations along the joint frame's axes, then the three rotations
  const Eigen::Matrix3d R0 = root.orientation.toRotationMatrix();
  return {root.orientation * EulerToQuaternion(Axes(root.joint), Vector3d(q[3], q[4], q[5])),
          root.offset + R0 * Vector3d(q[0], q[1], q[2])};
}

// Writes a new root pose into q; an Euler root takes the angles nearest `hint` (the previous
// frame's), as the digest's BVH note asks, so the channels stay continuous.
// Without a turn the rotation coordinates are left as they are, bit for bit (digest test 5).
void SetRoot(const CharacterModel& model, const RootPose& pose, bool turned, const double* hint,
             double* q) {
  const Body& root = model.bodies[0];
  if (root.joint.type == JointType::kFree) {
    q[0] = pose.position.x();
    q[1] = pose.position.y();
    q[2] = pose.position.z();
    if (!turned) return;
    q[3] = pose.rotation.w();
    q[4] = pose.rotation.x();
    q[5] = pose.rotation.y();
    q[6] = pose.rotation.z();
    return;
  }
  const Eigen::Matrix3d R0 = root.orientation.toRotationMatrix();
  const Vector3d t = R0.transpose() * (pose.position - root.offset);
  for (int k = 0; k < 3; ++k) q[k] = t[k];
  if (!turned) return;
  const Vector3d angles =
      QuaternionToEuler(Axes(root.joint), root.orientation.conjugate() * pose.rotation,
                        Vector3d(hint[3], hint[4], hint[5]));
  for (int k = 0; k < 3; ++k) q[3 + k] = angles[k];
}

Eigen::Quaterniond Yaw(double angle) {
  return Eigen::Quaterniond(std::cos(angle / 2), 0.0, 0.0, std::sin(angle / 2));
}

// The root body's facing in its own frame: the feet's heel → toe direction at the neutral pose,
// horizontal, where the model has feet; else the body's x axis.
Vector3d FacingAxis(const CharacterModel& model) {
  auto feet = DefaultFeet(model);
  if (!feet.ok()) return Vector3d::UnitX();
  Kinematics<double> kin;
  const Eigen::VectorXd q = model.NeutralQ();
  ForwardKinematics(model, q.data(), kin);
  Vector3d forward = Vector3d::Zero();
  for (const PlantEffector& foot : feet.value()) {
    const PlantPoint* heel = nullptr;
    const PlantPoint* toe = nullptr;
    for (const PlantPoint& p : foot.points) {
      if (p.name.rfind("heel", 0) == 0) heel = &p;
      if (p.name.rfind("toe_", 0) == 0 && p.name.rfind("toe_tip", 0) != 0) toe = &p;
    }
    if (heel && toe) {
      forward +=
          PointPosition(kin, toe->body, toe->local) - PointPosition(kin, heel->body, heel->local);
    }
  }
  forward.z() = 0.0;
  if (forward.norm() < 1e-9) return Vector3d::UnitX();
  return kin.body[0].R.transpose() * forward.normalized();
}

double HeadingOf(const Eigen::Quaterniond& rotation, const Vector3d& forward) {
  const Vector3d f = rotation * forward;
  return std::atan2(f.y(), f.x());
}

}  // namespace

// ---- PathCurve ----

Result<PathCurve> PathCurve::BSpline(std::vector<Vector2d> control_points) {
  if (control_points.size() < 4) {
    return Status::Error("path: a cubic B-spline needs at least 4 control points, got " +
                         std::to_string(control_points.size()) +
                         " (give more, or a polyline for fewer)");
  }
  for (size_t i = 0; i < control_points.size(); ++i) {
    if (!Finite(control_points[i])) {
      return Status::Error("path: control point " + std::to_string(i) + " is " +
                           Point2(control_points[i]) + "; every coordinate must be finite");
    }
  }
  PathCurve p;
  p.kind_ = Kind::kBSpline;
  p.points_ = std::move(control_points);
  return p;
}

Result<PathCurve> PathCurve::Polyline(std::vector<Vector2d> vertices) {
  if (vertices.size() < 2) {
    return Status::Error("path: a polyline needs at least 2 vertices, got " +
                         std::to_string(vertices.size()));
  }
  PathCurve p;
  p.kind_ = Kind::kPolyline;
  p.lengths_.assign(1, 0.0);
  for (size_t i = 0; i < vertices.size(); ++i) {
    if (!Finite(vertices[i])) {
      return Status::Error("path: vertex " + std::to_string(i) + " is " + Point2(vertices[i]) +
                           "; every coordinate must be finite");
    }
    if (i == 0) continue;
    const double d = (vertices[i] - vertices[i - 1]).norm();
    if (!(d > 1e-12)) {
      return Status::Error("path: vertices " + std::to_string(i - 1) + " and " + std::to_string(i) +
                           " are both " + Point2(vertices[i]) +
                           "; a polyline's segments must have a length");
    }
    p.lengths_.push_back(p.lengths_.back() + d);
  }
  p.points_ = std::move(vertices);
  return p;
}

Result<PathCurve> PathCurve::Line(const Vector2d& from, const Vector2d& to) {
  return Polyline({from, to});
}

Result<PathCurve> PathCurve::Arc(const Vector2d& start, double heading, double radius,
                                 double sweep) {
  if (!Finite(start) || !std::isfinite(heading)) {
    return Status::Error("path: an arc's start " + Point2(start) + " and heading " + Num(heading) +
                         " must be finite");
  }
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    return Status::Error("path: an arc's radius is " + Num(radius) +
                         " m; it must be > 0 and finite");
  }
  if (!(std::abs(sweep) > 0.0) || !std::isfinite(sweep)) {
    return Status::Error("path: an arc's sweep is " + Num(sweep) +
                         " rad; it must be nonzero and finite (> 0 turns left, < 0 right)");
  }
  PathCurve p;
  p.kind_ = Kind::kArc;
  const double side = sweep > 0 ? 1.0 : -1.0;
  // the centre lies on the side the arc turns to
  p.center_ = start + radius * side * Vector2d(-std::sin(heading), std::cos(heading));
  p.radius_ = radius;
  p.start_angle_ = heading - side * kPi / 2;
  p.sweep_ = sweep;
  return p;
}

std::string_view PathCurve::KindName() const {
  switch (kind_) {
    case Kind::kBSpline:
      return "bspline";
    case Kind::kPolyline:
      return "polyline";
    case Kind::kArc:
      return "arc";
  }
  return "?";
}

double PathCurve::Domain() const {
  switch (kind_) {
    case Kind::kBSpline:
      return static_cast<double>(points_.size()) - 3.0;
    case Kind::kPolyline:
      return lengths_.back();
    case Kind::kArc:
      return radius_ * std::abs(sweep_);
  }
  return 0.0;
}

Vector2d PathCurve::Point(double u) const {
  u = std::clamp(u, 0.0, Domain());
  switch (kind_) {
    case Kind::kBSpline: {
      double n[4], dn[4];
      const int s = CubicBasis(u, static_cast<int>(points_.size()) - 3, n, dn);
      Vector2d c = Vector2d::Zero();
      for (int r = 0; r < 4; ++r) c += n[r] * points_[static_cast<size_t>(s - 3 + r)];
      return c;
    }
    case Kind::kPolyline: {
      const size_t k = std::min<size_t>(
          static_cast<size_t>(std::upper_bound(lengths_.begin(), lengths_.end(), u) -
                              lengths_.begin()),
          lengths_.size() - 1);
      const double a = lengths_[k - 1], b = lengths_[k];
      const double t = (u - a) / (b - a);
      return points_[k - 1] + t * (points_[k] - points_[k - 1]);
    }
    case Kind::kArc: {
      const double angle = start_angle_ + (sweep_ > 0 ? 1.0 : -1.0) * u / radius_;
      return center_ + radius_ * Vector2d(std::cos(angle), std::sin(angle));
    }
  }
  return Vector2d::Zero();
}

Vector2d PathCurve::Derivative(double u) const {
  u = std::clamp(u, 0.0, Domain());
  switch (kind_) {
    case Kind::kBSpline: {
      double n[4], dn[4];
      const int s = CubicBasis(u, static_cast<int>(points_.size()) - 3, n, dn);
      Vector2d d = Vector2d::Zero();
      for (int r = 0; r < 4; ++r) d += dn[r] * points_[static_cast<size_t>(s - 3 + r)];
      return d;
    }
    case Kind::kPolyline: {
      const size_t k = std::min<size_t>(
          static_cast<size_t>(std::upper_bound(lengths_.begin(), lengths_.end(), u) -
                              lengths_.begin()),
          lengths_.size() - 1);
      return (points_[k] - points_[k - 1]) / (lengths_[k] - lengths_[k - 1]);
    }
    case Kind::kArc: {
      const double side = sweep_ > 0 ? 1.0 : -1.0;
      const double angle = start_angle_ + side * u / radius_;
      return side * Vector2d(-std::sin(angle), std::cos(angle));
    }
  }
  return Vector2d::Zero();
}

std::vector<double> PathCurve::Basis(double u) const {
  std::vector<double> w(points_.size(), 0.0);
  u = std::clamp(u, 0.0, Domain());
  if (kind_ == Kind::kBSpline) {
    double n[4], dn[4];
    const int s = CubicBasis(u, static_cast<int>(points_.size()) - 3, n, dn);
    for (int r = 0; r < 4; ++r) w[static_cast<size_t>(s - 3 + r)] = n[r];
  } else if (kind_ == Kind::kPolyline) {
    const size_t k =
        std::min<size_t>(static_cast<size_t>(std::upper_bound(lengths_.begin(), lengths_.end(), u) -
                                             lengths_.begin()),
                         lengths_.size() - 1);
    const double t = (u - lengths_[k - 1]) / (lengths_[k] - lengths_[k - 1]);
    w[k - 1] = 1.0 - t;
    w[k] = t;
  }
  return w;
}

Result<PathCurve> PathCurve::Transformed(const Eigen::Matrix2d& linear,
                                         const Vector2d& translation) const {
  if (!linear.allFinite() || !Finite(translation)) {
    return Status::Error("path: a transform must be finite");
  }
  if (kind_ == Kind::kArc) {
    // a similarity keeps a circle a circle: LᵀL = s²·I
    const Eigen::Matrix2d g = linear.transpose() * linear;
    const double s2 = 0.5 * g.trace();
    if (!(s2 > 0.0) || (g - s2 * Eigen::Matrix2d::Identity()).norm() > 1e-9 * s2) {
      return Status::Error(
          "path: an arc can only be moved by a rotation, reflection and uniform scale; this map "
          "stretches it unevenly (give the curve as a B-spline or polyline instead)");
    }
    const Vector2d start = Point(0.0);
    const Vector2d dir = linear * Derivative(0.0);
    const double flip = linear.determinant() < 0 ? -1.0 : 1.0;
    return Arc(linear * start + translation, std::atan2(dir.y(), dir.x()), radius_ * std::sqrt(s2),
               sweep_ * flip);
  }
  std::vector<Vector2d> moved = points_;
  for (Vector2d& p : moved) p = linear * p + translation;
  return kind_ == Kind::kBSpline ? BSpline(std::move(moved)) : Polyline(std::move(moved));
}

Result<PathCurve> PathCurve::WithControlPoints(std::vector<Vector2d> points) const {
  if (kind_ == Kind::kArc) {
    return Status::Error("path: an arc has no control points to set");
  }
  if (points.size() != points_.size()) {
    return Status::Error("path: " + std::to_string(points.size()) + " control points given for a " +
                         std::string(KindName()) + " of " + std::to_string(points_.size()));
  }
  return kind_ == Kind::kBSpline ? BSpline(std::move(points)) : Polyline(std::move(points));
}

// ---- arc length ----

namespace {

// 5-point Gauss–Legendre on [0, 1]
constexpr std::array<double, 5> kGaussNodes = {0.04691007703066800, 0.23076534494715845, 0.5,
                                               0.76923465505284155, 0.95308992296933200};
constexpr std::array<double, 5> kGaussWeights = {0.11846344252809454, 0.23931433524968324,
                                                 0.28444444444444444, 0.23931433524968324,
                                                 0.11846344252809454};

double Integrate(const PathCurve& path, double a, double b) {
  double sum = 0.0;
  for (size_t k = 0; k < kGaussNodes.size(); ++k) {
    sum += kGaussWeights[k] * path.Derivative(a + (b - a) * kGaussNodes[k]).norm();
  }
  return sum * (b - a);
}

int Pieces(const PathCurve& path) {
  switch (path.kind()) {
    case PathCurve::Kind::kBSpline:
      return static_cast<int>(path.control_points().size()) - 3;
    case PathCurve::Kind::kPolyline:
      return static_cast<int>(path.control_points().size()) - 1;
    case PathCurve::Kind::kArc:
      return std::max(1, static_cast<int>(std::ceil(std::abs(path.arc_sweep()) / (kPi / 2))));
  }
  return 1;
}

}  // namespace

ArcLength::ArcLength(PathCurve path, int subintervals) : path_(std::move(path)) {
  const int n = std::max(1, subintervals) * Pieces(path_);
  const double U = path_.Domain();
  table_u_.resize(static_cast<size_t>(n) + 1);
  table_s_.resize(static_cast<size_t>(n) + 1);
  table_u_[0] = 0.0;
  table_s_[0] = 0.0;
  for (int k = 1; k <= n; ++k) {
    table_u_[static_cast<size_t>(k)] = k == n ? U : U * k / n;
    table_s_[static_cast<size_t>(k)] =
        table_s_[static_cast<size_t>(k - 1)] +
        Integrate(path_, table_u_[static_cast<size_t>(k - 1)], table_u_[static_cast<size_t>(k)]);
  }
}

double ArcLength::At(double u) const {
  u = std::clamp(u, 0.0, path_.Domain());
  const size_t k = std::min(
      static_cast<size_t>(std::upper_bound(table_u_.begin(), table_u_.end(), u) - table_u_.begin()),
      table_u_.size() - 1);
  return table_s_[k - 1] + Integrate(path_, table_u_[k - 1], u);
}

double ArcLength::Invert(double s) const {
  if (s <= 0.0) return 0.0;
  if (s >= Total()) return path_.Domain();
  const size_t k = std::min(
      static_cast<size_t>(std::upper_bound(table_s_.begin(), table_s_.end(), s) - table_s_.begin()),
      table_s_.size() - 1);
  double lo = table_u_[k - 1], hi = table_u_[k];
  // start from the linear guess inside the bracket; Newton with S′ = ‖c′‖, bisecting whenever a
  // step leaves the bracket or the tangent vanishes
  const double span = table_s_[k] - table_s_[k - 1];
  double u = span > 0 ? lo + (hi - lo) * (s - table_s_[k - 1]) / span : lo;
  for (int it = 0; it < 60; ++it) {
    const double f = table_s_[k - 1] + Integrate(path_, table_u_[k - 1], u) - s;
    if (std::abs(f) <= 1e-13) break;
    if (f > 0)
      hi = u;
    else
      lo = u;
    const double d = path_.Derivative(u).norm();
    double next = d > kTangentEpsilon ? u - f / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (hi - lo <= 1e-15 * std::max(1.0, path_.Domain())) break;
    u = next;
  }
  return u;
}

// ---- the fit ----

Result<PathFit> FitPath(const std::vector<Vector2d>& samples, double fps,
                        const PathFitOptions& options) {
  const int nc = options.control_points;
  if (nc < 4) {
    return Status::Error("path fit: control_points is " + std::to_string(nc) +
                         "; a cubic B-spline needs at least 4");
  }
  const size_t n = samples.size();
  if (n < static_cast<size_t>(nc)) {
    return Status::Error("path fit: " + std::to_string(n) + " samples for " + std::to_string(nc) +
                         " control points; give at least as many samples as control points");
  }
  if (!(fps > 0) || !std::isfinite(fps)) {
    return Status::Error("path fit: fps is " + Num(fps) + "; it must be > 0");
  }
  for (size_t i = 0; i < n; ++i) {
    if (!Finite(samples[i])) {
      return Status::Error("path fit: sample " + std::to_string(i) + " is " + Point2(samples[i]) +
                           "; every coordinate must be finite");
    }
  }
  // the parameter comes from a smoothed copy (σ = smoothing s), so sway does not count as travel;
  // the fit itself is to the samples as they are. Past the ends the samples are reflected
  // through the end point (x₋ₖ = 2x₀ − xₖ), which keeps a straight, steady start where it is
  // (a window cut short at the ends would pull the ends inward by about σ·speed)
  std::vector<Vector2d> smooth(samples);
  const double sigma = options.smoothing * fps;
  if (sigma > 1e-9) {
    const long half = std::min(static_cast<long>(std::ceil(3 * sigma)), static_cast<long>(n) - 1);
    std::vector<double> kernel(static_cast<size_t>(half) + 1);
    double total = 0.0;
    for (long k = 0; k <= half; ++k) {
      kernel[static_cast<size_t>(k)] =
          std::exp(-0.5 * static_cast<double>(k * k) / (sigma * sigma));
      total += (k == 0 ? 1.0 : 2.0) * kernel[static_cast<size_t>(k)];
    }
    const long last = static_cast<long>(n) - 1;
    auto at = [&](long j) -> Vector2d {
      if (j < 0) return 2.0 * samples[0] - samples[static_cast<size_t>(-j)];
      if (j > last)
        return 2.0 * samples[static_cast<size_t>(last)] -
               samples[static_cast<size_t>(2 * last - j)];
      return samples[static_cast<size_t>(j)];
    };
    for (long i = 0; i <= last; ++i) {
      Vector2d sum = Vector2d::Zero();
      for (long k = -half; k <= half; ++k)
        sum += kernel[static_cast<size_t>(std::abs(k))] * at(i + k);
      smooth[static_cast<size_t>(i)] = sum / total;
    }
  }
  std::vector<double> lambda(n, 0.0);
  for (size_t i = 1; i < n; ++i) lambda[i] = lambda[i - 1] + (smooth[i] - smooth[i - 1]).norm();
  const double travel = lambda.back();
  if (!(travel >= options.min_travel)) {
    return Status::Error("path fit: the motion travels " + Num(std::round(travel * 1e3) / 1e3, 3) +
                         " m (smoothed, horizontally); a fitted path needs at least " +
                         Num(options.min_travel, 3) +
                         " m (A15): give the path yourself, or lower min_travel");
  }
  const int U = nc - 3;
  PathFit fit;
  fit.travel = travel;
  fit.u.resize(n);
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(nc, nc);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nc, 2);
  for (size_t i = 0; i < n; ++i) {
    const double u = i + 1 == n ? U : U * lambda[i] / travel;
    fit.u[i] = u;
    double b[4], db[4];
    const int s = CubicBasis(u, U, b, db) - 3;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) normal(s + r, s + c) += b[r] * b[c];
      rhs.row(s + r) += b[r] * samples[i].transpose();
    }
  }
  // a small second-difference ridge keeps spans with few samples well posed (digest §2.3)
  const double mu = options.ridge * normal.trace() / nc;
  for (int j = 0; j + 2 < nc; ++j) {
    const std::array<double, 3> d2 = {1.0, -2.0, 1.0};
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c)
        normal(j + r, j + c) += mu * d2[static_cast<size_t>(r)] * d2[static_cast<size_t>(c)];
    }
  }
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
  const Eigen::MatrixXd c = ldlt.solve(rhs);
  if (ldlt.info() != Eigen::Success || !c.allFinite()) {
    return Status::Error("path fit: the least-squares system is singular (" + std::to_string(n) +
                         " samples, " + std::to_string(nc) + " control points)");
  }
  std::vector<Vector2d> points(static_cast<size_t>(nc));
  for (int j = 0; j < nc; ++j) points[static_cast<size_t>(j)] = c.row(j).transpose();
  fit.path = PathCurve::BSpline(std::move(points)).value();
  return fit;
}

Result<PathCurve> DragPath(const PathCurve& path, const std::vector<PathPin>& pins) {
  if (path.kind() == PathCurve::Kind::kArc) {
    return Status::Error(
        "path drag: an arc has no control points; fit a B-spline to it or give "
        "a polyline");
  }
  if (pins.empty()) return Status::Error("path drag: no pins given");
  const int m = static_cast<int>(pins.size());
  const int nc = static_cast<int>(path.control_points().size());
  Eigen::MatrixXd B(m, nc);
  Eigen::MatrixXd dg(m, 2);
  for (int k = 0; k < m; ++k) {
    const PathPin& pin = pins[static_cast<size_t>(k)];
    if (!(pin.u >= 0.0 && pin.u <= path.Domain()) || !Finite(pin.goal)) {
      return Status::Error("path drag: pin " + std::to_string(k) + " at u = " + Num(pin.u) +
                           " to " + Point2(pin.goal) + "; u must lie in [0, " + Num(path.Domain()) +
                           "] and the goal be finite");
    }
    const std::vector<double> row = path.Basis(pin.u);
    for (int j = 0; j < nc; ++j) B(k, j) = row[static_cast<size_t>(j)];
    dg.row(k) = (pin.goal - path.Point(pin.u)).transpose();
  }
  // ΔC = Bᵀ(BBᵀ)⁻¹Δg, the minimum-norm change (digest §3.1)
  const Eigen::MatrixXd G = B * B.transpose();
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(G);
  if (lu.rank() < m) {
    return Status::Error("path drag: the " + std::to_string(m) +
                         " pins are not independent (two at one u, or more pins than a span's "
                         "control points can serve); drop or move one");
  }
  const Eigen::MatrixXd dc = B.transpose() * lu.solve(dg);
  std::vector<Vector2d> points = path.control_points();
  for (int j = 0; j < nc; ++j) points[static_cast<size_t>(j)] += dc.row(j).transpose();
  return path.WithControlPoints(std::move(points));
}

// ---- the decomposition and Eq. 1 ----

Vector3d PathTransform::Apply(const Vector3d& w) const {
  const double c = std::cos(turn), s = std::sin(turn);
  const Vector2d r = w.head<2>() - from;
  return Vector3d(to.x() + c * r.x() - s * r.y(), to.y() + s * r.x() + c * r.y(), w.z());
}

Eigen::Quaterniond PathTransform::Rotation() const { return Yaw(turn); }

namespace {

// headings along the frames: the horizontal tangent's angle, held where the tangent vanishes,
// unwrapped against the previous frame; cusps where it jumps by more than 45°
void Headings(const PathCurve& path, PathFrames& frames, const std::vector<Vector2d>& tangents) {
  const size_t n = tangents.size();
  frames.heading.assign(n, 0.0);
  frames.cusps.clear();
  // the first frame with a tangent gives the start (a path that starts at a stop)
  double previous = 0.0;
  bool have = false;
  for (const Vector2d& t : tangents) {
    if (t.norm() >= kTangentEpsilon) {
      previous = std::atan2(t.y(), t.x());
      have = true;
      break;
    }
  }
  if (!have) {
    const Vector2d d = path.Derivative(0.5 * path.Domain());
    previous = std::atan2(d.y(), d.x());
  }
  for (size_t i = 0; i < n; ++i) {
    double theta = previous;
    if (tangents[i].norm() >= kTangentEpsilon) {
      const double raw = std::atan2(tangents[i].y(), tangents[i].x());
      const double jump = Wrap(raw - previous);
      if (i > 0 && std::abs(jump) > kCuspAngle) frames.cusps.push_back(static_cast<int>(i));
      theta = previous + jump;
    }
    frames.heading[i] = theta;
    previous = theta;
  }
}

void AddExtrapolated(std::vector<PlantInterval>& ranges, int frame) {
  if (!ranges.empty() && ranges.back().second == frame - 1) {
    ranges.back().second = frame;
  } else {
    ranges.emplace_back(frame, frame);
  }
}

}  // namespace

Result<PathWarper> PathWarper::Fit(Motion motion, const PathFitOptions& options) {
  const Status ok = CheckRoot(motion);
  if (!ok.ok()) return ok;
  std::vector<Vector2d> samples(motion.frame_count());
  for (size_t i = 0; i < samples.size(); ++i) {
    samples[i] = RootOf(*motion.model, motion.frame(i)).position.head<2>();
  }
  auto fit = FitPath(samples, motion.fps, options);
  if (!fit.ok()) return Status::Error(motion.Describe() + ": " + fit.status().message());
  PathWarper warper(std::move(motion), ArcLength(fit.value().path));
  warper.frames0_.u = std::move(fit.value().u);
  const Status tab = warper.Tabulate();
  if (!tab.ok()) return tab;
  return warper;
}

Result<PathWarper> PathWarper::WithPath(Motion motion, PathCurve initial) {
  const Status ok = CheckRoot(motion);
  if (!ok.ok()) return ok;
  PathWarper warper(std::move(motion), ArcLength(std::move(initial)));
  const size_t n = warper.motion_.frame_count();
  warper.frames0_.u.resize(n);
  const double total = warper.initial_.Total();
  for (size_t i = 0; i < n; ++i) {
    warper.frames0_.u[i] =
        warper.initial_.Invert(total * static_cast<double>(i) / static_cast<double>(n - 1));
  }
  const Status tab = warper.Tabulate();
  if (!tab.ok()) return tab;
  return warper;
}

Status PathWarper::Tabulate() {
  const CharacterModel& model = *motion_.model;
  const size_t n = motion_.frame_count();
  const PathCurve& path = initial_.path();
  forward_ = FacingAxis(model);
  frames0_.point.resize(n);
  std::vector<Vector2d> tangents(n);
  for (size_t i = 0; i < n; ++i) {
    frames0_.point[i] = path.Point(frames0_.u[i]);
    tangents[i] = path.Derivative(frames0_.u[i]);
  }
  Headings(path, frames0_, tangents);
  sigma_.resize(n);
  const double s0 = initial_.At(frames0_.u[0]);
  for (size_t i = 0; i < n; ++i) sigma_[i] = initial_.At(frames0_.u[i]) - s0;
  root_.resize(n);
  offsets_.resize(n);
  relative_heading_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const RootPose pose = RootOf(model, motion_.frame(i));
    root_[i] = pose.position;
    const double c = std::cos(frames0_.heading[i]), s = std::sin(frames0_.heading[i]);
    const Vector2d r = pose.position.head<2>() - frames0_.point[i];
    offsets_[i] = Vector3d(c * r.x() + s * r.y(), -s * r.x() + c * r.y(), pose.position.z());
    relative_heading_[i] = Wrap(HeadingOf(pose.rotation, forward_) - frames0_.heading[i]);
  }
  return Status::Ok();
}

Result<PathFrames> PathWarper::Frames(const PathCurve& path, const PathWarpOptions& options) const {
  if (!std::isfinite(options.s_off)) {
    return Status::Error("path warp: s_off is " + Num(options.s_off) + " m; it must be finite");
  }
  const size_t n = motion_.frame_count();
  PathFrames frames;
  frames.u.resize(n);
  frames.point.resize(n);
  std::vector<Vector2d> tangents(n);
  if (options.timing == PathWarpOptions::Timing::kTime) {
    // the original time → parameter map, rescaled to the new domain (A8); the same domain maps
    // onto itself exactly
    const double scale = path.Domain() / initial_.path().Domain();
    for (size_t i = 0; i < n; ++i) {
      frames.u[i] = std::min(frames0_.u[i] * scale, path.Domain());
      frames.point[i] = path.Point(frames.u[i]);
      tangents[i] = path.Derivative(frames.u[i]);
    }
    Headings(path, frames, tangents);
    return frames;
  }
  const ArcLength arc(path);
  const double total = arc.Total();
  const Vector2d start = path.Point(0.0), end = path.Point(path.Domain());
  auto unit = [](Vector2d t) {
    return t.norm() > kTangentEpsilon ? Vector2d(t.normalized()) : Vector2d::Zero();
  };
  const Vector2d start_dir = unit(path.Derivative(0.0)),
                 end_dir = unit(path.Derivative(path.Domain()));
  // arc length along the new path per frame: exact (s_off + σ_i), or the paper's Euler steps
  // u_{i+1} = u_i + Δσ_i/‖c′(u_i)‖ (first order, it drifts: digest §3.2) with their u kept
  std::vector<double> target(n), euler_u(n, -1.0);
  for (size_t i = 0; i < n; ++i) target[i] = options.s_off + sigma_[i];
  if (options.method == PathWarpOptions::ArcLengthMethod::kPaperEuler) {
    bool on = false;  // on the curve (or past its end) once the start is reached
    double u = 0.0, over = 0.0;
    for (size_t i = 0; i < n; ++i) {
      if (!on) {
        if (target[i] < 0) continue;  // before the start: extrapolated as in exact mode
        on = true;
        u = arc.Invert(target[i]);
        over = std::max(0.0, target[i] - total);
      } else if (u < path.Domain()) {
        const double speed = std::max(path.Derivative(u).norm(), kTangentEpsilon);
        u += (sigma_[i] - sigma_[i - 1]) / speed;
        if (u > path.Domain()) {
          over = (u - path.Domain()) * speed;
          u = path.Domain();
        }
      } else {
        over += sigma_[i] - sigma_[i - 1];
      }
      euler_u[i] = u;
      target[i] = u < path.Domain() ? arc.At(u) : total + over;
    }
  }
  for (size_t i = 0; i < n; ++i) {
    const double s = target[i];
    if (s > total) {
      frames.u[i] = path.Domain();
      frames.point[i] = end + (s - total) * end_dir;
      tangents[i] = end_dir;
      AddExtrapolated(frames.extrapolated, static_cast<int>(i));
    } else if (s < 0) {
      frames.u[i] = 0.0;
      frames.point[i] = start + s * start_dir;
      tangents[i] = start_dir;
      AddExtrapolated(frames.extrapolated, static_cast<int>(i));
    } else {
      frames.u[i] = euler_u[i] >= 0 ? euler_u[i] : arc.Invert(s);
      frames.point[i] = path.Point(frames.u[i]);
      tangents[i] = path.Derivative(frames.u[i]);
    }
  }
  Headings(path, frames, tangents);
  return frames;
}

Result<PathWarpResult> PathWarper::Apply(const PathCurve& path,
                                         const PathWarpOptions& options) const {
  auto frames = Frames(path, options);
  if (!frames.ok()) return frames.status();
  PathWarpResult result;
  result.frames = std::move(frames.value());
  result.motion = motion_;
  const CharacterModel& model = *motion_.model;
  const size_t n = motion_.frame_count();
  result.transforms.resize(n);
  for (size_t i = 0; i < n; ++i) {
    PathTransform& a = result.transforms[i];
    a.from = frames0_.point[i];
    a.to = result.frames.point[i];
    a.turn = options.rotate ? result.frames.heading[i] - frames0_.heading[i] : 0.0;
    const RootPose pose = RootOf(model, motion_.frame(i));
    // world-frame pre-multiplication by Rz(θ − θ0) (A9); the joints below are untouched
    const bool turned = a.turn != 0.0;
    const RootPose moved{turned ? (a.Rotation() * pose.rotation).normalized() : pose.rotation,
                         a.Apply(pose.position)};
    const double* hint = i > 0 ? result.motion.frame(i - 1) : motion_.frame(i);
    SetRoot(model, moved, turned, hint, result.motion.frame(i));
  }
  return result;
}

// ---- plants ----

Result<std::vector<PlantConstraint>> PlantConstraints(const Motion& motion) {
  const Status ok = motion.Check();
  if (!ok.ok()) return ok;
  const CharacterModel& model = *motion.model;
  auto feet = DefaultFeet(model);
  // which foot a point belongs to (-1: none), by the name DefaultFeet gives it
  std::map<std::string, int> foot_of;
  std::map<std::string, std::vector<PlantPoint>> foot_points;
  if (feet.ok()) {
    for (size_t f = 0; f < feet.value().size(); ++f) {
      for (const PlantPoint& p : feet.value()[f].points) {
        if (p.name.rfind("toe_tip", 0) == 0) continue;  // heel and toe only (A11)
        foot_of[p.name] = static_cast<int>(f);
        foot_points[feet.value()[f].name].push_back(p);
      }
    }
  }
  struct Raw {
    PlantPoint point;
    int first, last, foot;
    bool absolute;
  };
  std::vector<Raw> raw;
  bool annotated = false;
  for (size_t k = 0; k < motion.annotations.size(); ++k) {
    const MotionAnnotation& a = motion.annotations[k];
    if (a.kind != "plant" && a.kind != "constraint") continue;
    annotated = true;
    const bool absolute = a.note == "absolute";
    if (auto it = foot_points.find(a.effector); it != foot_points.end()) {
      for (const PlantPoint& p : it->second)
        raw.push_back({p, a.first, a.last, foot_of[p.name], absolute});
      continue;
    }
    auto effectors = PlantEffectors(model, {a.effector});
    if (!effectors.ok()) {
      return Status::Error(motion.Describe() + ", annotation " + std::to_string(k) + " (" + a.kind +
                           " of '" + a.effector + "', frames " + std::to_string(a.first) + "–" +
                           std::to_string(a.last) + "): " + effectors.status().message());
    }
    for (const PlantPoint& p : effectors.value()[0].points) {
      auto f = foot_of.find(p.name);
      raw.push_back({p, a.first, a.last, f == foot_of.end() ? -1 : f->second, absolute});
    }
  }
  if (!annotated) {
    auto plants = DetectPlants(motion);
    if (!plants.ok()) return Status::Error(motion.Describe() + ": " + plants.status().message());
    for (const PlantEffector& foot : feet.value()) {
      for (const PlantPoint& p : foot.points) {
        if (!foot_of.count(p.name)) continue;
        auto it = plants.value().points.find(p.name);
        if (it == plants.value().points.end()) continue;
        for (const auto& [first, last] : it->second)
          raw.push_back({p, first, last, foot_of[p.name], false});
      }
    }
  }
  // a plant is one foot's contact: overlapping (or touching) intervals of the same foot's points
  // merge into one, with one instant (A10); every other constraint is a plant of its own
  std::sort(raw.begin(), raw.end(), [](const Raw& a, const Raw& b) {
    return std::tie(a.foot, a.first, a.last) < std::tie(b.foot, b.first, b.last);
  });
  std::vector<PlantConstraint> out;
  int plant = -1, foot = -2, reach = -1;
  for (const Raw& r : raw) {
    if (r.foot < 0 || r.foot != foot || r.first > reach + 1) {
      ++plant;
      foot = r.foot;
      reach = r.last;
    } else {
      reach = std::max(reach, r.last);
    }
    out.push_back({r.point, r.first, r.last, plant, r.absolute});
  }
  return out;
}

Result<std::vector<PlantTarget>> PlantTargets(const Motion& original,
                                              const std::vector<PathTransform>& transforms,
                                              const std::vector<PlantConstraint>& constraints,
                                              PlantInstant instant) {
  const size_t n = original.frame_count();
  if (transforms.size() != n) {
    return Status::Error("plant targets: " + std::to_string(transforms.size()) +
                         " transforms for " + original.Describe() + " of " + std::to_string(n) +
                         " frames");
  }
  std::map<int, std::pair<int, int>> span;  // plant → its frames
  for (size_t k = 0; k < constraints.size(); ++k) {
    const PlantConstraint& c = constraints[k];
    if (c.first < 0 || c.last < c.first || c.last >= static_cast<int>(n) || c.point.body < 0 ||
        c.point.body >= static_cast<int>(original.model->bodies.size())) {
      return Status::Error("plant targets: constraint " + std::to_string(k) + " ('" + c.point.name +
                           "', frames " + std::to_string(c.first) + "–" + std::to_string(c.last) +
                           ", body " + std::to_string(c.point.body) + ") lies outside " +
                           original.Describe());
    }
    auto [it, fresh] = span.try_emplace(c.plant, c.first, c.last);
    if (!fresh) {
      it->second.first = std::min(it->second.first, c.first);
      it->second.second = std::max(it->second.second, c.last);
    }
  }
  std::vector<PlantTarget> out(constraints.size());
  Kinematics<double> kin;
  for (size_t k = 0; k < constraints.size(); ++k) {
    const PlantConstraint& c = constraints[k];
    const auto [first, last] = span[c.plant];
    PlantTarget& t = out[k];
    t.constraint = c;
    t.instant = instant == PlantInstant::kBegin ? first
                : instant == PlantInstant::kEnd ? last
                                                : (first + last) / 2;
    t.target.resize(static_cast<size_t>(c.last - c.first + 1));
    for (int i = c.first; i <= c.last; ++i) {
      ForwardKinematics(*original.model, original.frame(static_cast<size_t>(i)), kin);
      const Vector3d w = PointPosition(kin, c.point.body, c.point.local);
      t.target[static_cast<size_t>(i - c.first)] =
          c.absolute ? w : transforms[static_cast<size_t>(t.instant)].Apply(w);
    }
  }
  return out;
}

}  // namespace choreo::sdk
