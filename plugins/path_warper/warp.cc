// choreo.path_warper.warp (see warp.h): the recipe of digest 003 §4.5 as one filter call.
#include "warp.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "choreo/sdk/plants.h"

namespace choreo::path_warper {

namespace {

constexpr sdk::ParamSpec kLine[] = {
    sdk::Vec2("from", "m", "(0, 0)", sdk::kAnyReal, "Start, world (x, y)."),
    sdk::Vec2("to", "m", "(1, 0)", sdk::kAnyReal, "End, world (x, y)."),
};
constexpr sdk::ParamSpec kCircle[] = {
    sdk::Real("radius", "m", 3.0, {1e-3, 1e6}, "Radius."),
    sdk::Enum("turn", "left", "left|right", "Which way it turns."),
    sdk::Real("turns", "1", 1.0, {1e-3, 1e3}, "How many times round: its length is turns·2πR."),
};
constexpr sdk::ParamSpec kArc[] = {
    sdk::Real("radius", "m", 3.0, {1e-3, 1e6}, "Radius."),
    sdk::Enum("turn", "left", "left|right", "Which way it turns."),
    sdk::Real("angle", "rad", std::numbers::pi / 2, {1e-6, 1e4}, "How far it turns."),
};
constexpr sdk::ParamSpec kArcAt[] = {
    sdk::Vec2("start", "m", "(0, 0)", sdk::kAnyReal, "Where it starts, world (x, y)."),
    sdk::Real("heading", "rad", 0.0, sdk::kAnyReal, "Its direction there, from +x about +z."),
    sdk::Real("radius", "m", 3.0, {1e-3, 1e6}, "Radius."),
    sdk::Real("sweep", "rad", std::numbers::pi / 2, {-1e4, 1e4},
              "How far it turns: > 0 to the left, < 0 to the right."),
};
constexpr sdk::ParamSpec kPaths[] = {
    sdk::Enum("auto", "fitted", "fitted", "The fitted path, unchanged (the identity edit)."),
    sdk::GridParam("bspline", "m", sdk::kAnyReal, {4, 0}, {2, 3},
                   "Control points (x, y) of a cubic B-spline (a z column is ignored: paths lie "
                   "on the floor)."),
    sdk::GridParam("polyline", "m", sdk::kAnyReal, {2, 0}, {2, 3}, "Vertices (x, y)."),
    sdk::RecordParam("line", kLine, "A straight segment."),
    sdk::RecordParam("circle", kCircle,
                     "A circle from the fitted path's start, along its start direction."),
    sdk::RecordParam("arc", kArc,
                     "An arc from the fitted path's start, along its start direction."),
    sdk::RecordParam("arc_at", kArcAt, "An arc anywhere (what a choreo.Path arc or circle gives)."),
};

std::string Num(double x) {
  std::ostringstream s;
  s.precision(4);
  s << x + 0.0;
  return s.str();
}

// "a bspline", "an arc"
std::string WithArticle(std::string_view kind) {
  return (kind.front() == 'a' ? "an " : "a ") + std::string(kind);
}

std::vector<Eigen::Vector2d> GridPoints(const sdk::Grid& grid) {
  std::vector<Eigen::Vector2d> out(grid.rows);
  for (uint32_t r = 0; r < grid.rows; ++r) out[r] = {grid.At(r, 0), grid.At(r, 1)};
  return out;
}

sdk::FilterArray PointsArray(std::string name, const std::vector<Eigen::Vector2d>& points) {
  sdk::FilterArray a{std::move(name), {points.size(), 2}, {}};
  for (const Eigen::Vector2d& p : points) a.values.insert(a.values.end(), {p.x(), p.y()});
  return a;
}

}  // namespace

sdk::FieldList<RepathSettings> RepathSettings::Fields() {
  using S = RepathSettings;
  return sdk::Fields<S>(
      sdk::Field("control_points", &S::control_points, {4, 1000},
                 "Control points of the path fitted to the motion (a cubic B-spline, knots "
                 "equally spaced in arc length)."),
      sdk::EnumField("mode", &S::mode, "time|arclength",
                     "time: the new path is followed on the old timing (edits change speed); "
                     "arclength: at the old speed along the path."),
      sdk::EnumField("cleanup", &S::cleanup, "none|pfik|pfik_filter",
                     "How the foot plants are restored: not at all, per-frame IK alone (snaps: "
                     "the negative control), or per-frame IK + B-spline displacement filter."),
      sdk::EnumField("plant_target", &S::plant_target, "begin|mid|end",
                     "The instant of each plant whose transform moves the whole plant."));
}

sdk::FieldList<WarpSettings> WarpSettings::Fields() {
  using S = WarpSettings;
  return sdk::Fields<S>(
      sdk::Field("path", &S::path, kPaths,
                 "The new path: 'auto' (the fitted one), a list of control points, or "
                 "{'line': ...}, {'circle': ...}, {'arc': ...}, {'arc_at': ...}, "
                 "{'polyline': [...]}, {'bspline': [...]} in the world's ground plane."),
      sdk::Embed(&S::repath),
      sdk::EnumField("arclength_method", &S::arclength_method, "exact|paper_euler",
                     "Arc-length inversion: exact (Newton on a Gauss–Legendre table) or the "
                     "paper's Euler steps (drifts)."),
      sdk::Field("rotate", &S::rotate,
                 "Turn the motion with the path; false is a displacement map on the root."),
      sdk::Field("s_off", &S::s_off, "m", sdk::kAnyReal,
                 "arclength mode: where on the new path the motion starts (slides it)."));
}

sdk::Result<sdk::PathCurve> CurveFromParameter(const sdk::Tagged& path,
                                               const sdk::PathWarper& fitted) {
  const std::string at = "parameter 'path'." + path.tag + ": ";
  auto prefixed = [&](sdk::Result<sdk::PathCurve> r) -> sdk::Result<sdk::PathCurve> {
    if (r.ok()) return r;
    return sdk::Status::Error(at + r.status().message());
  };
  if (path.tag == "auto") return fitted.initial_path();
  if (path.tag == "bspline") {
    return prefixed(sdk::PathCurve::BSpline(GridPoints(std::get<sdk::Grid>(path.value()))));
  }
  if (path.tag == "polyline") {
    return prefixed(sdk::PathCurve::Polyline(GridPoints(std::get<sdk::Grid>(path.value()))));
  }
  const sdk::Record& r = std::get<sdk::Record>(path.value());
  if (path.tag == "line") {
    const glm::dvec2 a = std::get<glm::dvec2>(r.Get("from")), b = std::get<glm::dvec2>(r.Get("to"));
    return prefixed(sdk::PathCurve::Line({a.x, a.y}, {b.x, b.y}));
  }
  if (path.tag == "arc_at") {
    const glm::dvec2 start = std::get<glm::dvec2>(r.Get("start"));
    return prefixed(sdk::PathCurve::Arc({start.x, start.y}, std::get<double>(r.Get("heading")),
                                        std::get<double>(r.Get("radius")),
                                        std::get<double>(r.Get("sweep"))));
  }
  // circle and arc: from the fitted path's first frame along its direction there (digest test 6)
  const double radius = std::get<double>(r.Get("radius"));
  const double side = std::get<std::string>(r.Get("turn")) == "left" ? 1.0 : -1.0;
  const double sweep = path.tag == "circle"
                           ? 2 * std::numbers::pi * std::get<double>(r.Get("turns"))
                           : std::get<double>(r.Get("angle"));
  return prefixed(sdk::PathCurve::Arc(fitted.initial_frames().point[0],
                                      fitted.initial_frames().heading[0], radius, side * sweep));
}

WarpFilter::WarpFilter(const WarpSettings& settings, sdk::Host& host)
    : settings_(settings), host_(host) {}

sdk::Result<sdk::Motion> WarpFilter::Apply(const sdk::Motion& input, sdk::FilterContext& context) {
  // recipe step 2: the initial path and the path-relative tables
  sdk::PathFitOptions fit;
  fit.control_points = static_cast<int>(settings_.repath.control_points);
  auto warper = sdk::PathWarper::Fit(input, fit);
  if (!warper.ok()) return warper.status();
  // step 3: the new path and its frames; step 4: Eq. 1
  auto curve = CurveFromParameter(settings_.path, warper.value());
  if (!curve.ok()) return curve.status();
  sdk::PathWarpOptions options;
  options.timing = settings_.repath.mode;
  options.method = settings_.arclength_method;
  options.rotate = settings_.rotate;
  options.s_off = settings_.s_off;
  auto warped = warper.value().Apply(curve.value(), options);
  if (!warped.ok()) return warped.status();
  sdk::PathWarpResult& result = warped.value();
  context.Progress(0.2, 1, 0.0);

  sdk::FilterReport& report = context.report;
  report.residual_unit = "m";
  report.arrays.push_back(
      PointsArray("fitted_path", warper.value().initial_path().control_points()));
  report.arrays.push_back(PointsArray("path_control_points", curve.value().control_points()));
  report.arrays.push_back(PointsArray("path_points", result.frames.point));
  report.intervals.emplace_back("extrapolated", result.frames.extrapolated);
  std::vector<std::pair<int, int>> cusps;
  for (int i : result.frames.cusps) cusps.emplace_back(i, i);
  report.intervals.emplace_back("cusps", cusps);
  const sdk::ArcLength fitted_length(warper.value().initial_path());
  const sdk::ArcLength new_length(curve.value());
  report.values.emplace_back("fitted_path_length", fitted_length.Total());
  report.values.emplace_back("path_length", new_length.Total());
  int extrapolated = 0;
  for (const auto& [first, last] : result.frames.extrapolated) extrapolated += last - first + 1;
  report.values.emplace_back("extrapolated_frames", extrapolated);
  report.values.emplace_back("cusps", static_cast<double>(cusps.size()));
  if (extrapolated > 0) {
    host_.Log(sdk::LogLevel::kWarning,
              std::to_string(extrapolated) + " of " + std::to_string(input.frame_count()) +
                  " frames of " + input.Describe() + " lie off the new path's ends (it is " +
                  Num(new_length.Total()) + " m long); they run on along its end tangent");
  }
  if (!cusps.empty()) {
    host_.Log(sdk::LogLevel::kWarning,
              "the new path turns by more than 45° in one frame at frame " +
                  std::to_string(cusps.front().first) +
                  (cusps.size() > 1 ? " and " + std::to_string(cusps.size() - 1) + " more" : "") +
                  " (a cusp or a fold): the character turns on the spot there");
  }

  // step 5: plant targets from one instant per plant, then the cleanup
  auto constraints = sdk::PlantConstraints(input);
  if (!constraints.ok()) {
    if (settings_.repath.cleanup == CleanupMethod::kNone) {
      report.summary = "re-pathed onto " + WithArticle(curve.value().KindName()) + ", no cleanup";
      return std::move(result.motion);
    }
    return sdk::Status::Error(constraints.status().message() +
                              " (the cleanup needs the feet; cleanup='none' skips it)");
  }
  auto targets = sdk::PlantTargets(input, result.transforms, constraints.value(),
                                   settings_.repath.plant_target);
  if (!targets.ok()) return targets.status();
  CleanupReport before;
  MeasureTargets(result.motion, targets.value(), before);
  report.values.emplace_back("max_target_error_before", before.max_target_error);
  report.values.emplace_back("max_plant_drift_before", before.max_plant_drift);
  std::vector<std::pair<int, int>> plants;
  int scalars = 0;
  for (const sdk::PlantTarget& t : targets.value()) {
    const int p = t.constraint.plant;
    if (static_cast<int>(plants.size()) <= p)
      plants.resize(static_cast<size_t>(p) + 1, {1 << 30, -1});
    plants[static_cast<size_t>(p)].first =
        std::min(plants[static_cast<size_t>(p)].first, t.constraint.first);
    plants[static_cast<size_t>(p)].second =
        std::max(plants[static_cast<size_t>(p)].second, t.constraint.last);
    scalars += 3 * (t.constraint.last - t.constraint.first + 1);
  }
  report.intervals.emplace_back("plants", plants);
  report.values.emplace_back("plants", static_cast<double>(plants.size()));
  report.values.emplace_back("constrained_scalars", scalars);

  sdk::Motion out = std::move(result.motion);
  CleanupReport after = before;
  if (context.Cancelled()) {
    report.best_so_far = true;
  } else if (settings_.repath.cleanup != CleanupMethod::kNone) {
    CleanupOptions cleanup;
    cleanup.method = settings_.repath.cleanup;
    after = CleanupReport{};
    auto cleaned = Cleanup(out, targets.value(), cleanup, after);
    if (!cleaned.ok()) return cleaned.status();
    out = std::move(cleaned.value());
    report.iterations = after.levels;
    for (const std::string& w : after.warnings) host_.Log(sdk::LogLevel::kWarning, w);
  }
  report.values.emplace_back("max_target_error", after.max_target_error);
  report.values.emplace_back("max_plant_drift", after.max_plant_drift);
  report.values.emplace_back("max_root_lowering", after.max_root_lowering);
  report.arrays.push_back(
      {"constraint_error", {after.constraint_error.size()}, after.constraint_error});
  report.residual = after.max_target_error;
  report.converged =
      settings_.repath.cleanup == CleanupMethod::kNone || after.max_target_error <= 1e-3;

  // plants the detector found go out as annotations, for the user to check and correct by hand
  const bool annotated = std::any_of(
      input.annotations.begin(), input.annotations.end(),
      [](const sdk::MotionAnnotation& a) { return a.kind == "plant" || a.kind == "constraint"; });
  if (!annotated) {
    for (const sdk::PlantConstraint& c : constraints.value()) {
      out.annotations.push_back({c.point.name, "plant", c.first, c.last, "detected"});
    }
  }
  const char* cleanup_names[] = {"no cleanup", "per-frame IK", "PFIK+F"};
  report.summary =
      "re-pathed onto " + WithArticle(curve.value().KindName()) + " (" + Num(new_length.Total()) +
      " m, " +
      (settings_.repath.mode == sdk::PathWarpOptions::Timing::kTime ? "time" : "arc-length") +
      " mode), " + std::to_string(plants.size()) + " plants, " +
      cleanup_names[static_cast<int>(settings_.repath.cleanup)] + ": worst target " +
      Num(before.max_target_error * 1e3) + " mm → " + Num(after.max_target_error * 1e3) + " mm";
  context.Progress(1.0, std::max(1, report.iterations), report.residual);
  return out;
}

}  // namespace choreo::path_warper
