// The conformance kit (see conformance.h).
#include "conformance.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cfloat>
#include <cmath>
#include <cstring>
#include <functional>
#include <sstream>
#include <vector>

#include "choreo/core/param_validation.h"
#include "choreo/core/plugin_registry.h"
#include "choreo/core/world.h"
#include "choreo/core/detached.h"
#include "choreo/core/log.h"
#include "choreo/sdk/integrator.h"
#include "choreo/sdk/motion_filter.h"
#include "choreo/sdk/renderer.h"
#include "choreo/sdk/viewer.h"
#include "reference_systems.h"

extern "C" int __lsan_do_recoverable_leak_check() __attribute__((weak));

namespace choreo::conformance {

namespace {

using core::FactoryInfo;
using core::PluginRegistry;
using core::World;

// The kit's side of a filter run: records progress calls, cancelled from the start when asked.
class KitFilterContext final : public sdk::FilterContext {
 public:
  explicit KitFilterContext(bool cancelled) : cancelled_(cancelled) {}
  void Progress(double, int, double) override { ++calls_; }
  bool Cancelled() const override { return cancelled_; }

 private:
  bool cancelled_;
  int calls_ = 0;
};

// a check's verdict: empty message = pass
struct Check {
  std::string name;
  std::function<std::string()> body;
};

std::string Fmt(double x) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g", x);
  return buf;
}

bool IsSnakeCase(const char* s) {
  if (!s || !*s || !(*s >= 'a' && *s <= 'z')) return false;
  for (; *s; ++s) {
    if (!((*s >= 'a' && *s <= 'z') || (*s >= '0' && *s <= '9') || *s == '_')) return false;
  }
  return true;
}

// ---- building worlds from a factory's example configuration ----

struct Example {
  core::WorldSettings settings;
  struct Obj {
    std::string name, type;
    std::map<std::string, sdk::Value> params;
  };
  std::vector<Obj> objects;
  std::map<std::string, sdk::Value> params;
};

std::string ParseExample(const FactoryInfo& f, Example& ex) {
  ex.settings.ground = false;
  ex.settings.integrator = kKitIntegratorId;
  const ChoreoFactory& fac = *f.factory;
  if (fac.example_objects) {
    std::stringstream in(fac.example_objects);
    std::string item;
    while (std::getline(in, item, ';')) {
      size_t b = item.find_first_not_of(" \t");
      if (b == std::string::npos) continue;
      item = item.substr(b);
      size_t space = item.find(' ');
      std::string head = item.substr(0, space);
      std::string rest = space == std::string::npos ? "" : item.substr(space + 1);
      auto kv = core::ParseKeyValues(rest);
      if (!kv.ok()) return "example_objects: " + kv.status().message();
      if (head == "world") {
        // world settings: dt, gravity, ground
        for (auto& [k, v] : kv.value()) {
          if (k == "dt") ex.settings.dt = std::holds_alternative<double>(v) ? std::get<double>(v)
                                                                               : std::get<int64_t>(v);
          else if (k == "gravity" && std::holds_alternative<glm::dvec3>(v)) ex.settings.gravity = std::get<glm::dvec3>(v);
          else if (k == "ground" && std::holds_alternative<bool>(v)) ex.settings.ground = std::get<bool>(v);
          else return "example_objects: unknown world setting '" + k + "'";
        }
        continue;
      }
      size_t eq = head.find('=');
      if (eq == std::string::npos) return "example_objects entry '" + item + "' is not name=type.id ...";
      ex.objects.push_back({head.substr(0, eq), head.substr(eq + 1), kv.value()});
    }
  }
  if (fac.example_params) {
    auto kv = core::ParseKeyValues(fac.example_params);
    if (!kv.ok()) return "example_params: " + kv.status().message();
    ex.params = kv.value();
  }
  return "";
}

// a world holding the object under test (or, for an integrator, an oscillator it drives)
sdk::Result<std::unique_ptr<World>> BuildWorld(PluginRegistry& reg, const FactoryInfo& f,
                                               const std::map<std::string, sdk::Value>* override_params,
                                               int threads = 1) {
  Example ex;
  std::string err = ParseExample(f, ex);
  if (!err.empty()) return sdk::Status::Error(err);
  ex.settings.threads = threads;
  const auto& params = override_params ? *override_params : ex.params;
  if (f.factory->kind == CHOREO_KIND_INTEGRATOR) {
    ex.settings.integrator = f.id;
    ex.settings.integrator_params = params;
    auto w = World::Create(ex.settings, &reg);
    if (!w.ok()) return w.status();
    (void)w.value()->Add(kOscillatorId, "oscillator", {}, {});
    return w;
  }
  auto w = World::Create(ex.settings, &reg);
  if (!w.ok()) return w.status();
  for (const auto& o : ex.objects) (void)w.value()->Add(o.type, o.name, o.params, {});
  (void)w.value()->Add(f.id, "under_test", params, {});
  return w;
}

// creates a detached object from the example configuration, exercises it once and destroys it
std::string CreateDetached(const FactoryInfo& f) {
  Example ex;
  std::string err = ParseExample(f, ex);
  if (!err.empty()) return err;
  auto made = core::DetachedObject::Create(f, ex.params, "under_test");
  if (!made.ok()) return made.status().message();
  sdk::Object* object = made.value()->object();
  std::string verdict;
  if (f.factory->kind == CHOREO_KIND_RENDERER) {
    sdk::DrawList draw;
    draw.Sphere({0, 0, 0.5}, 0.5, {1, 0, 0, 1});
    draw.Plane({0, 0, 0}, {0, 0, 1}, 10, {0.5, 0.5, 0.5, 1});
    sdk::Image image;
    image.width = 64;
    image.height = 48;
    sdk::Status ok = static_cast<sdk::Renderer*>(object)->Render(draw, sdk::Camera{}, image);
    // an interactive viewer may need a display to draw at all; it must say so, not crash
    const bool interactive = object->As<sdk::InteractiveViewer>() != nullptr;
    if (!ok.ok()) {
      if (!interactive) verdict = "Render of a 64x48 frame failed: " + ok.message();
    } else if (image.rgba.size() != 64u * 48u * 4u) {
      verdict = "Render left the image at the wrong size";
    }
  } else if (f.factory->kind == CHOREO_KIND_MOTION_FILTER) {
    // three frames of the reference arm, and the same run cancelled from the start
    auto arm = sdk::BuiltinCharacter("rig_arm2");
    sdk::Motion motion(std::make_shared<const sdk::CharacterModel>(arm.value()), 30.0, 3);
    for (size_t f = 0; f < 3; ++f) {
      for (int k = 0; k < motion.nq(); ++k) motion.frame(f)[k] = 0.1 * static_cast<double>(f + k);
    }
    for (bool cancel : {false, true}) {
      KitFilterContext context(cancel);
      auto out = static_cast<sdk::MotionFilter*>(object)->Apply(motion, context);
      // an error is a valid answer to an arbitrary motion; a crash is not, nor a malformed result
      if (out.ok()) {
        if (sdk::Status s = out.value().Check(); !s.ok()) {
          verdict = std::string("Apply") + (cancel ? " (cancelled)" : "") +
                    " returned a malformed motion: " + s.message();
        }
      }
    }
  }
  return verdict;
}

bool Steppable(const FactoryInfo& f) {
  return f.factory->kind != CHOREO_KIND_RENDERER && f.factory->kind != CHOREO_KIND_MOTION_FILTER;
}

// ---- the checks ----

std::string CheckParams(const FactoryInfo& f) {
  std::string problems;
  const ChoreoFactory& fac = *f.factory;
  std::vector<std::string> seen;
  if (!fac.summary || !*fac.summary) problems += "\n  the factory has no summary";
  bool required = false;
  for (uint32_t i = 0; i < fac.param_count; ++i) {
    const ChoreoParamSpec& s = fac.params[i];
    const std::string name = s.name ? s.name : "(null)";
    if (!IsSnakeCase(s.name)) problems += "\n  parameter '" + name + "' is not snake_case";
    for (const std::string& n : seen) {
      if (n == name) problems += "\n  parameter '" + name + "' is declared twice";
    }
    seen.push_back(name);
    if (!s.doc || !*s.doc) problems += "\n  parameter '" + name + "' has no doc";
    if (s.type == CHOREO_PARAM_REAL && (!s.unit || !*s.unit)) {
      problems += "\n  real parameter '" + name + "' has no unit (use \"1\" when dimensionless)";
    }
    if (s.min > s.max) problems += "\n  parameter '" + name + "' has min > max";
    if (s.type == CHOREO_PARAM_ENUM && (!s.choices || !*s.choices)) {
      problems += "\n  enum parameter '" + name + "' has no choices";
    }
    // records and tagged values need their parts, each documented like a parameter
    const bool structured = s.type == CHOREO_PARAM_RECORD || s.type == CHOREO_PARAM_RECORD_LIST ||
                            s.type == CHOREO_PARAM_TAGGED;
    if (structured && (!s.children || s.child_count == 0)) {
      problems += "\n  " + std::string(sdk::ParamTypeName(s.type)) + " parameter '" + name +
                  "' declares no " + (s.type == CHOREO_PARAM_TAGGED ? "alternatives" : "fields");
    }
    for (uint32_t c = 0; structured && s.children && c < s.child_count; ++c) {
      const ChoreoParamSpec& part = s.children[c];
      const std::string at = name + "." + (part.name ? part.name : "(null)");
      if (!IsSnakeCase(part.name)) problems += "\n  parameter '" + at + "' is not snake_case";
      if (!part.doc || !*part.doc) problems += "\n  parameter '" + at + "' has no doc";
      if (part.type == CHOREO_PARAM_REAL && (!part.unit || !*part.unit)) {
        problems += "\n  real parameter '" + at + "' has no unit (use \"1\" when dimensionless)";
      }
    }
    if ((s.rows.max != 0 && s.rows.min > s.rows.max) ||
        (s.cols.max != 0 && s.cols.min > s.cols.max)) {
      problems += "\n  parameter '" + name + "' has a minimum count above its maximum";
    }
    if (s.flags & CHOREO_PARAM_REQUIRED) {
      required = true;
      continue;
    }
    auto def = core::DefaultValue(s);
    if (!def.ok()) problems += "\n  parameter '" + name + "': " + def.status().message();
  }
  if (required && !fac.example_params) {
    problems += "\n  the factory has required parameters but no example configuration";
  }
  return problems.empty() ? "" : "schema problems:" + problems;
}

std::string CheckCreate(PluginRegistry& reg, const FactoryInfo& f) {
  if (!Steppable(f)) return CreateDetached(f);
  auto w = BuildWorld(reg, f, nullptr);
  if (!w.ok()) return w.status().message();
  sdk::Status ok = w.value()->Prepare();
  return ok.ok() ? "" : "creating with the defaults or the example configuration failed:\n" + ok.message();
}

std::string CheckBounds(PluginRegistry& reg, const FactoryInfo& f) {
  Example ex;
  std::string err = ParseExample(f, ex);
  if (!err.empty()) return err;
  std::string problems;
  const ChoreoFactory& fac = *f.factory;
  for (uint32_t i = 0; i < fac.param_count; ++i) {
    const ChoreoParamSpec& s = fac.params[i];
    const bool scalar = s.type == CHOREO_PARAM_REAL || s.type == CHOREO_PARAM_INT;
    const bool vector = s.type == CHOREO_PARAM_VEC3 || s.type == CHOREO_PARAM_VEC2;
    if (!scalar && !vector) continue;
    for (int side = 0; side < 2; ++side) {
      const double bound = side == 0 ? s.min : s.max;
      if (std::fabs(bound) >= 1e300) continue;  // unbounded
      const double eps = s.type == CHOREO_PARAM_INT ? 1.0 : std::max(1e-9, 1e-6 * std::fabs(bound));
      const double bad = side == 0 ? bound - eps : bound + eps;
      auto params = ex.params;
      if (scalar) {
        params[s.name] = s.type == CHOREO_PARAM_INT ? sdk::Value{static_cast<int64_t>(bad)} : sdk::Value{bad};
      } else if (s.type == CHOREO_PARAM_VEC3) {
        params[s.name] = sdk::Value{glm::dvec3(bad)};
      } else {
        params[s.name] = sdk::Value{glm::dvec2(bad)};
      }
      sdk::Status ok = sdk::Status::Ok();
      if (Steppable(f)) {
        auto w = BuildWorld(reg, f, &params);
        if (!w.ok()) return w.status().message();
        ok = w.value()->Prepare();
      } else {
        auto made = core::DetachedObject::Create(f, params, "under_test");
        if (!made.ok()) ok = made.status();
      }
      const std::string quoted = "'" + std::string(s.name) + "'";
      if (ok.ok()) {
        problems += "\n  " + quoted + " = " + Fmt(bad) + " (just " + (side ? "above" : "below") +
                    " the bound " + Fmt(bound) + ") was accepted";
      } else if (ok.message().find(quoted) == std::string::npos) {
        problems += "\n  " + quoted + " = " + Fmt(bad) + " was rejected without naming the parameter: " +
                    ok.message();
      }
    }
  }
  return problems.empty() ? "" : "bounds not enforced:" + problems;
}

std::string CheckSnapshot(PluginRegistry& reg, const FactoryInfo& f) {
  if (!Steppable(f)) return "";
  auto built = BuildWorld(reg, f, nullptr);
  if (!built.ok()) return built.status().message();
  World& w = *built.value();
  sdk::Status ok = w.Step(10);
  if (!ok.ok()) return ok.message();
  const std::string snap = w.Snapshot();
  const uint64_t at_snapshot = w.StateHash();
  if (!(ok = w.Step(20)).ok()) return ok.message();
  const uint64_t first = w.StateHash();
  if (!(ok = w.Restore(snap)).ok()) return ok.message();
  if (w.StateHash() != at_snapshot) return "restore did not bring back the snapshot's state";
  if (!(ok = w.Step(20)).ok()) return ok.message();
  const uint64_t second = w.StateHash();
  if (first != second) {
    return "snapshot -> 20 steps -> restore -> 20 steps differs from the first 20 steps (hash " +
           std::to_string(first) + " vs " + std::to_string(second) +
           "): some state lives outside the declared layout";
  }
  return "";
}

std::string CheckDeterminism(PluginRegistry& reg, const FactoryInfo& f) {
  if (!Steppable(f)) return "";
  uint64_t hashes[4] = {};
  const int threads[4] = {1, 1, 2, 4};
  for (int k = 0; k < 4; ++k) {
    auto built = BuildWorld(reg, f, nullptr, threads[k]);
    if (!built.ok()) return built.status().message();
    sdk::Status ok = built.value()->Step(200);
    if (!ok.ok()) return ok.message();
    hashes[k] = built.value()->StateHash();
  }
  if (hashes[0] != hashes[1]) return "two fresh runs of 200 steps differ";
  if (hashes[0] != hashes[2]) return "one thread and two threads give different states after 200 steps";
  if (hashes[0] != hashes[3]) return "one thread and four threads give different states after 200 steps";
  return "";
}

// every LIVE parameter accepts its own current value while the world runs
std::string CheckLive(PluginRegistry& reg, const FactoryInfo& f) {
  auto built = BuildWorld(reg, f, nullptr);
  if (!built.ok()) return built.status().message();
  World& w = *built.value();
  sdk::Status ok = w.Step(1);
  if (!ok.ok()) return ok.message();
  auto index = w.Find("under_test");
  if (!index.ok()) return index.status().message();
  std::string problems;
  for (uint32_t i = 0; i < f.factory->param_count; ++i) {
    const ChoreoParamSpec& s = f.factory->params[i];
    if (!(s.flags & CHOREO_PARAM_LIVE)) continue;
    auto value = w.GetParam(index.value(), s.name);
    if (!value.ok()) return value.status().message();
    sdk::Status set = w.SetParam(index.value(), s.name, value.value());
    if (!set.ok()) problems += "\n  LIVE parameter '" + std::string(s.name) + "' refused a change: " + set.message();
  }
  if (!problems.empty()) return "LIVE parameters that cannot change while running (override SetLiveParam):" + problems;
  return (ok = w.Step(1)).ok() ? "" : ok.message();
}

std::string CheckFinite(PluginRegistry& reg, const FactoryInfo& f) {
  if (!Steppable(f)) return "";
  auto built = BuildWorld(reg, f, nullptr);
  if (!built.ok()) return built.status().message();
  // the world's guard scans the whole state after every step and names the first bad value
  sdk::Status ok = built.value()->Step(1000);
  return ok.ok() ? "" : ok.message();
}

std::string CheckLifecycle(PluginRegistry& reg, const FactoryInfo& f) {
  for (int cycle = 0; cycle < 100; ++cycle) {
    if (!Steppable(f)) {
      std::string verdict = CreateDetached(f);
      if (!verdict.empty()) return "cycle " + std::to_string(cycle) + ": " + verdict;
      continue;
    }
    auto built = BuildWorld(reg, f, nullptr);
    if (!built.ok()) return built.status().message();
    sdk::Status ok = built.value()->Prepare();
    if (!ok.ok()) return "cycle " + std::to_string(cycle) + ": " + ok.message();
    if (!(ok = built.value()->Step(2)).ok()) return ok.message();
  }
  if (__lsan_do_recoverable_leak_check && __lsan_do_recoverable_leak_check() != 0) {
    return "LeakSanitizer found leaks after 100 create/destroy cycles (see the report above)";
  }
  return "";
}

// global error of x(T) against cos(ωT) at step h
double OscillatorError(PluginRegistry& reg, const FactoryInfo& f, double h, double T,
                       std::string& err) {
  core::WorldSettings s;
  s.ground = false;
  s.dt = h;
  s.integrator = f.id;
  auto w = World::Create(s, &reg);
  if (!w.ok()) {
    err = w.status().message();
    return 0;
  }
  (void)w.value()->Add(kOscillatorId, "oscillator", {}, {});
  sdk::Status ok = w.value()->Step(static_cast<int64_t>(std::llround(T / h)));
  if (!ok.ok()) {
    err = ok.message();
    return 0;
  }
  const auto st = w.value()->StateOf(0);
  const double x = st.q[0], v = st.v[0];
  // error in phase space, so first-order methods cannot hide behind a lucky zero of x
  return std::hypot(x - std::cos(T), v + std::sin(T));
}

std::string CheckOrder(PluginRegistry& reg, const FactoryInfo& f, const sdk::Integrator& probe,
                       std::string& info) {
  const int declared = probe.Order();
  // steps chosen so the error stays well above round-off for every order up to 4
  const double T = 2.0;
  const double h0 = declared >= 4 ? 0.1 : declared >= 2 ? 0.02 : 0.002;
  std::string err;
  double e[3];
  for (int k = 0; k < 3; ++k) {
    e[k] = OscillatorError(reg, f, h0 / std::pow(2.0, k), T, err);
    if (!err.empty()) return err;
  }
  const double p = std::log2(e[1] / e[2]);
  info = "declared order " + std::to_string(declared) + ", measured " + Fmt(p) + " (errors " +
         Fmt(e[0]) + ", " + Fmt(e[1]) + ", " + Fmt(e[2]) + ")";
  if (std::fabs(p - declared) > 0.2) return "order of convergence off: " + info;
  return "";
}

std::string CheckEnergy(PluginRegistry& reg, const FactoryInfo& f, std::string& info) {
  core::WorldSettings s;
  s.ground = false;
  s.dt = 0.01;
  s.integrator = f.id;
  auto w = World::Create(s, &reg);
  if (!w.ok()) return w.status().message();
  (void)w.value()->Add(kOscillatorId, "oscillator", {}, {});
  double worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    sdk::Status ok = w.value()->Step(100);
    if (!ok.ok()) return ok.message();
    const auto st = w.value()->StateOf(0);
    const double energy = 0.5 * st.v[0] * st.v[0] + 0.5 * st.q[0] * st.q[0];
    worst = std::max(worst, std::fabs(energy - 0.5) / 0.5);
  }
  info = "max relative energy error over 1e5 steps at dt = 0.01: " + Fmt(worst);
  return worst <= 0.01 ? "" : "symplectic integrator drifts: " + info;
}

// an integrator's measured order (and energy, when symplectic) against what it declares
std::string CheckIntegrator(PluginRegistry& reg, const FactoryInfo& f) {
  // a fresh instance, outside any world, tells the declared order and symplecticity
  auto made = core::DetachedObject::Create(f, {}, "probe");
  if (!made.ok()) return made.status().message();
  const auto* integ = static_cast<const sdk::Integrator*>(made.value()->object());
  std::string info;
  std::string verdict = CheckOrder(reg, f, *integ, info);
  if (verdict.empty() && integ->Symplectic()) {
    std::string energy;
    verdict = CheckEnergy(reg, f, energy);
    info += "; " + energy;
  }
  std::fprintf(stdout, "      %s\n", info.c_str());
  return verdict;
}

// runs `fn` in a child process; the verdict comes back through a pipe
std::string RunIsolated(const std::function<std::string()>& fn, int timeout, bool& crashed) {
  crashed = false;
  int fds[2];
  if (pipe(fds) != 0) return "cannot create a pipe: " + std::string(std::strerror(errno));
  std::fflush(nullptr);
  pid_t pid = fork();
  if (pid < 0) return "cannot fork: " + std::string(std::strerror(errno));
  if (pid == 0) {
    close(fds[0]);
    alarm(static_cast<unsigned>(timeout));
    std::string verdict;
    try {
      verdict = fn();
    } catch (const std::exception& e) {
      verdict = std::string("threw: ") + e.what();
    }
    std::string msg = (verdict.empty() ? "P" : "F") + verdict;
    ssize_t unused = write(fds[1], msg.data(), msg.size());
    (void)unused;
    close(fds[1]);
    std::fflush(nullptr);
    _exit(0);
  }
  close(fds[1]);
  std::string msg;
  char buf[4096];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof(buf))) > 0) msg.append(buf, static_cast<size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) {
    crashed = true;
    int sig = WTERMSIG(status);
    return std::string("crashed with signal ") + std::to_string(sig) + " (" + strsignal(sig) + ")" +
           (sig == SIGALRM ? ": timed out after " + std::to_string(timeout) + " s" : "");
  }
  if (msg.empty()) return "the check process exited without a verdict (status " + std::to_string(WEXITSTATUS(status)) + ")";
  return msg[0] == 'P' ? "" : msg.substr(1);
}

}  // namespace

int Run(const Options& options, std::ostream& out) {
  PluginRegistry reg;
  RegisterReferenceSystems(reg);
  char resolved[4096];
  const std::string path = realpath(options.plugin_path.c_str(), resolved) ? resolved : options.plugin_path;
  // the plugin under test first: with a copy on the search path too, this file is the one checked
  sdk::Status loaded = reg.LoadFile(path);
  if (!loaded.ok()) {
    out << "FAIL load: " << loaded.message() << "\n0 passed, 1 failed\n";
    return 2;
  }
  // the rest of the search path provides what example configurations reference
  reg.LoadSearchPath(PluginRegistry::DefaultSearchPath());
  std::vector<const FactoryInfo*> mine;
  for (const FactoryInfo* f : reg.Factories()) {
    if (f->file == path) mine.push_back(f);
  }
  std::vector<Check> checks;
  checks.push_back({"descriptor", [&] {
                      if (mine.empty()) return std::string("the plugin declares no factories");
                      return std::string();  // prefix, ids and uniqueness checked by the loader
                    }});
  for (const FactoryInfo* fp : mine) {
    const FactoryInfo& f = *fp;
    checks.push_back({"params " + f.id, [&f] { return CheckParams(f); }});
    checks.push_back({"create " + f.id, [&reg, &f] { return CheckCreate(reg, f); }});
    checks.push_back({"bounds " + f.id, [&reg, &f] { return CheckBounds(reg, f); }});
    if (Steppable(f)) {
      checks.push_back({"snapshot " + f.id, [&reg, &f] { return CheckSnapshot(reg, f); }});
      checks.push_back({"determinism " + f.id, [&reg, &f] { return CheckDeterminism(reg, f); }});
      checks.push_back({"finite " + f.id, [&reg, &f] { return CheckFinite(reg, f); }});
      if (f.factory->kind != CHOREO_KIND_INTEGRATOR) {
        checks.push_back({"live " + f.id, [&reg, &f] { return CheckLive(reg, f); }});
      }
    }
    checks.push_back({"lifecycle " + f.id, [&reg, &f] { return CheckLifecycle(reg, f); }});
    if (f.factory->kind == CHOREO_KIND_INTEGRATOR) {
      checks.push_back({"order " + f.id, [&reg, &f] { return CheckIntegrator(reg, f); }});
    }
  }
  int passed = 0, failed = 0;
  for (const Check& c : checks) {
    if (!options.filter.empty() && c.name.find(options.filter) == std::string::npos) continue;
    bool crashed = false;
    out.flush();
    std::string verdict = RunIsolated(c.body, options.timeout_seconds, crashed);
    if (verdict.empty()) {
      ++passed;
      out << "PASS " << c.name << "\n";
    } else {
      ++failed;
      out << "FAIL " << c.name << ": " << verdict << "\n";
    }
    out.flush();
  }
  out << passed << " passed, " << failed << " failed\n";
  return failed == 0 ? 0 : 1;
}

}  // namespace choreo::conformance
