// The Python side of sdk::Motion (_choreo.Motion, _choreo.Model, read_motion, run_filter); the
// user-facing helpers (choreo.read_bvh, choreo.filter) are in choreo/motion.py.
#include "bind_motion.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <csignal>

#include "choreo/core/detached.h"
#include "choreo/sdk/anthropometry.h"
#include "choreo/sdk/bvh.h"
#include "choreo/sdk/ik.h"
#include "choreo/sdk/kinematics.h"
#include "choreo/sdk/motion.h"
#include "choreo/sdk/plants.h"
#include "choreo/sdk/walk_generator.h"

namespace py = pybind11;
namespace sdk = choreo::sdk;

namespace choreo::python {

namespace {

struct MotionError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <class T>
T Take(sdk::Result<T> r) {
  if (!r.ok()) throw MotionError(r.status().message());
  return std::move(r).value();
}

void Check(const sdk::Status& s) {
  if (!s.ok()) throw MotionError(s.message());
}

// A character model as Python sees it: read-only, shared with every motion of it.
struct PyModel {
  std::shared_ptr<const sdk::CharacterModel> model;
};

std::string JointTypeText(sdk::JointType t) { return std::string(sdk::JointTypeName(t)); }

py::dict BodyDict(const sdk::CharacterModel& m, size_t b) {
  const sdk::Body& body = m.bodies[b];
  py::dict d;
  d["name"] = body.name;
  d["parent"] = body.parent < 0
                    ? py::object(py::none())
                    : py::object(py::str(m.bodies[static_cast<size_t>(body.parent)].name));
  d["joint"] = JointTypeText(body.joint.type);
  d["mass"] = body.mass;
  d["com"] = py::make_tuple(body.com.x(), body.com.y(), body.com.z());
  py::array_t<double> inertia({3, 3});
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) inertia.mutable_at(r, c) = body.inertia(r, c);
  d["inertia"] = inertia;
  d["offset"] = py::make_tuple(body.offset.x(), body.offset.y(), body.offset.z());
  return d;
}

// A body's index by name, with the names there are when it is unknown.
int BodyIndex(const sdk::CharacterModel& m, const std::string& name, const std::string& what) {
  const int b = m.FindBody(name);
  if (b >= 0) return b;
  std::string names;
  for (const sdk::Body& body : m.bodies) names += (names.empty() ? "" : ", ") + body.name;
  throw MotionError(what + ": character '" + m.name + "' has no body '" + name +
                    "'; its bodies are: " + names);
}

std::vector<int> BodyIndices(const sdk::Motion& m, const py::object& names, const std::string& what,
                             std::vector<std::string>& out_names) {
  std::vector<int> out;
  if (names.is_none()) {
    for (size_t b = 0; b < m.model->bodies.size(); ++b) {
      out.push_back(static_cast<int>(b));
      out_names.push_back(m.model->bodies[b].name);
    }
    return out;
  }
  for (const py::handle& h : names) {
    const std::string n = py::str(h);
    out.push_back(BodyIndex(*m.model, n, what));
    out_names.push_back(n);
  }
  return out;
}

py::array_t<double> Vectors(const std::vector<Eigen::Vector3d>& v, size_t frames, size_t per) {
  py::array_t<double> a({frames, per, size_t{3}});
  auto r = a.mutable_unchecked<3>();
  for (size_t f = 0; f < frames; ++f)
    for (size_t k = 0; k < per; ++k)
      for (int c = 0; c < 3; ++c) r(f, k, c) = v[f * per + k][c];
  return a;
}

py::array_t<double> Trajectory(const std::vector<Eigen::Vector3d>& v) {
  py::array_t<double> a({v.size(), size_t{3}});
  auto r = a.mutable_unchecked<2>();
  for (size_t f = 0; f < v.size(); ++f)
    for (int c = 0; c < 3; ++c) r(f, c) = v[f][c];
  return a;
}

py::list AnnotationList(const sdk::Motion& m) {
  py::list out;
  for (const sdk::MotionAnnotation& a : m.annotations) {
    py::dict d;
    d["effector"] = a.effector;
    d["kind"] = a.kind;
    d["first"] = a.first;
    d["last"] = a.last;
    d["note"] = a.note;
    out.append(d);
  }
  return out;
}

std::vector<sdk::MotionAnnotation> AnnotationsFrom(const py::iterable& list) {
  std::vector<sdk::MotionAnnotation> out;
  size_t k = 0;
  for (const py::handle& h : list) {
    const std::string who = "annotation " + std::to_string(k++);
    if (!py::isinstance<py::dict>(h))
      throw MotionError(who + ": expected a dict, got " + std::string(py::repr(h)));
    py::dict d = py::reinterpret_borrow<py::dict>(h);
    for (const char* key : {"kind", "first", "last"}) {
      if (!d.contains(key)) throw MotionError(who + ": the key '" + key + "' is missing");
    }
    sdk::MotionAnnotation a;
    a.kind = py::str(d["kind"]);
    a.first = d["first"].cast<int>();
    a.last = d["last"].cast<int>();
    if (d.contains("effector")) a.effector = py::str(d["effector"]);
    if (d.contains("note")) a.note = py::str(d["note"]);
    out.push_back(std::move(a));
  }
  return out;
}

Eigen::Vector3d Vec3(const py::handle& h, const std::string& what) {
  std::vector<double> v;
  try {
    v = h.cast<std::vector<double>>();
  } catch (const py::cast_error&) {
    throw MotionError(what + " = " + std::string(py::repr(h)) + " is not 3 numbers");
  }
  if (v.size() != 3)
    throw MotionError(what + " = " + std::string(py::repr(h)) + " needs 3 numbers");
  return {v[0], v[1], v[2]};
}

sdk::PlantOptions PlantOptionsFrom(double height, double speed, double min_duration, int hysteresis,
                                   double ground_height) {
  sdk::PlantOptions o;
  o.height = height;
  o.speed = speed;
  o.min_duration = min_duration;
  o.hysteresis = hysteresis;
  o.ground_height = ground_height;
  return o;
}

std::vector<std::string> Names(const py::object& names) {
  std::vector<std::string> out;
  if (names.is_none()) return out;
  if (py::isinstance<py::str>(names)) return {names.cast<std::string>()};
  for (const py::handle& h : names) out.push_back(py::str(h));
  return out;
}

py::dict Intervals(const std::map<std::string, std::vector<sdk::PlantInterval>>& m) {
  py::dict out;
  for (const auto& [name, list] : m) {
    py::list l;
    for (const sdk::PlantInterval& i : list) l.append(py::make_tuple(i.first, i.second));
    out[py::str(name)] = l;
  }
  return out;
}

py::dict IkReportDict(const sdk::IkReport& r) {
  py::dict d;
  d["iterations"] = r.iterations;
  d["converged"] = r.converged;
  d["reachable"] = r.reachable;
  d["stalled"] = r.stalled;
  d["residual"] = r.max_position_residual;
  d["orientation_residual"] = r.max_orientation_residual;
  d["residuals"] = r.position_residual;
  d["orientation_residuals"] = r.orientation_residual;
  d["coordinates_at_limit"] = r.coordinates_at_limit;
  return d;
}

}  // namespace

py::dict ReportDict(const sdk::FilterReport& r) {
  py::dict d;
  d["iterations"] = r.iterations;
  d["residual"] = r.residual;
  d["residual_unit"] = r.residual_unit;
  d["converged"] = r.converged;
  d["best_so_far"] = r.best_so_far;
  d["summary"] = r.summary;
  py::dict values;
  for (const auto& [k, v] : r.values) values[py::str(k)] = v;
  d["values"] = values;
  py::dict arrays;
  for (const sdk::FilterArray& a : r.arrays) {
    std::vector<py::ssize_t> shape(a.shape.begin(), a.shape.end());
    py::array_t<double> arr(shape);
    std::copy(a.values.begin(), a.values.end(), arr.mutable_data());
    arrays[py::str(a.name)] = arr;
  }
  d["arrays"] = arrays;
  py::dict intervals;
  for (const auto& [name, list] : r.intervals) intervals[py::str(name)] = list;
  d["intervals"] = intervals;
  return d;
}

std::optional<sdk::Value> MotionValue(const py::handle& h) {
  if (!py::isinstance<sdk::Motion>(h)) return std::nullopt;
  // a copy: the object keeps its own frames while the scene goes on editing the Python one
  return sdk::Value{
      sdk::MotionPtr(std::make_shared<const sdk::Motion>(h.cast<const sdk::Motion&>()))};
}

void BindMotion(py::module_& m) {
  // a subclass of choreo.SceneError, so a script catches every bad-input error one way
  py::register_exception<MotionError>(m, "MotionError", m.attr("SceneError").ptr());

  py::class_<PyModel>(m, "Model", "A character model: bodies in a tree, read-only.")
      .def_property_readonly("name", [](const PyModel& s) { return s.model->name; })
      .def_property_readonly("source", [](const PyModel& s) { return s.model->source; })
      .def_property_readonly("nq", [](const PyModel& s) { return s.model->nq; })
      .def_property_readonly("nv", [](const PyModel& s) { return s.model->nv; })
      .def_property_readonly("total_mass", [](const PyModel& s) { return s.model->TotalMass(); })
      .def_property_readonly("standing_height",
                             [](const PyModel& s) { return sdk::StandingHeight(*s.model); })
      .def_property_readonly("coordinate_names",
                             [](const PyModel& s) { return s.model->CoordinateNames(); })
      .def_property_readonly("body_names",
                             [](const PyModel& s) {
                               std::vector<std::string> out;
                               for (const sdk::Body& b : s.model->bodies) out.push_back(b.name);
                               return out;
                             })
      .def_property_readonly("bodies",
                             [](const PyModel& s) {
                               py::list out;
                               for (size_t b = 0; b < s.model->bodies.size(); ++b)
                                 out.append(BodyDict(*s.model, b));
                               return out;
                             })
      .def("neutral_q",
           [](const PyModel& s) {
             const Eigen::VectorXd q = s.model->NeutralQ();
             return py::array_t<double>(q.size(), q.data());
           })
      .def("__repr__", [](const PyModel& s) {
        return "<choreo.Model '" + s.model->name + "': " + std::to_string(s.model->bodies.size()) +
               " bodies, nq " + std::to_string(s.model->nq) + ", " +
               std::to_string(s.model->TotalMass()) + " kg>";
      });

  py::class_<sdk::Motion, std::shared_ptr<sdk::Motion>>(
      m, "Motion",
      "A motion of one character: .q [frames, nq], .fps, .model, .annotations (see choreo.motion).")
      .def(py::init([](const PyModel& model, double fps, size_t frames) {
             return std::make_shared<sdk::Motion>(model.model, fps, frames);
           }),
           py::arg("model"), py::arg("fps") = 30.0, py::arg("frames") = 1)
      .def_property(
          "q",
          [](py::object self) {
            sdk::Motion& mo = self.cast<sdk::Motion&>();
            // a view of the motion's own frames, alive as long as the Motion is
            return py::array_t<double>({mo.frame_count(), static_cast<size_t>(mo.nq())},
                                       mo.q.data(), self);
          },
          [](sdk::Motion& mo, py::array_t<double, py::array::c_style | py::array::forcecast> a) {
            if (a.ndim() != 2 || a.shape(1) != mo.nq()) {
              throw MotionError("Motion.q must be [frames, " + std::to_string(mo.nq()) +
                                "] for character '" + mo.model->name + "'");
            }
            mo.q.assign(a.data(), a.data() + a.size());
          })
      .def_readwrite("fps", &sdk::Motion::fps)
      .def_readwrite("source", &sdk::Motion::source)
      .def_property_readonly("model", [](const sdk::Motion& mo) { return PyModel{mo.model}; })
      .def_property_readonly("coordinate_names",
                             [](const sdk::Motion& mo) { return mo.model->CoordinateNames(); })
      .def_property_readonly("frame_count", &sdk::Motion::frame_count)
      .def_property_readonly("duration", &sdk::Motion::duration)
      .def("__len__", &sdk::Motion::frame_count)
      .def_property(
          "annotations", [](const sdk::Motion& mo) { return AnnotationList(mo); },
          [](sdk::Motion& mo, const py::iterable& list) { mo.annotations = AnnotationsFrom(list); })
      .def("check", [](const sdk::Motion& mo) { Check(mo.Check()); })
      .def("copy", [](const sdk::Motion& mo) { return std::make_shared<sdk::Motion>(mo); })
      .def(
          "slice",
          [](const sdk::Motion& mo, size_t first, std::optional<size_t> count) {
            const size_t n = mo.frame_count();
            return Take(sdk::Slice(mo, first, count ? *count : (first <= n ? n - first : 0)));
          },
          py::arg("first"), py::arg("count") = py::none())
      .def("concatenate",
           [](const sdk::Motion& a, const sdk::Motion& b) { return Take(sdk::Concatenate(a, b)); })
      .def(
          "blend",
          [](const sdk::Motion& a, const sdk::Motion& b, size_t window) {
            return Take(sdk::Blend(a, b, window));
          },
          py::arg("other"), py::arg("window"))
      .def(
          "resample",
          [](const sdk::Motion& mo, double fps) { return Take(sdk::Resample(mo, fps)); },
          py::arg("fps"))
      .def("sample",
           [](const sdk::Motion& mo, double t) {
             py::array_t<double> out(mo.nq());
             mo.Sample(t, out.mutable_data());
             return out;
           })
      .def("velocities",
           [](const sdk::Motion& mo) {
             const std::vector<double> v = sdk::Velocities(mo);
             py::array_t<double> a({mo.frame_count(), static_cast<size_t>(mo.model->nv)});
             std::copy(v.begin(), v.end(), a.mutable_data());
             return a;
           })
      .def(
          "body_positions",
          [](const sdk::Motion& mo, const py::object& names) {
            std::vector<std::string> used;
            const std::vector<int> bodies = BodyIndices(mo, names, "body_positions", used);
            return Vectors(sdk::BodyPositions(mo, bodies), mo.frame_count(), bodies.size());
          },
          py::arg("names") = py::none(),
          "World positions of the bodies' origins (joints), [frames, bodies, 3], m.")
      .def(
          "point_positions",
          [](const sdk::Motion& mo,
             const std::vector<std::pair<std::string, std::array<double, 3>>>& points) {
            std::vector<int> body;
            std::vector<Eigen::Vector3d> local;
            for (const auto& [name, p] : points) {
              body.push_back(BodyIndex(*mo.model, name, "point_positions"));
              local.emplace_back(p[0], p[1], p[2]);
            }
            return Vectors(sdk::PointPositions(mo, body, local), mo.frame_count(), body.size());
          },
          py::arg("points"),
          "World positions of points [(body, (x, y, z) local)], [frames, points, 3].")
      .def("center_of_mass",
           [](const sdk::Motion& mo) { return Trajectory(Take(sdk::CenterOfMassTrajectory(mo))); })
      .def(
          "momentum",
          [](const sdk::Motion& mo) {
            const sdk::MomentumTrajectory p = Take(sdk::MomentumOf(mo));
            return py::make_tuple(Trajectory(p.linear), Trajectory(p.angular));
          },
          "(linear [frames, 3] kg·m/s, angular about the centre of mass [frames, 3] kg·m²/s)")
      .def(
          "contacts",
          [](const sdk::Motion& mo, const py::object& effectors, double height, double speed,
             double min_duration, int hysteresis, double ground_height, bool points) -> py::object {
            const sdk::Plants p = Take(sdk::DetectPlants(
                mo, Names(effectors),
                PlantOptionsFrom(height, speed, min_duration, hysteresis, ground_height)));
            if (points) return py::make_tuple(Intervals(p.effectors), Intervals(p.points));
            return Intervals(p.effectors);
          },
          py::arg("effectors") = py::none(), py::arg("height") = 0.04, py::arg("speed") = 0.2,
          py::arg("min_duration") = 0.1, py::arg("hysteresis") = 1, py::arg("ground_height") = 0.0,
          py::arg("points") = false,
          "Foot plants {effector: [(first, last), ...]} (inclusive frames), by default the feet "
          "with heel and toe merged; points=True also returns each point's own plants.")
      .def(
          "stages",
          [](const sdk::Motion& mo, const py::object& effectors, int min_flight) {
            const sdk::Stages st =
                sdk::DetectStages(Take(sdk::DetectPlants(mo, Names(effectors))), min_flight);
            auto runs = [](const std::vector<sdk::Stages::Run>& rs) {
              py::list l;
              for (const auto& r : rs)
                l.append(py::make_tuple(r.ground ? "ground" : "flight", r.first, r.last));
              return l;
            };
            py::dict d;
            d["runs"] = runs(st.runs);
            d["support"] = py::array_t<int>(st.support.size(), st.support.data());
            d["single"] = runs(st.single);
            d["double"] = runs(st.double_support);
            return d;
          },
          py::arg("effectors") = py::none(), py::arg("min_flight") = 3,
          "Ground and flight runs (digest 001 §3.3), planted effectors per frame, and the single- "
          "and double-support runs.")
      .def(
          "effector_positions",
          [](const sdk::Motion& mo, const py::object& effectors) {
            const std::vector<std::string> names = Names(effectors);
            const std::vector<sdk::PlantEffector> eff =
                names.empty() ? Take(sdk::DefaultFeet(*mo.model))
                              : Take(sdk::PlantEffectors(*mo.model, names));
            py::dict out;
            for (const sdk::PlantEffector& e : eff) {
              for (const sdk::PlantPoint& p : e.points) {
                out[py::str(p.name)] = Trajectory(sdk::PointPositions(mo, {p.body}, {p.local}));
              }
            }
            return out;
          },
          py::arg("effectors") = py::none(),
          "World positions [frames, 3] of the detector's points (heel_l, toe_l, ...).")
      .def(
          "write_bvh",
          [](const sdk::Motion& mo, const std::string& path, double scale) {
            Check(sdk::WriteMotion(mo, path, scale));
          },
          py::arg("path"), py::arg("scale") = 1.0,
          "Writes BVH (Y up, file units = metres / scale) and the annotations beside it.")
      .def("__repr__", [](const sdk::Motion& mo) {
        return "<choreo.Motion of '" + (mo.model ? mo.model->name : std::string("?")) +
               "': " + std::to_string(mo.frame_count()) + " frames at " + std::to_string(mo.fps) +
               " fps, " + std::to_string(mo.annotations.size()) + " annotations>";
      });

  m.def(
      "read_motion",
      [](const std::string& path, double scale, bool y_up, bool quaternions) {
        sdk::MotionReadOptions o;
        o.scale = scale;
        o.y_up = y_up;
        o.quaternions = quaternions;
        return std::make_shared<sdk::Motion>(Take(sdk::ReadMotion(path, o)));
      },
      py::arg("path"), py::arg("scale"), py::arg("y_up"), py::arg("quaternions"));

  m.def("builtin_model", [](const std::string& name) {
    return PyModel{std::make_shared<const sdk::CharacterModel>(
        Take(choreo::core::LoadCharacterDetached(name)))};
  });

  m.def(
      "apply_de_leva",
      [](const sdk::Motion& mo, double mass, const std::string& sex, const py::dict& mapping) {
        sdk::DeLevaOptions o;
        o.total_mass = mass;
        if (sex == "male") {
          o.sex = sdk::DeLevaSex::kMale;
        } else if (sex == "female") {
          o.sex = sdk::DeLevaSex::kFemale;
        } else {
          throw MotionError("de Leva bodies: sex = '" + sex +
                            "' is not known; allowed: 'male', 'female'");
        }
        for (const auto& [segment, bodies] : mapping) {
          o.mapping.emplace_back(py::str(segment),
                                 Names(py::reinterpret_borrow<py::object>(bodies)));
        }
        return std::make_shared<sdk::Motion>(Take(sdk::WithDeLevaBodies(mo, o)));
      },
      py::arg("motion"), py::arg("mass"), py::arg("sex"), py::arg("mapping"));

  m.def("de_leva_segments", &sdk::DeLevaSegmentNames);

  m.def(
      "walk",
      [](const std::string& variant, double fps, double duration, double step_length, double cycle,
         double duty, double radius, bool heel_rise, double noise, uint64_t seed,
         bool quaternions) {
        sdk::WalkOptions o;
        o.fps = fps;
        o.duration = duration;
        o.step_length = step_length;
        o.cycle = cycle;
        o.duty = duty;
        o.radius = radius;
        o.heel_rise = heel_rise;
        o.noise = noise;
        o.seed = seed;
        o.quaternions = quaternions;
        const sdk::Walk w = Take(sdk::GenerateWalk(Take(sdk::ParseWalkVariant(variant)), o));
        return std::make_shared<sdk::Motion>(w.motion);
      },
      py::arg("variant") = "forward", py::arg("fps") = 30.0, py::arg("duration") = 0.0,
      py::arg("step_length") = 0.0, py::arg("cycle") = 0.0, py::arg("duty") = 0.6,
      py::arg("radius") = 3.0, py::arg("heel_rise") = false, py::arg("noise") = 0.0,
      py::arg("seed") = 1, py::arg("quaternions") = true);

  m.def(
      "ik",
      [](const PyModel& model, const py::object& q0, const py::list& targets, bool move_root,
         int max_iterations, double tolerance, const py::object& active) {
        std::vector<sdk::IkTargetSpec> specs;
        size_t k = 0;
        for (const py::handle& h : targets) {
          const std::string who = "ik target " + std::to_string(k++);
          if (!py::isinstance<py::dict>(h))
            throw MotionError(who + ": expected a dict, got " + std::string(py::repr(h)));
          py::dict d = py::reinterpret_borrow<py::dict>(h);
          for (const auto& [key, value] : d) {
            const std::string kname = py::str(key);
            if (kname != "body" && kname != "point" && kname != "position" &&
                kname != "orientation" && kname != "weight") {
              throw MotionError(who + ": unknown key '" + kname +
                                "'; allowed: body, point, position, orientation, weight");
            }
          }
          if (!d.contains("body") || !d.contains("position"))
            throw MotionError(who + ": needs 'body' and 'position'");
          sdk::IkTargetSpec t;
          t.body = py::str(d["body"]);
          t.position = Vec3(d["position"], who + " position");
          if (d.contains("point")) t.point = Vec3(d["point"], who + " point");
          if (d.contains("weight")) t.weight = d["weight"].cast<double>();
          if (d.contains("orientation") && !d["orientation"].is_none()) {
            const std::vector<double> w = d["orientation"].cast<std::vector<double>>();
            if (w.size() != 4)
              throw MotionError(who + ": orientation needs 4 numbers (w, x, y, z)");
            t.has_orientation = true;
            t.orientation = Eigen::Quaterniond(w[0], w[1], w[2], w[3]);
          }
          specs.push_back(std::move(t));
        }
        Eigen::VectorXd q = model.model->NeutralQ();
        if (!q0.is_none()) {
          const std::vector<double> given = q0.cast<std::vector<double>>();
          q = Eigen::Map<const Eigen::VectorXd>(given.data(),
                                                static_cast<Eigen::Index>(given.size()));
        }
        sdk::IkOptions o;
        o.move_root = move_root;
        o.max_iterations = max_iterations;
        o.tolerance = tolerance;
        if (!active.is_none()) {
          for (const py::handle& h : active) o.active.push_back(h.cast<bool>() ? 1 : 0);
        }
        const sdk::IkSolution sol = Take(sdk::InverseKinematics(*model.model, q, specs, o));
        return py::make_tuple(py::array_t<double>(sol.q.size(), sol.q.data()),
                              IkReportDict(sol.report));
      },
      py::arg("model"), py::arg("q0"), py::arg("targets"), py::arg("move_root") = false,
      py::arg("max_iterations") = 100, py::arg("tolerance") = 1e-10,
      py::arg("active") = py::none());

  m.def(
      "two_bone_ik",
      [](const PyModel& model, const py::object& q0, const std::string& upper,
         const std::string& lower, const std::string& end, const py::handle& target,
         const py::handle& pole, const py::handle& end_point) {
        const sdk::TwoBoneChain chain = Take(sdk::ResolveTwoBoneChain(
            *model.model, upper, lower, end, Vec3(end_point, "end_point")));
        std::vector<double> q = q0.cast<std::vector<double>>();
        if (q.size() != static_cast<size_t>(model.model->nq)) {
          throw MotionError("two_bone_ik: q has " + std::to_string(q.size()) +
                            " values; character '" + model.model->name + "' needs " +
                            std::to_string(model.model->nq));
        }
        const sdk::TwoBoneReport r = sdk::SolveTwoBone(*model.model, chain, Vec3(target, "target"),
                                                       Vec3(pole, "pole"), q.data());
        py::dict d;
        d["reachable"] = r.reachable;
        d["limited"] = r.limited;
        d["residual"] = r.residual;
        return py::make_tuple(py::array_t<double>(q.size(), q.data()), d);
      },
      py::arg("model"), py::arg("q"), py::arg("upper"), py::arg("lower"), py::arg("end"),
      py::arg("target"), py::arg("pole"), py::arg("end_point") = py::make_tuple(0.0, 0.0, 0.0));
}

}  // namespace choreo::python
