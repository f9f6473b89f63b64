// choreo.Path: sdk::PathCurve for notebooks and scenes (path.h). A path is a value: every edit
// returns a new one. Handed to a filter's `path` parameter it becomes the tagged value the filter
// reads ({'bspline': ...}, {'polyline': ...} or {'arc_at': ...}) through _choreo_value().
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <numbers>

#include "bind_motion.h"
#include "choreo/sdk/path.h"

namespace py = pybind11;
namespace sdk = choreo::sdk;

namespace choreo::python {

namespace {

struct PathError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

sdk::PathCurve Take(sdk::Result<sdk::PathCurve> r) {
  if (!r.ok()) throw PathError(r.status().message());
  return std::move(r).value();
}

// (x, y) points from anything numpy takes as k × 2 (a k × 3 array drops its z: paths lie on
// the floor)
std::vector<Eigen::Vector2d> Points(const py::handle& h, const char* what) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
  if (!a || a.ndim() != 2 || (a.shape(1) != 2 && a.shape(1) != 3)) {
    throw PathError(std::string(what) +
                    " must be a list of (x, y) points (k × 2, or k × 3 with z "
                    "ignored)");
  }
  std::vector<Eigen::Vector2d> out(static_cast<size_t>(a.shape(0)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    out[static_cast<size_t>(i)] = {a.at(i, 0), a.at(i, 1)};
  return out;
}

py::array_t<double> PointsArray(const std::vector<Eigen::Vector2d>& points) {
  py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
  for (size_t i = 0; i < points.size(); ++i) {
    out.mutable_at(static_cast<py::ssize_t>(i), 0) = points[i].x();
    out.mutable_at(static_cast<py::ssize_t>(i), 1) = points[i].y();
  }
  return out;
}

double Side(const std::string& turn) {
  if (turn == "left") return 1.0;
  if (turn == "right") return -1.0;
  throw PathError("turn = '" + turn + "'; expected 'left' or 'right'");
}

// u → (x, y), for a number or an array of numbers
py::object Evaluate(const sdk::PathCurve& p, const py::object& u, bool derivative) {
  auto at = [&](double v) { return derivative ? p.Derivative(v) : p.Point(v); };
  if (py::isinstance<py::float_>(u) || py::isinstance<py::int_>(u)) {
    const Eigen::Vector2d v = at(u.cast<double>());
    return py::array_t<double>(2, v.data());
  }
  auto us = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(u);
  if (!us || us.ndim() != 1) throw PathError("u must be a number or a 1-D array of numbers");
  std::vector<Eigen::Vector2d> out;
  for (py::ssize_t i = 0; i < us.shape(0); ++i) out.push_back(at(us.at(i)));
  return PointsArray(out);
}

}  // namespace

void BindPath(py::module_& m) {
  py::register_exception<PathError>(m, "PathError", m.attr("SceneError").ptr());
  py::class_<sdk::PathCurve>(
      m, "Path",
      "A path in the world's ground plane (x, y; the world is Z-up): a cubic B-spline, a\n"
      "polyline or an arc, with parameter u in [0, domain]. Edits return new paths:\n\n"
      "    path = choreo.Path.fit(walk, control_points=6)\n"
      "    path = path.drag(1.5, (2.0, -1.0))\n"
      "    out, report = choreo.filter('choreo.path_warper.warp', walk, path=path)\n")
      .def_static(
          "fit",
          [](const sdk::Motion& motion, int control_points, double smoothing) {
            sdk::PathFitOptions o;
            o.control_points = control_points;
            o.smoothing = smoothing;
            auto w = sdk::PathWarper::Fit(motion, o);
            if (!w.ok()) throw PathError(w.status().message());
            return w.value().initial_path();
          },
          py::arg("motion"), py::arg("control_points") = 6, py::arg("smoothing") = 0.2,
          "The path of a motion: a least-squares cubic B-spline through its root's horizontal\n"
          "trajectory with knots equally spaced in arc length (digest 003 §2.3); what\n"
          "choreo.path_warper.warp fits as the initial path.")
      .def_static(
          "bspline",
          [](const py::object& points) {
            return Take(sdk::PathCurve::BSpline(Points(points, "control points")));
          },
          py::arg("control_points"), "A clamped uniform cubic B-spline on ≥ 4 control points.")
      .def_static(
          "polyline",
          [](const py::object& points) {
            return Take(sdk::PathCurve::Polyline(Points(points, "vertices")));
          },
          py::arg("vertices"), "Straight segments through ≥ 2 vertices (u = arc length).")
      .def_static(
          "line",
          [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
            return Take(sdk::PathCurve::Line(a, b));
          },
          py::arg("start"), py::arg("end"), "The segment from start to end.")
      .def_static(
          "arc",
          [](double radius, double angle, const Eigen::Vector2d& start, double heading,
             const std::string& turn) {
            return Take(sdk::PathCurve::Arc(start, heading, radius, Side(turn) * angle));
          },
          py::arg("radius"), py::arg("angle"), py::arg("start") = Eigen::Vector2d(0, 0),
          py::arg("heading") = 0.0, py::arg("turn") = "left",
          "An arc leaving `start` along `heading` (rad from +x) that turns `angle` rad.")
      .def_static(
          "circle",
          [](double radius, const Eigen::Vector2d& start, double heading, const std::string& turn,
             double turns) {
            return Take(sdk::PathCurve::Arc(start, heading, radius,
                                            Side(turn) * 2 * std::numbers::pi * turns));
          },
          py::arg("radius"), py::arg("start") = Eigen::Vector2d(0, 0), py::arg("heading") = 0.0,
          py::arg("turn") = "left", py::arg("turns") = 1.0,
          "A circle through `start`, tangent to `heading` there (path.start and\n"
          "path.start_heading of a fitted path put it where the motion begins).")
      .def_property_readonly("kind",
                             [](const sdk::PathCurve& p) { return std::string(p.KindName()); })
      .def_property_readonly("domain", &sdk::PathCurve::Domain, "U: u runs over [0, U].")
      .def_property_readonly(
          "control_points", [](const sdk::PathCurve& p) { return PointsArray(p.control_points()); },
          "The control points (B-spline) or vertices (polyline), k × 2; empty for an arc.")
      .def_property_readonly(
          "length", [](const sdk::PathCurve& p) { return sdk::ArcLength(p).Total(); },
          "Horizontal arc length, m.")
      .def_property_readonly("start", [](const sdk::PathCurve& p) { return p.Point(0.0); })
      .def_property_readonly("start_heading",
                             [](const sdk::PathCurve& p) {
                               const Eigen::Vector2d d = p.Derivative(0.0);
                               return std::atan2(d.y(), d.x());
                             })
      .def(
          "point",
          [](const sdk::PathCurve& p, const py::object& u) { return Evaluate(p, u, false); },
          py::arg("u"), "c(u): (x, y) for a number, k × 2 for an array.")
      .def(
          "derivative",
          [](const sdk::PathCurve& p, const py::object& u) { return Evaluate(p, u, true); },
          py::arg("u"), "dc/du.")
      .def(
          "arc_length", [](const sdk::PathCurve& p, double u) { return sdk::ArcLength(p).At(u); },
          py::arg("u"), "S(u), m.")
      .def(
          "parameter_at",
          [](const sdk::PathCurve& p, double s) { return sdk::ArcLength(p).Invert(s); },
          py::arg("s"), "The u where S(u) = s.")
      .def(
          "drag",
          [](const sdk::PathCurve& p, const py::object& u, const py::object& goal) {
            std::vector<sdk::PathPin> pins;
            if (py::isinstance<py::float_>(u) || py::isinstance<py::int_>(u)) {
              const auto g = Points(py::module_::import("numpy").attr("atleast_2d")(goal), "goal");
              if (g.size() != 1) throw PathError("one u, so one goal (x, y)");
              pins.push_back({u.cast<double>(), g[0]});
            } else {
              const auto us = u.cast<std::vector<double>>();
              const auto gs = Points(goal, "goals");
              if (us.size() != gs.size()) {
                throw PathError(std::to_string(us.size()) + " parameters u for " +
                                std::to_string(gs.size()) + " goals");
              }
              for (size_t k = 0; k < us.size(); ++k) pins.push_back({us[k], gs[k]});
            }
            return Take(sdk::DragPath(p, pins));
          },
          py::arg("u"), py::arg("goal"),
          "The path with c(u) moved to goal by the least change of the control points\n"
          "(minimum norm); u and goal may be lists, to pin several points at once.")
      .def(
          "with_control_points",
          [](const sdk::PathCurve& p, const py::object& points) {
            return Take(p.WithControlPoints(Points(points, "control points")));
          },
          py::arg("points"), "The same kind of curve on new control points (as many).")
      .def(
          "transformed",
          [](const sdk::PathCurve& p, const Eigen::Matrix2d& linear,
             const Eigen::Vector2d& translation) {
            return Take(p.Transformed(linear, translation));
          },
          py::arg("linear"), py::arg("translation") = Eigen::Vector2d(0, 0),
          "The path under x ↦ linear·x + translation.")
      .def("_choreo_value",
           [](const sdk::PathCurve& p) -> py::object {
             py::dict d;
             if (p.kind() == sdk::PathCurve::Kind::kArc) {
               py::dict arc;
               const Eigen::Vector2d start = p.Point(0.0), dir = p.Derivative(0.0);
               arc["start"] = py::make_tuple(start.x(), start.y());
               arc["heading"] = std::atan2(dir.y(), dir.x());
               arc["radius"] = p.arc_radius();
               arc["sweep"] = p.arc_sweep();
               d["arc_at"] = arc;
             } else {
               d[p.kind() == sdk::PathCurve::Kind::kBSpline ? "bspline" : "polyline"] =
                   PointsArray(p.control_points());
             }
             return d;
           })
      .def("__repr__", [](const sdk::PathCurve& p) {
        return "choreo.Path(" + std::string(p.KindName()) + ", " +
               (p.kind() == sdk::PathCurve::Kind::kArc
                    ? "radius " + std::to_string(p.arc_radius())
                    : std::to_string(p.control_points().size()) + " points") +
               ", length " + std::to_string(sdk::ArcLength(p).Total()) + " m)";
      });
}

}  // namespace choreo::python
