// The Python bindings (_choreo): a thin layer over choreo::core::World. The user-facing API
// (choreo.World, handles, object proxies) is written in Python on top of it, in choreo/__init__.py.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <stdexcept>

#include "choreo/core/detached.h"
#include "choreo/core/param_validation.h"
#include "choreo/core/plugin_registry.h"
#include "choreo/core/scene_runtime.h"
#include "choreo/core/schema_json.h"
#include "choreo/core/world.h"
#include "bind_motion.h"
#include "choreo/sdk/bvh.h"
#include "choreo/sdk/version.h"

namespace py = pybind11;
using choreo::core::World;

namespace {

// raised to Python as choreo.SceneError with the full diagnostic text
struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void Check(const choreo::sdk::Status& s) {
  if (!s.ok()) throw SceneError(s.message());
}

template <class T>
T Take(choreo::sdk::Result<T> r) {
  if (!r.ok()) throw SceneError(r.status().message());
  return std::move(r).value();
}

bool IsNumber(const py::handle& h) {
  return py::isinstance<py::float_>(h) || (py::isinstance<py::int_>(h) && !py::isinstance<py::bool_>(h)) ||
         py::isinstance(h, py::module_::import("numbers").attr("Real"));
}

// a Python value as a raw scene value (validated later against the schema)
choreo::sdk::Value ToValue(const py::handle& h, const std::string& key) {
  using choreo::sdk::Value;
  if (h.is_none()) return Value{};
  if (py::isinstance<py::bool_>(h)) return Value{h.cast<bool>()};
  if (py::isinstance<py::int_>(h)) return Value{h.cast<int64_t>()};
  if (py::isinstance<py::float_>(h)) return Value{h.cast<double>()};
  if (py::isinstance<py::str>(h)) return Value{h.cast<std::string>()};
  if (auto motion = choreo::python::MotionValue(h)) return *motion;
  // objects that stand for a parameter value of their own (choreo.Path: a tagged curve); asked of
  // the type, since an object proxy's own attribute lookup would build the world
  if (py::hasattr(py::type::of(h), "_choreo_value")) return ToValue(h.attr("_choreo_value")(), key);
  if (py::hasattr(h, "_choreo_ref")) {
    auto ref = h.attr("_choreo_ref").cast<std::tuple<uint32_t, uint32_t, std::string>>();
    return Value{choreo::sdk::ObjectRef{std::get<0>(ref), std::get<1>(ref), std::get<2>(ref)}};
  }
  if (py::hasattr(h, "__fspath__")) return Value{py::str(h.attr("__fspath__")()).cast<std::string>()};
  if (py::isinstance<py::dict>(h)) {
    // a record, or a tagged value {tag: value}: the schema decides which
    choreo::sdk::Record record;
    for (auto [k, v] : py::reinterpret_borrow<py::dict>(h)) {
      std::string field = py::str(k);
      record.fields[field] = ToValue(v, key + "." + field);
    }
    return Value{std::move(record)};
  }
  if (py::isinstance<py::sequence>(h) || py::hasattr(h, "tolist")) {
    py::object seq = py::hasattr(h, "tolist") ? h.attr("tolist")() : py::reinterpret_borrow<py::object>(h);
    if (IsNumber(seq)) return ToValue(seq, key);  // a numpy scalar
    std::vector<double> reals;
    std::vector<std::vector<double>> rows;
    choreo::sdk::RecordList records;
    size_t index = 0;
    for (py::handle item : seq) {
      const std::string at = key + "[" + std::to_string(index++) + "]";
      if (IsNumber(item)) {
        reals.push_back(item.cast<double>());
      } else if (py::isinstance<py::dict>(item)) {
        records.push_back(std::get<choreo::sdk::Record>(ToValue(item, at)));
      } else if (py::isinstance<py::sequence>(item) && !py::isinstance<py::str>(item)) {
        py::object row = py::hasattr(item, "tolist") ? item.attr("tolist")()
                                                     : py::reinterpret_borrow<py::object>(item);
        std::vector<double> numbers;
        for (py::handle x : row) {
          if (!IsNumber(x)) {
            throw SceneError("parameter '" + at + "': element " + py::repr(x).cast<std::string>() +
                             " is not a number");
          }
          numbers.push_back(x.cast<double>());
        }
        rows.push_back(std::move(numbers));
      } else {
        throw SceneError("parameter '" + key + "': list element " +
                         py::repr(item).cast<std::string>() +
                         " is not a number, a vector, a row of numbers or a dict");
      }
    }
    const int kinds = !reals.empty() + !rows.empty() + !records.empty();
    if (kinds > 1) {
      throw SceneError("parameter '" + key + "': a list mixes numbers, rows and dicts");
    }
    if (!records.empty()) return Value{std::move(records)};
    if (!rows.empty()) {
      // 3-long rows are vectors (a VEC3_LIST, or an N x 3 GRID); others make a grid
      auto value = choreo::core::RowsValue(rows);
      if (!value.ok()) throw SceneError("parameter '" + key + "': " + value.status().message());
      return std::move(value).value();
    }
    return Value{reals};
  }
  throw SceneError("parameter '" + key + "': value " + py::repr(h).cast<std::string>() + " of type " +
                   py::str(h.get_type().attr("__name__")).cast<std::string>() +
                   " is not a number, string, sequence or object handle");
}

std::map<std::string, choreo::sdk::Value> ToValues(const py::dict& d) {
  std::map<std::string, choreo::sdk::Value> out;
  for (auto [k, v] : d) {
    std::string key = py::str(k);
    out[key] = ToValue(v, key);
  }
  return out;
}

py::object FromValue(const choreo::sdk::Value& v) {
  struct Visitor {
    py::object operator()(std::monostate) const { return py::none(); }
    py::object operator()(bool b) const { return py::bool_(b); }
    py::object operator()(int64_t i) const { return py::int_(i); }
    py::object operator()(double d) const { return py::float_(d); }
    py::object operator()(const std::string& s) const { return py::str(s); }
    py::object operator()(const glm::dvec2& x) const { return py::make_tuple(x.x, x.y); }
    py::object operator()(const glm::dvec3& x) const { return py::make_tuple(x.x, x.y, x.z); }
    py::object operator()(const std::vector<double>& x) const { return py::cast(x); }
    py::object operator()(const std::vector<glm::dvec3>& x) const {
      py::list l;
      for (const auto& e : x) l.append(py::make_tuple(e.x, e.y, e.z));
      return l;
    }
    py::object operator()(const choreo::sdk::ObjectRef& r) const {
      return r.name.empty() ? py::object(py::none()) : py::object(py::str(r.name));
    }
    py::object operator()(const choreo::sdk::Record& r) const {
      py::dict d;
      for (const auto& [k, v] : r.fields) d[py::str(k)] = std::visit(*this, v);
      return d;
    }
    py::object operator()(const choreo::sdk::RecordList& l) const {
      py::list out;
      for (const auto& r : l) out.append((*this)(r));
      return out;
    }
    py::object operator()(const choreo::sdk::Grid& g) const {
      py::list out;
      for (uint32_t r = 0; r < g.rows; ++r) {
        py::list row;
        for (uint32_t c = 0; c < g.cols; ++c) row.append(g.At(r, c));
        out.append(row);
      }
      return out;
    }
    py::object operator()(const choreo::sdk::MotionPtr& motion) const {
      if (!motion) return py::none();
      return py::cast(std::make_shared<choreo::sdk::Motion>(*motion));
    }
    py::object operator()(const choreo::sdk::Tagged& t) const {
      py::dict d;
      d[py::str(t.tag)] = t.body.empty() ? py::object(py::none()) : std::visit(*this, t.body[0]);
      return d;
    }
  };
  return std::visit(Visitor{}, v);
}

py::array ToArray(const std::vector<double>& data, const std::vector<int64_t>& shape) {
  std::vector<py::ssize_t> dims(shape.begin(), shape.end());
  py::array_t<double> a(dims);
  std::copy(data.begin(), data.end(), a.mutable_data());
  return a;
}

using choreo::core::KindName;

// the kernel's one JSON form of a schema, as Python objects, so that choreo.plugins() and
// `choreo plugins --json` agree to the last field
py::object FromJson(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

class PyWorld {
 public:
  PyWorld(double dt, std::vector<double> gravity, int threads, uint64_t seed, bool ground,
          std::string file, int line) {
    if (gravity.size() != 3) throw SceneError("World: gravity must have 3 components");
    choreo::core::WorldSettings s;
    s.dt = dt;
    s.gravity = {gravity[0], gravity[1], gravity[2]};
    s.threads = threads;
    s.seed = seed;
    s.ground = ground;
    s.where = {std::move(file), line};
    world_ = std::shared_ptr<World>(Take(World::Create(std::move(s))).release());
    if (auto* host = Host()) host->WorldCreated(world_);
  }
  // the host app running this script, if any; plain `import choreo` has none
  static choreo::core::SceneHost* Host() { return choreo::core::SceneRuntime::Get().host; }
  World& w() { return *world_; }
  std::shared_ptr<World> world_;
};

}  // namespace

PYBIND11_MODULE(_choreo, m) {
  m.doc() = "Choreo's kernel bindings; use the `choreo` package.";
  py::register_exception<SceneError>(m, "SceneError");
  choreo::python::BindMotion(m);
  choreo::python::BindPath(m);

  py::class_<PyWorld>(m, "_World")
      .def(py::init<double, std::vector<double>, int, uint64_t, bool, std::string, int>())
      .def("add",
           [](PyWorld& self, const std::string& type, const std::string& name, py::dict params,
              const std::string& file, int line, const std::string& integ, py::dict iparams) {
             auto h = Take(self.w().Add(type, name, ToValues(params), {file, line}, integ,
                                        ToValues(iparams)));
             return py::make_tuple(h.index, h.generation);
           })
      .def("use_integrator",
           [](PyWorld& self, const std::string& type, py::dict params, const std::string& file,
              int line) {
             Check(self.w().UseIntegrator(type, ToValues(params), {file, line}));
           })
      .def("prepare", [](PyWorld& self) { Check(self.w().Prepare()); })
      .def("prepared", [](PyWorld& self) { return self.w().prepared(); })
      .def("step",
           [](PyWorld& self, int64_t n) {
             Check(self.w().Prepare());
             choreo::core::SteppingRequest request;
             if (auto* host = PyWorld::Host()) Check(host->BeforeStepping(self.w(), request));
             if (request.skip) return;
             py::gil_scoped_release release;
             Check(self.w().Step(n));
           })
      .def("run",
           [](PyWorld& self, double until, bool progress) {
             Check(self.w().Prepare());
             choreo::core::SteppingRequest request;
             request.until = until;
             request.progress = progress;
             if (auto* host = PyWorld::Host()) Check(host->BeforeStepping(self.w(), request));
             if (request.skip) return;
             // the host's display, or else the package's own (plain Python); a failing Python
             // callback only stops the display, never the run
             choreo::core::ProgressFn fn = request.on_progress;
             if (!fn && request.progress && !PyWorld::Host()) {
               py::object report = py::module_::import("choreo").attr("_report_progress");
               fn = [report](const choreo::core::Progress& p) {
                 py::gil_scoped_acquire gil;
                 try {
                   report(p.time, p.start_time, p.until, p.steps, p.wall_seconds, p.finished);
                 } catch (const py::error_already_set&) {
                 }
               };
             }
             py::gil_scoped_release release;
             Check(self.w().RunUntil(request.until.value_or(until), fn));
           })
      .def("time", [](PyWorld& self) { return self.w().time(); })
      .def("step_count", [](PyWorld& self) { return self.w().step_count(); })
      .def("dt", [](PyWorld& self) { return self.w().settings().dt; })
      .def("find", [](PyWorld& self, const std::string& name) { return Take(self.w().Find(name)); })
      .def("generation", [](PyWorld& self) { return self.w().generation(); })
      .def("resolve",
           [](PyWorld& self, uint32_t index, uint32_t gen) {
             return Take(self.w().Resolve({index, gen}));
           })
      .def("objects",
           [](PyWorld& self) {
             py::list out;
             for (const auto& o : self.w().Objects()) {
               py::dict d;
               d["name"] = o.name;
               d["type"] = o.type_id;
               d["kind"] = self.w().prepared() ? KindName(o.kind) : "";
               out.append(d);
             }
             return out;
           })
      .def("schema",
           [](PyWorld& self, uint32_t i) {
             const auto schema = Take(self.w().Schema(i));
             return FromJson(
                 choreo::core::SchemaJson(schema.data(), static_cast<uint32_t>(schema.size())));
           })
      .def("probe_names", [](PyWorld& self, uint32_t i) { return self.w().ProbeNames(i); })
      .def("action_names", [](PyWorld& self, uint32_t i) { return self.w().ActionNames(i); })
      .def("read_probe",
           [](PyWorld& self, uint32_t i, const std::string& name) {
             auto v = Take(self.w().ReadProbe(i, name));
             if (v.shape.empty()) return py::object(py::float_(v.data.at(0)));
             return py::object(ToArray(v.data, v.shape));
           })
      .def("apply_action",
           [](PyWorld& self, uint32_t i, const std::string& name, std::vector<double> args) {
             Check(self.w().ApplyAction(i, name, args));
           })
      .def("get_param",
           [](PyWorld& self, uint32_t i, const std::string& name) {
             return FromValue(Take(self.w().GetParam(i, name)));
           })
      .def("set_param",
           [](PyWorld& self, uint32_t i, const std::string& name, py::object value) {
             Check(self.w().SetParam(i, name, ToValue(value, name)));
           })
      .def("step_report",
           [](PyWorld& self, uint32_t i) {
             const auto r = Take(self.w().StepReportOf(i));
             auto flag_names = [](uint32_t flags) {
               py::list names;
               if (flags & choreo::sdk::StepReport::kNotConverged) names.append("not_converged");
               return names;
             };
             py::dict last;
             last["flags"] = flag_names(r.last.flags);
             last["newton_iterations"] = r.last.newton_iterations;
             last["max_residual"] = r.last.max_residual;
             py::dict d;
             d["steps"] = r.steps;
             d["flags"] = flag_names(r.flags);
             d["not_converged_steps"] = r.not_converged_steps;
             // None until a step did not converge
             const bool never = r.first_not_converged_step < 0;
             d["first_not_converged_step"] =
                 never ? py::object(py::none()) : py::object(py::int_(r.first_not_converged_step));
             d["first_not_converged_time"] =
                 never ? py::object(py::none()) : py::object(py::float_(r.first_not_converged_time));
             d["newton_iterations"] = r.newton_iterations;
             d["max_residual"] = r.max_residual;
             d["tolerance"] = r.tolerance;
             d["max_iterations"] = r.max_iterations;
             d["last"] = last;
             return d;
           })
      .def("snapshot", [](PyWorld& self) { return py::bytes(self.w().Snapshot()); })
      .def("restore", [](PyWorld& self, py::bytes b) { Check(self.w().Restore(std::string(b))); })
      .def("state_hash", [](PyWorld& self) { return self.w().StateHash(); })
      .def("record",
           [](PyWorld& self, const std::string& path, int64_t every) {
             choreo::core::RecordRequest request{.path = path, .every = every};
             if (auto* host = PyWorld::Host()) Check(host->BeforeRecord(self.w(), request));
             Check(request.skip ? self.w().Prepare()
                                : self.w().Record(request.path, request.every));
           })
      .def("stop_recording", [](PyWorld& self) { self.w().StopRecording(); })
      .def("set_view",
           [](PyWorld& self, std::optional<std::vector<double>> eye,
              std::optional<std::vector<double>> target, const std::string& follow, double fov) {
             World::View v;
             auto vec = [](const std::vector<double>& x, const char* what) {
               if (x.size() != 3) throw SceneError(std::string("camera: ") + what + " needs 3 components");
               return glm::dvec3(x[0], x[1], x[2]);
             };
             if (eye) v.eye = vec(*eye, "eye");
             if (target) v.target = vec(*target, "target");
             if (!follow.empty()) (void)Take(self.w().Find(follow));
             if (!(fov > 0.0 && fov < 3.1)) throw SceneError("camera: fov must be in (0, 3.1) rad");
             v.follow = follow;
             v.vertical_fov = fov;
             self.w().SetView(v);
           })
      .def("draw_count", [](PyWorld& self) {
        choreo::sdk::DrawList list;
        self.w().BuildDrawList(list);
        return list.primitives.size();
      });

  m.def("load", [](const std::string& path) {
    auto rec = Take(choreo::core::LoadRecording(path));
    py::dict out;
    out["time"] = ToArray(rec.time, {static_cast<int64_t>(rec.time.size())});
    for (const auto& [name, fields] : rec.objects) {
      py::dict obj;
      for (const auto& [field, f] : fields) {
        std::vector<int64_t> shape = {static_cast<int64_t>(rec.time.size())};
        shape.insert(shape.end(), f.shape.begin(), f.shape.end());
        obj[py::str(field)] = ToArray(f.data, shape);
      }
      out[py::str(name)] = obj;
    }
    py::dict models;
    for (const auto& [name, source] : rec.models) models[py::str(name)] = source;
    out["_models"] = models;
    return out;
  });

  m.def("export_bvh", [](const std::string& path, const std::string& model,
                         const std::vector<double>& frames, double fps, double scale) {
    auto character = Take(choreo::core::LoadCharacterDetached(model));
    choreo::sdk::Motion motion(
        std::make_shared<const choreo::sdk::CharacterModel>(std::move(character)), fps);
    motion.q = frames;
    choreo::sdk::BvhImportOptions options;
    options.scale = scale;
    const auto file = Take(choreo::sdk::MotionToBvh(motion, options));
    const choreo::sdk::Status ok = choreo::sdk::WriteBvh(file, path);
    if (!ok.ok()) throw SceneError(ok.message());
    return py::make_tuple(file.joints.size(), file.channel_count(), file.frame_count());
  });

  // Runs a filter: progress(dict) is called on every progress report; a KeyboardInterrupt
  // (SIGINT) during the run asks the filter to stop and keep its best result.
  m.def("run_filter", [](const std::string& type_id, const choreo::sdk::Motion& motion,
                         py::dict params, py::object progress) {
    auto on_progress = [&](const choreo::core::FilterProgress& p) {
      if (progress.is_none()) return;
      py::dict d;
      d["fraction"] = p.fraction;
      d["iteration"] = p.iteration;
      d["residual"] = p.residual;
      d["elapsed"] = p.elapsed;
      d["remaining"] = p.remaining;
      progress(d);
    };
    bool interrupted = false;
    auto cancelled = [&]() {
      // Python raises KeyboardInterrupt from the signal check; it becomes a cancellation here
      if (PyErr_CheckSignals() != 0) {
        if (PyErr_ExceptionMatches(PyExc_KeyboardInterrupt)) {
          PyErr_Clear();
          interrupted = true;
          return true;
        }
        throw py::error_already_set();
      }
      return false;
    };
    choreo::core::HostFilterContext context(on_progress, cancelled);
    choreo::sdk::Motion out = Take(choreo::core::RunFilter(type_id, motion, ToValues(params), context));
    py::dict report = choreo::python::ReportDict(context.report);
    report["interrupted"] = interrupted;
    return py::make_tuple(std::make_shared<choreo::sdk::Motion>(std::move(out)), report);
  });

  m.def("plugins", [] {
    return FromJson(
        choreo::core::FactoriesJson(choreo::core::PluginRegistry::Global().Factories()));
  });

  m.attr("ABI_VERSION") = CHOREO_ABI_VERSION;
  m.attr("__version__") = choreo::sdk::SdkVersion();
}
