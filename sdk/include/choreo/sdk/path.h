// Motion path editing (digest 003, Gleicher 2001): a motion's path in the ground plane, the moving
// frame it defines, the motion factored into path + detail, and the detail put back onto a new
// path (Eq. 1), with the footplant targets that cleanup restores.
//
// The digest is Y-up with +Z forward; the world is Z-up (docs/conventions.md), so here a path is a
// curve in the world's (x, y) plane, a heading θ is the angle of the path's horizontal tangent from
// +x about +z, the frame R(θ) = Rz(θ), and vertical is world z. Every formula of the digest carries
// over with Ry → Rz and yaw(d) = atan2(d_y, d_x).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <utility>
#include <vector>

#include "choreo/sdk/character.h"
#include "choreo/sdk/export.h"
#include "choreo/sdk/motion.h"
#include "choreo/sdk/plants.h"
#include "choreo/sdk/status.h"

namespace choreo::sdk {

// ---- curves ----

/// A curve in the ground plane with parameter u in [0, Domain()]. Evaluation outside the domain
/// clamps u. Copies are cheap (a few points). (PathCurve, not Path: sdk::Path is the PATH
/// parameter's spec in params.h; Python calls it choreo.Path.)
class CHOREO_SDK_API PathCurve {
 public:
  enum class Kind : int {
    kBSpline,   ///< clamped uniform cubic B-spline: knots {0,0,0,0,1,…,U,U,U,U}, U = n − 3
    kPolyline,  ///< straight segments, u = arc length
    kArc,       ///< an arc of a circle, u = arc length
  };

  /// A cubic B-spline on ≥ 4 control points; it starts at the first and ends at the last (A3).
  static Result<PathCurve> BSpline(std::vector<Eigen::Vector2d> control_points);
  /// Straight segments through ≥ 2 vertices, none of zero length.
  static Result<PathCurve> Polyline(std::vector<Eigen::Vector2d> vertices);
  /// The segment from `from` to `to` (a polyline of one segment).
  static Result<PathCurve> Line(const Eigen::Vector2d& from, const Eigen::Vector2d& to);
  /// The arc that leaves `start` along `heading` (rad) on a circle of `radius` (> 0 m) and turns
  /// through `sweep` rad (> 0 to the left, < 0 to the right; a circle is ±2π).
  static Result<PathCurve> Arc(const Eigen::Vector2d& start, double heading, double radius,
                               double sweep);

  Kind kind() const { return kind_; }
  /// The "bspline", "polyline" or "arc" of messages and reports.
  std::string_view KindName() const;
  /// U: the parameter runs over [0, U].
  double Domain() const;
  Eigen::Vector2d Point(double u) const;
  /// dc/du.
  Eigen::Vector2d Derivative(double u) const;
  /// Control points (B-spline) or vertices (polyline); empty for an arc.
  const std::vector<Eigen::Vector2d>& control_points() const { return points_; }
  /// The weight of each control point (vertex) in Point(u): the cubic B-spline basis, or the
  /// polyline's hat functions. Empty for an arc, which has no control points.
  std::vector<double> Basis(double u) const;
  /// The curve under x ↦ linear·x + translation: control points and vertices mapped (exact, by
  /// affine invariance); an arc only under a similarity (a rotation, reflection and uniform
  /// scale), else an error naming the map.
  Result<PathCurve> Transformed(const Eigen::Matrix2d& linear,
                                const Eigen::Vector2d& translation) const;
  /// The same curve with new control points (vertices): as many as before.
  Result<PathCurve> WithControlPoints(std::vector<Eigen::Vector2d> points) const;

  /// Arc: centre, radius, the angle of the start point seen from the centre, and the sweep.
  Eigen::Vector2d arc_center() const { return center_; }
  double arc_radius() const { return radius_; }
  double arc_start_angle() const { return start_angle_; }
  double arc_sweep() const { return sweep_; }

 private:
  Kind kind_ = Kind::kPolyline;
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> lengths_;  ///< polyline: cumulative length at each vertex
  Eigen::Vector2d center_ = Eigen::Vector2d::Zero();
  double radius_ = 0.0, start_angle_ = 0.0, sweep_ = 0.0;
};

/// The horizontal arc length S(u) = ∫₀ᵘ ‖c′(v)‖ dv of a path (digest §3.2, exact mode): a table of
/// 64 sub-intervals per knot span (per segment, per quarter turn of an arc), 5-point
/// Gauss–Legendre on each, inverted by Newton steps with a bisection fallback to 1e-10 m.
class CHOREO_SDK_API ArcLength {
 public:
  explicit ArcLength(PathCurve path, int subintervals = 64);
  const PathCurve& path() const { return path_; }
  double Total() const { return table_s_.back(); }
  /// S(u), u clamped to the domain.
  double At(double u) const;
  /// The u with S(u) = s, for s in [0, Total()] (clamped).
  double Invert(double s) const;

 private:
  PathCurve path_;
  std::vector<double> table_u_, table_s_;
};

// ---- the path of a motion ----

/// How FitPath abstracts a path from samples (digest §2.3; its defaults).
struct PathFitOptions {
  int control_points = 6;   ///< n_c ≥ 4
  double smoothing = 0.2;   ///< s: σ of the Gaussian smoothing the samples for u only
  double ridge = 1e-6;      ///< μ = ridge·trace(BᵀB)/n_c on the second differences
  double min_travel = 0.2;  ///< m: less smoothed travel than this is an error (A15)
};

/// A fitted path and the timing that goes with it.
struct PathFit {
  PathCurve path;
  std::vector<double> u;  ///< per sample: u0_i, proportional to the smoothed distance travelled
  double travel = 0.0;    ///< m: the smoothed samples' horizontal length
};

/// Least-squares cubic B-spline through horizontal samples taken at `fps`, with knots equally
/// spaced in arc length (digest §2.3). Errors: fewer samples than control points, fewer than 4
/// control points, too little travel (naming the travel and the least allowed).
CHOREO_SDK_API Result<PathFit> FitPath(const std::vector<Eigen::Vector2d>& samples, double fps,
                                       const PathFitOptions& options = {});

/// A pin of DragPath: the curve point at parameter `u` goes to `goal`.
struct PathPin {
  double u = 0.0;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
};

/// The minimum-norm change of the control points that puts every pinned curve point on its goal
/// (digest §3.1: ΔC = Bᵀ(BBᵀ)⁻¹Δg). Errors: an arc (no control points), no pins, pins whose
/// basis rows are dependent (two pins at one u), a u outside the domain.
CHOREO_SDK_API Result<PathCurve> DragPath(const PathCurve& path, const std::vector<PathPin>& pins);

/// How a new path is followed (digest §3.2–§3.3).
struct PathWarpOptions {
  enum class Timing : int { kTime, kArcLength };
  enum class ArcLengthMethod : int { kExact, kPaperEuler };
  Timing timing = Timing::kTime;
  ArcLengthMethod method = ArcLengthMethod::kExact;
  bool rotate = true;  ///< false: a displacement map on root translation (R = R0 = I)
  double s_off = 0.0;  ///< m, arc-length mode: where on the new path the motion starts
};

/// A path sampled along a motion: per frame the parameter, the point and the heading.
struct PathFrames {
  std::vector<double> u;
  std::vector<Eigen::Vector2d> point;  ///< p_i; on the end-tangent ray where extrapolated
  std::vector<double> heading;         ///< θ_i, rad, unwrapped (continuous from frame to frame)
  /// Frame intervals (inclusive) whose arc length lies before the path's start or past its end,
  /// placed on the tangent ray at that end with the heading held (A7).
  std::vector<PlantInterval> extrapolated;
  /// Frames where the heading jumps by more than 45° from the previous one (A17: a cusp or
  /// reversal of the new path; warned about, not fixed).
  std::vector<int> cusps;
};

/// Eq. 1 at one frame: A = T(p)·Rz(θ − θ0)·T(−p0), acting on the world (z is untouched).
struct CHOREO_SDK_API PathTransform {
  Eigen::Vector2d from = Eigen::Vector2d::Zero();  ///< p0_i
  Eigen::Vector2d to = Eigen::Vector2d::Zero();    ///< p_i
  double turn = 0.0;                               ///< θ_i − θ0_i, rad (0 without rotate)
  Eigen::Vector3d Apply(const Eigen::Vector3d& w) const;
  Eigen::Quaterniond Rotation() const;
};

/// What PathWarper::Apply returns.
struct PathWarpResult {
  Motion motion;                          ///< the re-pathed motion: only the root moves
  PathFrames frames;                      ///< the new path's frames
  std::vector<PathTransform> transforms;  ///< A_i per frame
};

/// The path-relative decomposition of one motion (recipe steps 2–4). It holds the motion, its
/// initial path and the per-frame tables d_i, relative headings, u0_i and σ_i; Apply puts the
/// detail onto any new path. Deterministic; nothing changes between calls.
class CHOREO_SDK_API PathWarper {
 public:
  /// The initial path fitted to the root's horizontal trajectory (digest §2.3). The motion's root
  /// is its first body, on a free or free_euler joint to the world; anything else is an error
  /// naming the motion and the joint ("has no root translation").
  static Result<PathWarper> Fit(Motion motion, const PathFitOptions& options = {});
  /// A path the user gives as the initial one, timed by the mean speed: frame i at the fraction
  /// i / (N − 1) of its arc length (digest test 8).
  static Result<PathWarper> WithPath(Motion motion, PathCurve initial);

  const Motion& motion() const { return motion_; }
  const PathCurve& initial_path() const { return initial_.path(); }
  const PathFrames& initial_frames() const { return frames0_; }
  /// σ_i: arc length along the initial path from frame 0, m.
  const std::vector<double>& progress() const { return sigma_; }
  /// d_i = R0_iᵀ(x_i − p0_i): the root in its path frame (x along the path, y to the left, z up).
  const std::vector<Eigen::Vector3d>& root_offsets() const { return offsets_; }
  /// The root's heading relative to the path, yaw(Q_i·forward) − θ0_i wrapped to (−π, π], where
  /// forward is the root body's horizontal facing at frame 0 in its own frame.
  const std::vector<double>& relative_headings() const { return relative_heading_; }
  /// World positions of the root origin (x_i).
  const std::vector<Eigen::Vector3d>& root_positions() const { return root_; }

  /// The new path's frames along this motion (recipe step 3): time mode maps u0 onto the new
  /// domain linearly; arc-length mode solves S(u_i) = s_off + σ_i (exactly or by the paper's
  /// Euler steps). Never NaN: frames off either end are extrapolated and reported.
  Result<PathFrames> Frames(const PathCurve& path, const PathWarpOptions& options = {}) const;
  /// Recipe steps 3–4: the frames, A_i and the motion with its root moved by A_i (Eq. 1); joint
  /// coordinates are copied bit for bit, annotations kept.
  Result<PathWarpResult> Apply(const PathCurve& path, const PathWarpOptions& options = {}) const;

 private:
  PathWarper(Motion motion, ArcLength initial)
      : motion_(std::move(motion)), initial_(std::move(initial)) {}
  Status Tabulate();

  Motion motion_;
  ArcLength initial_;
  PathFrames frames0_;
  std::vector<double> sigma_;
  std::vector<Eigen::Vector3d> root_, offsets_;
  std::vector<double> relative_heading_;
  Eigen::Vector3d forward_ = Eigen::Vector3d::UnitX();
};

// ---- footplant targets (digest §4.2) ----

/// One constrained point over one interval: a heel or toe of a plant.
struct PlantConstraint {
  PlantPoint point;  ///< the body-fixed point
  int first = 0;     ///< frames, inclusive
  int last = 0;
  int plant = 0;          ///< which plant it belongs to: its points share one instant t*
  bool absolute = false;  ///< held at its world position whatever the edit (A14)
};

/// The constraints of a motion's plants. Plants come from the motion's annotations of kind
/// "plant" when it has any (an effector naming a foot point, "heel_l", "toe_l", ..., constrains
/// that point; one naming a foot, "LeftFoot", constrains its heel and toe), else from
/// DetectPlants with its point plants. A plant is one foot's contact: the union of overlapping
/// heel and toe intervals of the same foot (A10). Errors name the annotation and what is allowed.
CHOREO_SDK_API Result<std::vector<PlantConstraint>> PlantConstraints(const Motion& motion);

/// Which instant of a plant moves it: its first, middle or last frame.
enum class PlantInstant : int { kBegin, kMid, kEnd };

/// A constraint's targets after an edit: target[k] = A_{t*}·w_{first+k} for a relative constraint,
/// w_{first+k} for an absolute one (w the original point).
struct PlantTarget {
  PlantConstraint constraint;
  int instant = 0;  ///< the frame t* of its plant
  std::vector<Eigen::Vector3d> target;
};

/// The targets of `constraints` on the original motion under the per-frame transforms.
CHOREO_SDK_API Result<std::vector<PlantTarget>> PlantTargets(
    const Motion& original, const std::vector<PathTransform>& transforms,
    const std::vector<PlantConstraint>& constraints, PlantInstant instant = PlantInstant::kMid);

}  // namespace choreo::sdk
