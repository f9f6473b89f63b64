// Subcommands: run, check, view, plugins, conformance, --version (filter: filter_command.cc).
#include "commands.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>

#include <pybind11/embed.h>

#include "choreo/core/param_validation.h"
#include "choreo/core/plugin_registry.h"
#include "choreo/core/scene_runtime.h"
#include "choreo/core/schema_json.h"
#include "choreo/core/world.h"
#include "choreo/sdk/version.h"
#include "conformance.h"
#include "progress.h"
#include "render_output.h"
#include "view_session.h"

namespace py = pybind11;

namespace choreo::app {

namespace {

constexpr int kUsageError = 2;
constexpr int kSceneError = 1;

const char* kUsage = R"(usage: choreo COMMAND [ARGS]

  run SCENE.py [--until T] [--record F] [--every N] [--summary F] [--quiet]
               [--render out.mp4|out.png|out/frames/] [--still F.png] [--size WxH] [--fps N]
               [--samples N] [--speed S]
                                 run a scene script headless; --render draws it with the
                                 ray tracer, a video playing S simulated seconds per second
  check SCENE.py                 validate a scene (create its objects) without stepping
  sweep SCENE.py --param NAME=V1,V2,... [--param ...] [--seeds N] [--repeats R]
               [--design grid | list FILE.csv | random N] [--scheduler ADDRESS]
               [--workers K] [--record] [--quiet] -o RESULTS/
                                 run the scene at every point on Dask workers (a local
                                 cluster of K processes, or the scheduler at ADDRESS); writes
                                 RESULTS/results.csv, .pkl, plots/, failures.txt; a re-run
                                 skips points done; exit 1 when some point failed
  view SCENE.py [--size WxH] [--screenshot F.png] [--frames N]
                                 interactive viewer (the render_gl plugin)
  filter IN.bvh --with TYPE_ID [--param k=v]... -o OUT.bvh [--scale S] [--quiet]
                                 run a motion filter on a BVH file (S: metres per file
                                 unit, for reading and writing); Ctrl-C keeps the best
                                 result so far
  plugins [--describe ID] [--json] [--verbose]
                                 list factories and their parameter schemas
  conformance PLUGIN.so [--filter S]
                                 run the conformance kit on a plugin file
  new-plugin NAME --kind KIND [--dir D]
                                 scaffold an out-of-tree plugin (KIND: simulator, controller,
                                 integrator, environment, motion_filter, renderer)
  --version                      ABI version, SDK version, build configuration

environment: CHOREO_PLUGIN_PATH (':'-separated plugin folders or files, searched first),
             CHOREO_LOG=debug|info (log every plugin candidate)
)";

std::string ExeDirectory() {
  char buf[4096];
  ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return ".";
  std::string p(buf, static_cast<size_t>(n));
  return p.substr(0, p.rfind('/'));
}

bool Exists(const std::string& p) { return access(p.c_str(), F_OK) == 0; }

bool ParseDouble(const std::string& s, double& out) {
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && !s.empty() && std::isfinite(out);
}

using core::JsonNumber;
using core::JsonString;

// a JSON summary of every world the scene made: time, steps, hash, each simulator's centre of mass
// and step report (not-converged steps, Newton iterations, worst residual)
std::string Summary(double wall_seconds, const std::vector<std::shared_ptr<core::World>>& worlds) {
  std::ostringstream s;
  s << "{\n  \"wall_seconds\": " << JsonNumber(wall_seconds) << ",\n  \"worlds\": [";
  for (size_t w = 0; w < worlds.size(); ++w) {
    core::World& world = *worlds[w];
    s << (w ? "," : "") << "\n    {\"time\": " << JsonNumber(world.time())
      << ", \"steps\": " << world.step_count() << ", \"dt\": " << JsonNumber(world.settings().dt);
    if (world.prepared()) {
      char hash[32];
      std::snprintf(hash, sizeof(hash), "%016llx", static_cast<unsigned long long>(world.StateHash()));
      s << ", \"state_hash\": \"" << hash << "\"";
    }
    s << ", \"objects\": [";
    auto objects = world.Objects();
    for (size_t i = 0; i < objects.size(); ++i) {
      s << (i ? "," : "") << "\n      {\"name\": " << JsonString(objects[i].name)
        << ", \"type\": " << JsonString(objects[i].type_id);
      if (world.prepared() && objects[i].kind == CHOREO_KIND_SIMULATOR) {
        auto com = world.ReadProbe(static_cast<uint32_t>(i), "center_of_mass");
        if (com.ok()) {
          s << ", \"center_of_mass\": [" << JsonNumber(com.value().data[0]) << ", "
            << JsonNumber(com.value().data[1]) << ", " << JsonNumber(com.value().data[2]) << "]";
        }
        auto report = world.StepReportOf(static_cast<uint32_t>(i));
        if (report.ok()) {
          const core::SimulatorReport& r = report.value();
          s << ", \"step_report\": {\"not_converged_steps\": " << r.not_converged_steps
            << ", \"first_not_converged_step\": "
            << (r.first_not_converged_step < 0 ? std::string("null")
                                               : std::to_string(r.first_not_converged_step))
            << ", \"newton_iterations\": " << r.newton_iterations
            << ", \"max_residual\": " << JsonNumber(r.max_residual)
            << ", \"tolerance\": " << JsonNumber(r.tolerance) << "}";
        }
      }
      s << "}";
    }
    s << "]}";
  }
  s << "\n  ]\n}\n";
  return s.str();
}

// runs the script in the embedded interpreter; returns false (after printing) on an exception
bool ExecScript(const std::string& path, const Args& script_args) {
  try {
    py::module_ sys = py::module_::import("sys");
    py::list argv;
    argv.append(path);
    for (const std::string& a : script_args) argv.append(a);
    sys.attr("argv") = argv;
    sys.attr("path").attr("insert")(0, PythonDirectory());
    std::string dir = path.find('/') == std::string::npos ? "." : path.substr(0, path.rfind('/'));
    sys.attr("path").attr("insert")(1, dir);
    py::dict globals;
    globals["__name__"] = "__main__";
    globals["__file__"] = path;
    globals["__builtins__"] = py::module_::import("builtins");
    py::module_ builtins = py::module_::import("builtins");
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    py::object code = builtins.attr("compile")(text.str(), path, "exec");
    builtins.attr("exec")(code, globals);
    return true;
  } catch (py::error_already_set& e) {
    std::string type = py::str(e.type().attr("__name__"));
    if (type == "SceneError") {
      std::cerr << "error: " << py::str(e.value()).cast<std::string>() << "\n";
    } else if (type == "SystemExit") {
      py::object code = e.value().attr("code");
      if (code.is_none() || (py::isinstance<py::int_>(code) && code.cast<int>() == 0)) return true;
      std::cerr << "error: the scene called sys.exit(" << py::str(code).cast<std::string>() << ")\n";
    } else {
      // the full traceback: file and line of the failing scene statement (syntax errors too)
      py::module_ tb = py::module_::import("traceback");
      // compile errors come without a traceback object: pass None then
      py::object trace = e.trace() ? py::reinterpret_borrow<py::object>(e.trace()) : py::none();
      py::list lines = tb.attr("format_exception")(e.type(), e.value(), trace);
      std::string text;
      for (py::handle l : lines) text += py::str(l).cast<std::string>();
      std::cerr << "error in scene '" << path << "':\n" << text;
    }
    return false;
  }
}

// How `choreo run`, `check` or `view` runs a script, from its command line.
struct RunOptions {
  std::optional<double> until;        // --until: replaces every run(until=...) target
  std::optional<std::string> record;  // --record: recording path for the first world
  int64_t record_every = 1;           // steps between recorded frames with --record
  bool check_only = false;            // `choreo check` and `choreo view`: prepare, never step
  bool progress = true;               // show progress on a terminal
};

// The app's side of the scene runtime: it applies the command line to the worlds the script
// builds, and keeps them (strongly: the summary, `check` and `view` read them after the script
// ends, even those the script dropped) until Release(). Installed only while a script runs
// under the app, so a scene imported from plain Python sees none of this.
class ScriptHost final : public core::SceneHost {
 public:
  explicit ScriptHost(const RunOptions& options) : options_(options) {
    core::SceneRuntime::Get().host = this;
  }
  ~ScriptHost() override {
    if (core::SceneRuntime::Get().host == this) core::SceneRuntime::Get().host = nullptr;
  }
  ScriptHost(const ScriptHost&) = delete;
  ScriptHost& operator=(const ScriptHost&) = delete;

  // called with the first world the script creates (the renderer attaches to it)
  std::function<void(core::World&)> on_first_world;

  void WorldCreated(const std::shared_ptr<core::World>& world) override {
    worlds_.push_back(world);
    if (worlds_.size() == 1 && on_first_world) on_first_world(*world);
  }

  sdk::Status BeforeStepping(core::World& world, core::SteppingRequest& request) override {
    stepped_ = true;
    if (options_.check_only) {
      request.skip = true;
      return sdk::Status::Ok();
    }
    if (request.until && options_.until) request.until = options_.until;
    request.progress = request.progress && options_.progress;
    if (request.progress) request.on_progress = TerminalProgress();
    // --record F: the first world records from its first step, whether or not the script asked
    if (options_.record && IsFirst(world) && !recording_started_) {
      recording_started_ = true;
      return world.Record(*options_.record, options_.record_every);
    }
    return sdk::Status::Ok();
  }

  sdk::Status BeforeRecord(core::World& world, core::RecordRequest& request) override {
    if (options_.check_only) {
      request.skip = true;
    } else if (options_.record && IsFirst(world)) {
      // the host's path wins for the first world; a second record() call reopens the same file,
      // as the script asked
      request.path = *options_.record;
      request.every = options_.record_every;
      recording_started_ = true;
    }
    return sdk::Status::Ok();
  }

  // the worlds the script created, in order
  const std::vector<std::shared_ptr<core::World>>& worlds() const { return worlds_; }
  // whether the script called run() or step() on any world
  bool stepped() const { return stepped_; }
  // destroys the worlds (closing their recordings) while the plugins are still loaded
  void Release() { worlds_.clear(); }

 private:
  bool IsFirst(const core::World& world) const {
    return !worlds_.empty() && worlds_.front().get() == &world;
  }

  RunOptions options_;
  std::vector<std::shared_ptr<core::World>> worlds_;
  bool stepped_ = false;
  bool recording_started_ = false;
};

}  // namespace

// the folder holding the `choreo` Python package: the build tree's or the install tree's
std::string PythonDirectory() {
  const std::string exe = ExeDirectory();
  for (const std::string& d : {exe + "/../python", exe + "/../lib/choreo/python"}) {
    if (Exists(d + "/choreo/__init__.py")) return d;
  }
  return exe + "/../python";
}

int Usage(const std::string& problem) {
  if (!problem.empty()) std::cerr << "choreo: " << problem << "\n\n";
  std::cerr << kUsage;
  return kUsageError;
}

int VersionCommand() {
  std::cout << "choreo " << sdk::SdkVersion() << "\n"
            << "ABI version " << CHOREO_ABI_VERSION << ", build tag 0x" << std::hex
            << sdk::SdkBuildTag() << std::dec << "\n"
            << "build: " << sdk::BuildConfiguration() << "\n";
  return 0;
}

int RunCommand(const Args& args, bool check_only) {
  RunOptions options;
  options.check_only = check_only;
  std::string scene, summary_path;
  Args script_args;
  bool every_given = false;
  bool rendering = false;
  RenderOptions render;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const char* flag) -> const std::string* {
      if (i + 1 >= args.size()) return nullptr;
      (void)flag;
      return &args[++i];
    };
    if (a == "--until") {
      const std::string* v = value("--until");
      double t = 0;
      if (!v || !ParseDouble(*v, t) || t < 0) {
        return Usage("--until needs a non-negative time in seconds" + (v ? ", got '" + *v + "'" : std::string()));
      }
      options.until = t;
    } else if (a == "--record") {
      const std::string* v = value("--record");
      if (!v) return Usage("--record needs a file path");
      options.record = *v;
    } else if (a == "--every") {
      const std::string* v = value("--every");
      double n = 0;
      if (!v || !ParseDouble(*v, n) || n < 1 || n != std::floor(n)) {
        return Usage("--every needs a whole number of steps ≥ 1");
      }
      options.record_every = static_cast<int64_t>(n);
      every_given = true;
    } else if (a == "--summary") {
      const std::string* v = value("--summary");
      if (!v) return Usage("--summary needs a file path");
      summary_path = *v;
    } else if (a == "--quiet") {
      options.progress = false;
    } else if (a == "--render" || a == "--still") {
      const std::string* v = value(a.c_str());
      if (!v) return Usage(a + " needs a path");
      (a == "--render" ? render.path : render.still) = *v;
      rendering = true;
    } else if (a == "--size") {
      const std::string* v = value("--size");
      if (!v) return Usage("--size needs WIDTHxHEIGHT");
      sdk::Status ok = ParseSize(*v, render.width, render.height);
      if (!ok.ok()) return Usage(ok.message());
    } else if (a == "--fps" || a == "--samples" || a == "--speed") {
      const std::string* v = value(a.c_str());
      double n = 0;
      if (!v || !ParseDouble(*v, n) || n <= 0 || (a == "--samples" && (n != std::floor(n) || n > 1024))) {
        return Usage(a + (a == "--samples" ? " needs a whole number of samples, 1 to 1024" : " needs a number > 0"));
      }
      if (a == "--fps") {
        render.fps = n;
      } else if (a == "--speed") {
        render.speed = n;
      } else {
        render.samples = static_cast<int>(n);
      }
    } else if (a == "--") {
      script_args.assign(args.begin() + static_cast<long>(i) + 1, args.end());
      break;
    } else if (scene.empty() && a.rfind("--", 0) != 0) {
      scene = a;
    } else {
      return Usage("unknown option '" + a + "' for " + (check_only ? "check" : "run"));
    }
  }
  if (scene.empty()) return Usage(std::string(check_only ? "check" : "run") + " needs a scene script");
  if (every_given && !options.record) return Usage("--every sets the rate of --record; give --record F too");
  if (rendering && render.path.empty()) return Usage("--still is written with --render; give --render too");
  if (!Exists(scene)) {
    std::cerr << "error: scene '" << scene << "' does not exist\n";
    return kSceneError;
  }
  ScriptHost host(options);
  // every render option is checked before the scene runs, so a typo costs no simulation
  std::unique_ptr<RenderOutput> output;
  if (rendering && !check_only) {
    auto made = RenderOutput::Create(render);
    if (!made.ok()) {
      std::cerr << "error: " << made.status().message() << "\n";
      return kUsageError;
    }
    output = std::move(made).value();
    host.on_first_world = [&output](core::World& world) { output->Attach(world); };
  }
  const auto start = std::chrono::steady_clock::now();
  bool ok;
  {
    // Debian's interpreter, whatever python3 comes first on PATH (a pyenv shim has no numpy)
    PyConfig config;
    PyConfig_InitPythonConfig(&config);
    PyConfig_SetString(&config, &config.program_name, L"" CHOREO_PYTHON_EXECUTABLE);
    py::scoped_interpreter interpreter(&config);
    ok = ExecScript(scene, script_args);
    const auto& worlds = host.worlds();
    if (ok && !host.stepped() && !worlds.empty()) {
      core::World& first = *worlds.front();
      sdk::Status status = sdk::Status::Ok();
      if (check_only) {
        status = first.Prepare();
      } else if (options.until) {
        if (options.record) status = first.Record(*options.record, options.record_every);
        if (status.ok()) status = first.RunUntil(*options.until, options.progress ? TerminalProgress() : nullptr);
      } else {
        std::cerr << "choreo: the scene built a world but never ran it; pass --until T to run it\n";
      }
      if (!status.ok()) {
        std::cerr << "error: " << status.message() << "\n";
        ok = false;
      }
    }
    if (check_only && ok) {
      for (const auto& w : worlds) {
        sdk::Status status = w->Prepare();
        if (!status.ok()) {
          std::cerr << "error: " << status.message() << "\n";
          ok = false;
        }
      }
      if (ok) std::cout << "scene '" << scene << "' is valid (" << worlds.size() << " world(s))\n";
    }
    if (output) {
      const core::World* first = worlds.empty() ? nullptr : worlds.front().get();
      sdk::Status done = output->Finish();
      if (first && !first->frame_error().ok()) {
        std::cerr << "error: rendering failed: " << first->frame_error().message()
                  << " (the simulation ran to its end"
                  << (options.record ? " and its recording is complete" : "") << ")\n";
        ok = false;
      } else if (!done.ok()) {
        std::cerr << "error: " << done.message() << "\n";
        ok = false;
      } else {
        std::cerr << "wrote " << render.path << " (" << output->frames() << " frames, " << render.width
                  << "x" << render.height << ")" << (render.still.empty() ? "" : " and " + render.still)
                  << "\n";
      }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!summary_path.empty()) {
      std::ofstream out(summary_path);
      if (!out) {
        std::cerr << "error: cannot write summary '" << summary_path << "'\n";
        ok = false;
      } else {
        out << Summary(wall, worlds);
      }
    }
    // recordings are closed (and worlds destroyed) while the plugins are still loaded
    host.Release();
  }
  return ok ? 0 : kSceneError;
}

int ViewCommand(const Args& args) {
  std::string scene, viewer_id = "choreo.render_gl.viewer";
  sdk::ViewerOptions view;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--size" && i + 1 < args.size()) {
      sdk::Status ok = ParseSize(args[++i], view.width, view.height);
      if (!ok.ok()) return Usage(ok.message());
    } else if (args[i] == "--frames" && i + 1 < args.size()) {
      double n = 0;
      if (!ParseDouble(args[++i], n) || n < 0 || n != std::floor(n)) return Usage("--frames needs a whole number");
      view.max_frames = static_cast<int>(n);
    } else if (args[i] == "--screenshot" && i + 1 < args.size()) {
      view.screenshot_path = args[++i];
    } else if (args[i] == "--viewer" && i + 1 < args.size()) {
      viewer_id = args[++i];
    } else if (scene.empty() && args[i].rfind("--", 0) != 0) {
      scene = args[i];
    } else {
      return Usage("unknown option '" + args[i] + "' for view");
    }
  }
  if (scene.empty()) return Usage("view needs a scene script");
  const std::string headless = "render the scene headless instead:\n  choreo run " + scene +
                               " --render out.mp4 --still out.png\n";
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((!display || !*display) && (!wayland || !*wayland)) {
    std::cerr << "choreo view: no display (DISPLAY is not set), so no window can open; " << headless;
    return kUsageError;
  }
  auto factory = core::PluginRegistry::Global().Find(viewer_id);
  if (!factory.ok()) {
    std::cerr << "choreo view: the viewer '" << viewer_id << "' is not available: " << factory.status().message()
              << "\n" << headless;
    return kUsageError;
  }
  if (!Exists(scene)) {
    std::cerr << "error: scene '" << scene << "' does not exist\n";
    return kSceneError;
  }
  view.title = "choreo view " + scene;
  // the script builds the scene (its run() calls only prepare); the viewer then drives it
  RunOptions options;
  options.check_only = true;
  ScriptHost host(options);
  bool ok;
  {
    PyConfig config;
    PyConfig_InitPythonConfig(&config);
    PyConfig_SetString(&config, &config.program_name, L"" CHOREO_PYTHON_EXECUTABLE);
    py::scoped_interpreter interpreter(&config);
    ok = ExecScript(scene, {});
    if (ok && host.worlds().empty()) {
      std::cerr << "error: the scene made no world to view\n";
      ok = false;
    }
    if (ok) {
      core::World& world = *host.worlds().front();
      sdk::Status status = world.Prepare();
      auto made = status.ok() ? core::DetachedObject::Create(*factory.value(), {}, "viewer")
                              : sdk::Result<std::unique_ptr<core::DetachedObject>>(status);
      auto* viewer = made.ok() ? made.value()->object()->As<sdk::InteractiveViewer>() : nullptr;
      if (!made.ok()) {
        status = made.status();
      } else if (!viewer) {
        status = sdk::Status::Error("'" + viewer_id + "' cannot run an interactive window");
      } else {
        ViewSession session(world);
        status = viewer->Run(session, view);
      }
      if (!status.ok()) {
        std::cerr << "choreo view: " << status.message() << "\n" << headless;
        ok = false;
      }
    }
    host.Release();
  }
  return ok ? 0 : kSceneError;
}

namespace {

using core::KindName;

std::string DefaultText(const ChoreoParamSpec& s) {
  if (s.flags & CHOREO_PARAM_REQUIRED) return "(required)";
  auto d = core::DefaultValue(s);
  return d.ok() ? sdk::FormatValue(d.value()) : "(invalid default: " + d.status().message() + ")";
}

// one schema entry and, for records and tagged values, its fields or alternatives indented below
void DescribeSpec(const ChoreoParamSpec& s, const std::string& indent, std::ostream& out) {
  out << indent << s.name << " : " << sdk::ParamTypeName(s.type);
  if (s.unit && *s.unit && std::string(s.unit) != "1") out << " [" << s.unit << "]";
  out << " = " << DefaultText(s);
  if (s.type == CHOREO_PARAM_REAL || s.type == CHOREO_PARAM_INT || s.type == CHOREO_PARAM_VEC3 ||
      s.type == CHOREO_PARAM_VEC2 || s.type == CHOREO_PARAM_REAL_LIST ||
      s.type == CHOREO_PARAM_VEC3_LIST || s.type == CHOREO_PARAM_GRID) {
    if (std::fabs(s.min) < 1e300 || std::fabs(s.max) < 1e300) {
      out << "  range [" << sdk::FormatValue(s.min) << ", " << sdk::FormatValue(s.max) << "]";
    }
  }
  auto extent = [](const ChoreoExtent& e) {
    return std::to_string(e.min) + ".." + (e.max ? std::to_string(e.max) : std::string("any"));
  };
  if (s.type == CHOREO_PARAM_RECORD_LIST) out << "  records " << extent(s.rows);
  if (s.type == CHOREO_PARAM_GRID) out << "  shape " << extent(s.rows) << " x " << extent(s.cols);
  if (s.type == CHOREO_PARAM_ENUM) out << "  one of " << s.choices;
  if (s.type == CHOREO_PARAM_OBJECT && s.choices && *s.choices) out << "  (a " << s.choices << ")";
  if (s.flags & CHOREO_PARAM_LIVE) out << "  LIVE";
  out << "\n" << indent << "    " << s.doc << "\n";
  for (uint32_t i = 0; i < s.child_count; ++i) DescribeSpec(s.children[i], indent + "    ", out);
}

void DescribeText(const core::FactoryInfo& f, std::ostream& out) {
  const ChoreoFactory& fac = *f.factory;
  out << f.id << "  (" << KindName(fac.kind) << ", plugin " << f.plugin << " " << f.plugin_version << ")\n"
      << "  " << (fac.summary ? fac.summary : "") << "\n  file: " << f.file << "\n";
  if (fac.param_count == 0) out << "  no parameters\n";
  for (uint32_t i = 0; i < fac.param_count; ++i) DescribeSpec(fac.params[i], "  ", out);
  if (fac.example_params) {
    out << "  example: " << fac.example_params;
    if (fac.example_objects) out << "   with " << fac.example_objects;
    out << "\n";
  }
}

}  // namespace

int PluginsCommand(const Args& args) {
  bool json = false, verbose = false;
  std::string describe;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--json") json = true;
    else if (args[i] == "--verbose" || args[i] == "-v") verbose = true;
    else if (args[i] == "--describe" && i + 1 < args.size()) describe = args[++i];
    else return Usage("unknown option '" + args[i] + "' for plugins");
  }
  core::PluginRegistry& reg = core::PluginRegistry::Global();
  if (!describe.empty()) {
    auto f = reg.Find(describe);
    if (!f.ok()) {
      std::cerr << "error: " << f.status().message() << "\n";
      return kSceneError;
    }
    if (json) {
      std::cout << core::FactoryJson(*f.value()) << "\n";
    } else {
      DescribeText(*f.value(), std::cout);
    }
    return 0;
  }
  auto factories = reg.Factories();
  if (json) {
    std::cout << core::FactoriesJson(factories) << "\n";
    return 0;
  }
  for (const auto* f : factories) {
    std::printf("%-40s %-12s %s\n", f->id.c_str(), KindName(f->factory->kind),
                f->factory->summary ? f->factory->summary : "");
  }
  int rejected = 0;
  for (const auto& r : reg.load_log()) {
    if (!r.loaded) ++rejected;
    if (verbose || !r.loaded) {
      std::fprintf(verbose ? stdout : stderr, "%s %s: %s\n", r.loaded ? "loaded  " : "rejected", r.file.c_str(),
                   r.detail.c_str());
    }
  }
  std::printf("%zu factories from %zu files%s\n", factories.size(), reg.load_log().size(),
              rejected ? (", " + std::to_string(rejected) + " rejected").c_str() : "");
  return 0;
}

int ConformanceCommand(const Args& args) {
  conformance::Options options;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--filter" && i + 1 < args.size()) options.filter = args[++i];
    else if (options.plugin_path.empty() && args[i].rfind("--", 0) != 0) options.plugin_path = args[i];
    else return Usage("unknown option '" + args[i] + "' for conformance");
  }
  if (options.plugin_path.empty()) return Usage("conformance needs a plugin file");
  if (!Exists(options.plugin_path)) {
    std::cerr << "error: plugin file '" << options.plugin_path << "' does not exist\n";
    return kSceneError;
  }
  std::cout << "conformance: " << options.plugin_path << "\n";
  return conformance::Run(options, std::cout);
}

}  // namespace choreo::app
