// The world: scene building, validation, state layout, the fixed-step loop, snapshots, recording.
#include "choreo/core/world.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <set>
#include <sstream>

#include "choreo/core/log.h"
#include "choreo/core/param_validation.h"
#include "choreo/sdk/controller.h"
#include "choreo/sdk/environment.h"
#include "choreo/sdk/integrator.h"
#include "choreo/sdk/simulator.h"
#include "geometry_service.h"
#include "mjcf_import.h"
#include "recorder.h"
#include "thread_pool.h"

namespace choreo::core {

namespace {

constexpr char kSnapshotMagic[8] = {'C', 'H', 'S', 'N', 'A', 'P', '0', '1'};
constexpr const char* kGroundId = "choreo.environments.ground";
// a state value beyond this is treated as an explosion, as a NaN would be
constexpr double kExplosionBound = 1e12;

const char* KindName(ChoreoKind kind) {
  switch (kind) {
    case CHOREO_KIND_SIMULATOR: return "simulator";
    case CHOREO_KIND_INTEGRATOR: return "integrator";
    case CHOREO_KIND_CONTROLLER: return "controller";
    case CHOREO_KIND_ENVIRONMENT: return "environment";
    case CHOREO_KIND_MOTION_FILTER: return "motion_filter";
    case CHOREO_KIND_RENDERER: return "renderer";
  }
  return "object";
}

// "a simulator", "an environment"
std::string Article(const std::string& noun) {
  const bool vowel = !noun.empty() && std::string("aeiou").find(noun[0]) != std::string::npos;
  return (vowel ? "an " : "a ") + noun;
}

bool ValidObjectName(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return false;
  }
  return true;
}

// a created plugin object with the factory that must destroy it
struct Owned {
  sdk::Object* object = nullptr;
  const ChoreoFactory* factory = nullptr;
  void Reset() {
    if (object) factory->destroy(object);
    object = nullptr;
  }
};

// every world gets its own generation, so a handle from another world is refused as stale
std::atomic<uint32_t> g_world_generation{0};

// a message part given as text or, on hot paths, as a function that makes it only when needed
template <class T>
std::string Text(const T& part) {
  if constexpr (std::is_invocable_v<const T&>) {
    return part();
  } else {
    return std::string(part);
  }
}

// The one guard around every call into a plugin object, on the stepping thread and on workers:
// any exception, std or not, becomes an error naming the object (`who`), the call and (when
// `step` ≥ 0) the step. `fn` returns a Status or nothing. Nothing is allocated unless it throws.
template <class Who, class Call, class F>
sdk::Status Guarded(const Who& who, const Call& call, F&& fn, int64_t step = -1) noexcept {
  auto at = [step] { return step >= 0 ? " at step " + std::to_string(step) : std::string(); };
  try {
    if constexpr (std::is_void_v<decltype(fn())>) {
      fn();
      return sdk::Status::Ok();
    } else {
      return fn();
    }
  } catch (const std::exception& e) {
    return sdk::Status::Error(Text(who) + ": " + Text(call) + " threw" + at() + ": " + e.what());
  } catch (...) {
    return sdk::Status::Error(Text(who) + ": " + Text(call) + " threw" + at() +
                              " an exception not derived from std::exception");
  }
}

// which phase of a step runs: decides which StateOf reads are allowed (WorldAccess rules)
enum class Phase { kBetweenSteps, kControllers, kSimulators };

}  // namespace

std::string SourceLocation::Prefix() const {
  if (file.empty()) return "";
  return file + ":" + std::to_string(line) + ": ";
}

// ---- per-object bookkeeping ----

class ObjectHost final : public sdk::Host {
 public:
  ObjectHost(World::Impl* world, ShapeStore* geometry, uint32_t index)
      : world_(world), index_(index), geometry_(geometry, index) {}
  void Log(sdk::LogLevel level, std::string_view message) override;
  sdk::GeometryService& Geometry() override;
  uint64_t Seed() const override;
  const std::string& Name() const override;
  sdk::Object* Lookup(const sdk::ObjectRef& ref) override;
  glm::dvec3 Gravity() const override;
  double TimeStep() const override;
  sdk::Status ImportCharacter(std::string_view path, sdk::CharacterModel& out) override {
    return ImportMjcf(path, out);
  }

 private:
  World::Impl* world_;
  uint32_t index_;
  OwnedGeometry geometry_;
};

// The WorldAccess one object sees during a step: it checks each read against the threading rules
// (sdk/object.h WorldAccess), so a race shows up as an error instead of a silent difference.
class ObjectAccess final : public sdk::WorldAccess {
 public:
  ObjectAccess(World::Impl* world, uint32_t self) : world_(world), self_(self) {}
  sdk::ConstStateView StateOf(uint32_t index) const override;

 private:
  World::Impl* world_;
  uint32_t self_;
};

struct Entry {
  // as added
  std::string type_id;
  std::string name;
  std::map<std::string, sdk::Value> raw;
  SourceLocation where;
  std::string integrator_id;
  std::map<std::string, sdk::Value> integrator_raw;
  uint32_t generation = 0;
  // after prepare
  const FactoryInfo* info = nullptr;
  sdk::Params params;
  std::unique_ptr<ObjectHost> host;
  Owned owned;
  Owned integrator;
  sdk::StateLayout layout;
  size_t q_off = 0, v_off = 0, aux_off = 0, cmd_off = 0, ncmd = 0;
  std::vector<sdk::CommandSlot> slots;
  std::vector<size_t> slot_offsets;
  std::vector<std::string> slot_writers;
  sdk::Interface iface;
  std::vector<uint32_t> bound_simulators;  // simulators whose slots this object bound (controllers)
  std::vector<sdk::BoundCommand> bound;    // those slots, in bind order (its CommandView)
  std::vector<uint32_t> declared_reads;    // objects whose index it asked for (IndexOf)
  std::unique_ptr<ObjectAccess> access;

  ChoreoKind kind() const { return info->factory->kind; }
  sdk::Simulator* simulator() const { return static_cast<sdk::Simulator*>(owned.object); }
  sdk::CommandView commands() const { return sdk::CommandView(bound); }
  std::string Describe() const {
    std::string s = "'" + name + "' (" + type_id;
    if (info) s += ", plugin " + info->plugin_version;
    return s + ")";
  }
};

struct World::Impl : public sdk::PrepareContext {
  WorldSettings settings;
  uint32_t generation = ++g_world_generation;
  PluginRegistry* registry = nullptr;
  std::vector<Entry> entries;
  bool prepared = false;
  double time = 0.0;
  int64_t step = 0;
  std::string fault;  // set when a run stopped on bad state; the world refuses to step further
  std::vector<double> q, v, aux, cmd;
  std::unique_ptr<ShapeStore> geometry = MakeGeometryService();
  std::unique_ptr<ThreadPool> pool;
  std::unique_ptr<RecordingWriter> recorder;
  std::vector<double> record_buffer;
  std::vector<std::string> warnings;
  std::vector<uint32_t> simulators, controllers, environments;
  // controllers in waves: a wave's controllers share no target and read no other's state, so they
  // run in parallel; waves run in order (docs/architecture.md "Threads")
  std::vector<std::vector<uint32_t>> controller_waves;
  Phase phase = Phase::kBetweenSteps;  // written by the stepping thread only, between phases
  World::FrameFn frame_fn;
  double frame_interval = 0.0;
  double next_frame_time = 0.0;
  sdk::Status frame_error = sdk::Status::Ok();
  World::View view;
  uint32_t preparing = 0;  // index of the object inside Prepare (for BindCommand)
  std::vector<std::string> step_errors;  // one per simulator, filled by worker threads
  // numerical trouble: one slot per object for the step in flight (each written by its
  // simulator's worker only), merged after the simulator phase into the run totals
  std::vector<sdk::StepReport> step_reports;
  std::vector<SimulatorReport> run_reports;
  std::mutex log_mutex;

  // ---- views ----
  sdk::StateView View(const Entry& e) {
    return {std::span<double>(q.data() + e.q_off, e.layout.nq),
            std::span<double>(v.data() + e.v_off, e.layout.nv),
            std::span<double>(aux.data() + e.aux_off, e.layout.naux)};
  }
  sdk::ConstStateView ConstView(const Entry& e) const {
    return {std::span<const double>(q.data() + e.q_off, e.layout.nq),
            std::span<const double>(v.data() + e.v_off, e.layout.nv),
            std::span<const double>(aux.data() + e.aux_off, e.layout.naux)};
  }
  std::span<double> Commands(const Entry& e) {
    return std::span<double>(cmd.data() + e.cmd_off, e.ncmd);
  }

  sdk::ConstStateView StateOf(uint32_t index) const {
    CHOREO_ASSERT(index < entries.size(), "StateOf: index out of range");
    return ConstView(entries[index]);
  }
  std::span<const double> CommandsOf(uint32_t index) const {
    CHOREO_ASSERT(index < entries.size(), "CommandsOf: index out of range");
    const Entry& e = entries[index];
    return std::span<const double>(cmd.data() + e.cmd_off, e.ncmd);
  }

  // ---- sdk::PrepareContext ----
  sdk::Result<uint32_t> IndexOf(const sdk::ObjectRef& ref) override {
    auto i = ResolveRef(ref);
    if (i.ok()) entries[preparing].declared_reads.push_back(i.value());
    return i;
  }
  sdk::Result<sdk::Simulator*> SimulatorOf(const sdk::ObjectRef& ref) override {
    auto i = ResolveRef(ref);
    if (!i.ok()) return i.status();
    const Entry& e = entries[i.value()];
    if (!e.info || e.kind() != CHOREO_KIND_SIMULATOR) {
      return sdk::Status::Error("object " + e.Describe() + " is " +
                                Article(e.info ? KindName(e.kind()) : "object") + ", not a simulator");
    }
    return e.simulator();
  }
  sdk::Result<sdk::CommandBinding> BindCommand(const sdk::ObjectRef& target,
                                               std::string_view slot) override {
    if (entries[preparing].kind() != CHOREO_KIND_CONTROLLER) {
      return sdk::Status::Error(std::string("BindCommand: only controllers bind command slots; ") +
                                "this object is " + Article(KindName(entries[preparing].kind())));
    }
    auto sim = SimulatorOf(target);
    if (!sim.ok()) return sim.status();
    uint32_t index = ResolveRef(target).value();
    Entry& e = entries[index];
    std::string names;
    for (size_t s = 0; s < e.slots.size(); ++s) {
      names += (s ? ", " : "") + e.slots[s].name;
      if (e.slots[s].name != slot) continue;
      const std::string& writer = entries[preparing].name;
      if (!e.slots[s].additive && !e.slot_writers[s].empty() && e.slot_writers[s] != writer) {
        return sdk::Status::Error("command slot '" + std::string(slot) + "' of " + e.Describe() +
                                  " is already written by '" + e.slot_writers[s] +
                                  "' and is not additive; give each controller its own target");
      }
      e.slot_writers[s] = writer;
      Entry& binder = entries[preparing];
      binder.bound_simulators.push_back(index);
      // the command array is laid out before Prepare and never moves afterwards
      binder.bound.push_back({std::span<double>(cmd.data() + e.cmd_off + e.slot_offsets[s],
                                                static_cast<size_t>(e.slots[s].size)),
                              e.slots[s].name, e.name});
      return sdk::CommandBinding{static_cast<uint32_t>(binder.bound.size() - 1), e.slots[s].size};
    }
    return sdk::Status::Error("simulator " + e.Describe() + " has no command slot '" +
                              std::string(slot) + "'; its slots: " +
                              (names.empty() ? "(none)" : names));
  }

  sdk::Result<uint32_t> ResolveRef(const sdk::ObjectRef& ref) const {
    if (ref.index != sdk::ObjectRef::kUnresolved) {
      if (ref.index < entries.size() && entries[ref.index].generation == ref.generation) {
        return ref.index;
      }
      return sdk::Status::Error(
          "stale object handle " + std::to_string(ref.index) + "/" +
          std::to_string(ref.generation) + (ref.name.empty() ? "" : " ('" + ref.name + "')") +
          ": it belongs to another world (this world's handles have generation " +
          std::to_string(generation) + "); look the object up in this world by name");
    }
    for (uint32_t i = 0; i < entries.size(); ++i) {
      if (entries[i].name == ref.name) return i;
    }
    std::vector<std::string> names;
    for (const Entry& e : entries) names.push_back(e.name);
    std::string msg = "no object named '" + ref.name + "' in the scene";
    std::string nearest = NearestName(ref.name, names);
    if (!nearest.empty()) msg += "; did you mean '" + nearest + "'?";
    return sdk::Status::Error(msg);
  }

  void Warn(const std::string& text) {
    std::lock_guard<std::mutex> lock(log_mutex);
    warnings.push_back(text);
    Log(sdk::LogLevel::kWarning, text);
  }

  void DestroyAll() {
    // reverse scene order: controllers that reference simulators go first
    for (size_t i = entries.size(); i-- > 0;) {
      entries[i].integrator.Reset();
      entries[i].owned.Reset();
      entries[i].host.reset();
    }
  }

  sdk::Status Validate(std::vector<std::string>& report);
  sdk::Status CreateObjects();
  void Layout();
  sdk::Status StepOnce();
  // the error recorded for object `i` during the step; every recorded error is cleared, so a
  // world restored after the fault steps cleanly
  sdk::Status TakeStepError(uint32_t i) {
    sdk::Status error = sdk::Status::Error(step_errors[i]);
    for (std::string& e : step_errors) e.clear();
    return error;
  }
  void MaybeFrame(World& self);
  void PlanControllerWaves();
  // the read rules of WorldAccess: false (and the reader's step error set) for a broken one
  bool CheckRead(uint32_t reader, uint32_t index);
  // what a read against the rules sees: zeros of the right sizes, never the live state that
  // another thread may be writing (sized at Prepare)
  std::vector<double> zeros;
  void MergeStepReports();
  sdk::Status CheckFinite(const Entry& e);
  sdk::Status SampleRecording();
  void CollectRecordedFields(std::vector<RecordedField>& out);
};

// ---- ObjectHost ----

void ObjectHost::Log(sdk::LogLevel level, std::string_view message) {
  std::string line = "'" + world_->entries[index_].name + "': " + std::string(message);
  if (level >= sdk::LogLevel::kWarning) {
    world_->Warn(line);
  } else {
    core::Log(level, line);
  }
}
sdk::GeometryService& ObjectHost::Geometry() { return geometry_; }
uint64_t ObjectHost::Seed() const {
  const std::string& name = world_->entries[index_].name;
  return Fnv1a(name.data(), name.size(), world_->settings.seed ^ 0xcbf29ce484222325ull);
}
const std::string& ObjectHost::Name() const { return world_->entries[index_].name; }
sdk::Object* ObjectHost::Lookup(const sdk::ObjectRef& ref) {
  auto i = world_->ResolveRef(ref);
  return i.ok() ? world_->entries[i.value()].owned.object : nullptr;
}
glm::dvec3 ObjectHost::Gravity() const { return world_->settings.gravity; }

// ---- ObjectAccess ----

sdk::ConstStateView ObjectAccess::StateOf(uint32_t index) const {
  if (world_->CheckRead(self_, index)) return world_->StateOf(index);
  const sdk::StateLayout& l = world_->entries[index].layout;
  const double* z = world_->zeros.data();
  return {std::span<const double>(z, l.nq), std::span<const double>(z, l.nv),
          std::span<const double>(z, l.naux)};
}

bool World::Impl::CheckRead(uint32_t reader, uint32_t index) {
  CHOREO_ASSERT(index < entries.size(), "StateOf: index out of range");
  if (index == reader || phase == Phase::kBetweenSteps) return true;
  const Entry& r = entries[reader];
  const Entry& t = entries[index];
  const ChoreoKind kind = t.kind();
  std::string rule;
  if (phase == Phase::kControllers && kind == CHOREO_KIND_CONTROLLER &&
      std::find(r.declared_reads.begin(), r.declared_reads.end(), index) ==
          r.declared_reads.end()) {
    rule = "controllers may read another controller's state only after declaring it with "
           "PrepareContext::IndexOf in Prepare, which orders the two";
  } else if (phase == Phase::kSimulators && kind == CHOREO_KIND_SIMULATOR) {
    rule = "simulators advance in parallel, so one may not read another's state during a step";
  }
  if (rule.empty()) return true;
  if (!step_errors[reader].empty()) return false;
  // only the reader's own thread writes its slot
  step_errors[reader] = std::string(KindName(r.kind())) + " " + r.Describe() +
                        " read the state of " + KindName(kind) + " " + t.Describe() +
                        " at step " + std::to_string(step) + ": " + rule +
                        " (docs/architecture.md, Threads); the run stopped";
  return false;
}

void World::Impl::PlanControllerWaves() {
  // a controller conflicts with an earlier one when they bind slots of the same simulator or
  // either declared a read of the other; it goes one wave after the last it conflicts with, so
  // the waves give the result of running every controller in scene order
  controller_waves.clear();
  std::vector<size_t> wave_of(entries.size(), 0);
  auto conflict = [&](const Entry& a, uint32_t ai, const Entry& b, uint32_t bi) {
    for (uint32_t s : a.bound_simulators) {
      if (std::find(b.bound_simulators.begin(), b.bound_simulators.end(), s) !=
          b.bound_simulators.end()) {
        return true;
      }
    }
    auto reads = [](const Entry& x, uint32_t i) {
      return std::find(x.declared_reads.begin(), x.declared_reads.end(), i) != x.declared_reads.end();
    };
    return reads(a, bi) || reads(b, ai);
  };
  for (size_t k = 0; k < controllers.size(); ++k) {
    const uint32_t c = controllers[k];
    size_t wave = 0;
    for (size_t j = 0; j < k; ++j) {
      const uint32_t p = controllers[j];
      if (conflict(entries[c], c, entries[p], p)) wave = std::max(wave, wave_of[p] + 1);
    }
    wave_of[c] = wave;
    if (controller_waves.size() <= wave) controller_waves.resize(wave + 1);
    controller_waves[wave].push_back(c);
  }
}
double ObjectHost::TimeStep() const { return world_->settings.dt; }

// ---- validation and creation ----

sdk::Status World::Impl::Validate(std::vector<std::string>& report) {
  std::set<std::string> names;
  size_t count = 0;
  for (Entry& e : entries) {
    std::vector<std::string> problems;
    if (!ValidObjectName(e.name)) {
      problems.push_back("object name '" + e.name +
                         "' is not allowed: use letters, digits, '_', '-' and '.'");
    }
    if (!names.insert(e.name).second) {
      problems.push_back("object name '" + e.name + "' is used twice; names must be unique");
    }
    auto found = registry->Find(e.type_id);
    if (!found.ok()) {
      problems.push_back(found.status().message());
    } else {
      e.info = found.value();
      const ChoreoFactory& f = *e.info->factory;
      if (f.kind == CHOREO_KIND_INTEGRATOR || f.kind == CHOREO_KIND_RENDERER ||
          f.kind == CHOREO_KIND_MOTION_FILTER) {
        problems.push_back("'" + e.type_id + "' is a " + KindName(f.kind) +
                           ", which is not added to a world as an object" +
                           (f.kind == CHOREO_KIND_INTEGRATOR ? "; use world.use_integrator() or "
                                                               "add(..., integrator=...)"
                                                             : ""));
      }
      e.params = ValidateParams(f.params, f.param_count, e.raw, problems);
      // object references must name objects of the scene, of the expected kind
      for (uint32_t p = 0; p < f.param_count; ++p) {
        const ChoreoParamSpec& spec = f.params[p];
        if (spec.type != CHOREO_PARAM_OBJECT || !e.params.Has(spec.name)) continue;
        sdk::ObjectRef ref = e.params.Object(spec.name);
        if (ref.name.empty() && ref.index == sdk::ObjectRef::kUnresolved) continue;  // optional
        auto idx = ResolveRef(ref);
        if (!idx.ok()) {
          problems.push_back("parameter '" + std::string(spec.name) + "': " + idx.status().message());
          continue;
        }
        ref.index = idx.value();
        ref.generation = entries[idx.value()].generation;
        ref.name = entries[idx.value()].name;
        e.params.Set(spec.name, ref);
        const Entry& target = entries[idx.value()];
        auto tf = registry->Find(target.type_id);
        if (spec.choices && *spec.choices && tf.ok() &&
            std::string(KindName(tf.value()->factory->kind)) != spec.choices) {
          problems.push_back("parameter '" + std::string(spec.name) + "' = '" + target.name +
                             "' refers to " + Article(KindName(tf.value()->factory->kind)) +
                             ", expected " + Article(spec.choices));
        }
      }
      if (f.kind == CHOREO_KIND_SIMULATOR) {
        // the integrator of this simulator, validated like any object
        const std::string id = e.integrator_id.empty() ? settings.integrator : e.integrator_id;
        auto integ = registry->Find(id);
        if (!integ.ok()) {
          problems.push_back("integrator: " + integ.status().message());
        } else if (integ.value()->factory->kind != CHOREO_KIND_INTEGRATOR) {
          problems.push_back("integrator '" + id + "' is a " +
                             KindName(integ.value()->factory->kind) + ", not an integrator");
        } else {
          const auto& raw = e.integrator_id.empty() ? settings.integrator_params : e.integrator_raw;
          std::vector<std::string> ip;
          (void)ValidateParams(integ.value()->factory->params, integ.value()->factory->param_count,
                               raw, ip);
          for (const std::string& m : ip) problems.push_back("integrator '" + id + "': " + m);
        }
      }
    }
    count += problems.size();
    if (!problems.empty()) {
      std::string block = e.where.Prefix() + "object " + e.Describe() + ":";
      for (const std::string& p : problems) {
        std::string indented = p;
        for (size_t at = 0; (at = indented.find('\n', at)) != std::string::npos; at += 3) {
          indented.insert(at + 1, "  ");
        }
        block += "\n  " + indented;
      }
      report.push_back(block);
    }
  }
  if (report.empty()) return sdk::Status::Ok();
  std::string msg;
  for (const std::string& r : report) msg += r + "\n";
  msg += std::to_string(count) + (count == 1 ? " problem" : " problems") +
         " in the scene; no object was created";
  return sdk::Status::Error(msg);
}

sdk::Status World::Impl::CreateObjects() {
  for (uint32_t i = 0; i < entries.size(); ++i) {
    Entry& e = entries[i];
    e.host = std::make_unique<ObjectHost>(this, geometry.get(), i);
    ChoreoCreateArgs args{sizeof(ChoreoCreateArgs), &e.params, static_cast<sdk::Host*>(e.host.get()),
                          e.name.c_str()};
    ChoreoStatus status{};
    void* made = nullptr;
    sdk::Status called = Guarded("object " + e.Describe(), "create",
                                 [&] { made = e.info->factory->create(&args, &status); });
    if (!called.ok()) return sdk::Status::Error(e.where.Prefix() + called.message());
    if (!made || status.code != 0) {
      if (made) e.info->factory->destroy(made);
      return sdk::Status::Error(e.where.Prefix() + "object " + e.Describe() +
                                ": create failed: " + status.message);
    }
    e.owned = {static_cast<sdk::Object*>(made), e.info->factory};
    if (e.kind() == CHOREO_KIND_SIMULATOR && !e.simulator()->SelfIntegrating()) {
      const std::string id = e.integrator_id.empty() ? settings.integrator : e.integrator_id;
      const FactoryInfo* integ = registry->Find(id).value();
      const auto& raw = e.integrator_id.empty() ? settings.integrator_params : e.integrator_raw;
      std::vector<std::string> unused;
      sdk::Params ip = ValidateParams(integ->factory->params, integ->factory->param_count, raw, unused);
      ChoreoCreateArgs iargs{sizeof(ChoreoCreateArgs), &ip, static_cast<sdk::Host*>(e.host.get()),
                             e.name.c_str()};
      void* im = nullptr;
      called = Guarded("integrator '" + id + "' for " + e.Describe(), "create",
                       [&] { im = integ->factory->create(&iargs, &status); });
      if (!called.ok()) return sdk::Status::Error(e.where.Prefix() + called.message());
      if (!im || status.code != 0) {
        return sdk::Status::Error(e.where.Prefix() + "integrator '" + id + "' for " +
                                  e.Describe() + ": create failed: " + status.message);
      }
      e.integrator = {static_cast<sdk::Object*>(im), integ->factory};
    }
  }
  return sdk::Status::Ok();
}

void World::Impl::Layout() {
  size_t nq = 0, nv = 0, na = 0, nc = 0;
  simulators.clear();
  controllers.clear();
  environments.clear();
  for (uint32_t i = 0; i < entries.size(); ++i) {
    Entry& e = entries[i];
    e.layout = e.owned.object->Layout();
    if (e.kind() != CHOREO_KIND_SIMULATOR) {
      e.layout.nq = 0;
      e.layout.nv = 0;
    }
    e.q_off = nq;
    e.v_off = nv;
    e.aux_off = na;
    nq += e.layout.nq;
    nv += e.layout.nv;
    na += e.layout.naux;
    e.cmd_off = nc;
    e.ncmd = 0;
    e.slots.clear();
    e.slot_offsets.clear();
    if (e.kind() == CHOREO_KIND_SIMULATOR) {
      e.slots = e.simulator()->CommandSlots();
      for (const sdk::CommandSlot& s : e.slots) {
        e.slot_offsets.push_back(e.ncmd);
        e.ncmd += static_cast<size_t>(s.size);
      }
      e.slot_writers.assign(e.slots.size(), "");
      nc += e.ncmd;
      simulators.push_back(i);
    } else if (e.kind() == CHOREO_KIND_CONTROLLER) {
      controllers.push_back(i);
    } else if (e.kind() == CHOREO_KIND_ENVIRONMENT) {
      environments.push_back(i);
    }
  }
  q.assign(nq, 0.0);
  v.assign(nv, 0.0);
  aux.assign(na, 0.0);
  cmd.assign(nc, 0.0);
  for (Entry& e : entries) {
    e.owned.object->InitState(View(e));
    for (size_t s = 0; s < e.slots.size(); ++s) {
      std::fill_n(cmd.begin() + static_cast<long>(e.cmd_off + e.slot_offsets[s]), e.slots[s].size,
                  e.slots[s].initial);
    }
  }
}

// ---- World ----

World::World() : impl_(std::make_unique<Impl>()) {}

World::~World() {
  impl_->recorder.reset();
  impl_->DestroyAll();
}

sdk::Result<std::unique_ptr<World>> World::Create(WorldSettings settings,
                                                  PluginRegistry* registry) {
  const std::string where = settings.where.Prefix() + "World: ";
  if (!(settings.dt > 0.0) || !std::isfinite(settings.dt) || settings.dt > 10.0) {
    return sdk::Status::Error(where + "dt = " + sdk::FormatValue(settings.dt) +
                              " s is not allowed: the time step must be in (0, 10] s");
  }
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(settings.gravity[k])) {
      return sdk::Status::Error(where + "gravity = " + sdk::FormatValue(settings.gravity) +
                                " must be finite");
    }
  }
  if (settings.threads < 1 || settings.threads > 256) {
    return sdk::Status::Error(where + "threads = " + std::to_string(settings.threads) +
                              " is out of range [1, 256]");
  }
  std::unique_ptr<World> w(new World());
  w->impl_->settings = std::move(settings);
  w->impl_->registry = registry ? registry : &PluginRegistry::Global();
  w->impl_->pool = std::make_unique<ThreadPool>(w->impl_->settings.threads);
  if (w->impl_->settings.ground) {
    // the default ground comes first, so it exists for every object's create
    auto ground = w->Add(kGroundId, "ground", {}, w->impl_->settings.where);
    if (!ground.ok()) return ground.status();
  }
  return w;
}

sdk::Result<ObjectHandle> World::Add(const std::string& type_id, const std::string& name,
                                     std::map<std::string, sdk::Value> params,
                                     SourceLocation where, const std::string& integrator,
                                     std::map<std::string, sdk::Value> integrator_params) {
  if (impl_->prepared) {
    return sdk::Status::Error(where.Prefix() + "cannot add '" + type_id +
                              "': the world has started; add every object before the first step");
  }
  Entry e;
  e.type_id = type_id;
  e.raw = std::move(params);
  e.where = std::move(where);
  e.integrator_id = integrator;
  e.integrator_raw = std::move(integrator_params);
  e.generation = impl_->generation;
  if (name.empty()) {
    // "choreo.particles.spring_chain" → "spring_chain", then "spring_chain_2", ...
    std::string base = type_id.substr(type_id.rfind('.') + 1);
    std::string candidate = base;
    for (int n = 2;; ++n) {
      bool taken = false;
      for (const Entry& other : impl_->entries) taken = taken || other.name == candidate;
      if (!taken) break;
      candidate = base + "_" + std::to_string(n);
    }
    e.name = candidate;
  } else {
    e.name = name;
  }
  impl_->entries.push_back(std::move(e));
  return ObjectHandle{static_cast<uint32_t>(impl_->entries.size() - 1), impl_->generation};
}

sdk::Status World::UseIntegrator(const std::string& type_id,
                                 std::map<std::string, sdk::Value> params, SourceLocation where) {
  if (impl_->prepared) {
    return sdk::Status::Error(where.Prefix() + "cannot change the integrator after the world started");
  }
  impl_->settings.integrator = type_id;
  impl_->settings.integrator_params = std::move(params);
  return sdk::Status::Ok();
}

bool World::prepared() const { return impl_->prepared; }

sdk::Status World::Prepare() {
  Impl& w = *impl_;
  if (w.prepared) return sdk::Status::Ok();
  std::vector<std::string> report;
  sdk::Status ok = w.Validate(report);
  if (!ok.ok()) {
    if (w.settings.ground && !w.registry->Find(kGroundId).ok()) {
      return sdk::Status::Error(ok.message() +
                                "\nhint: the default ground plugin was not found; load it or "
                                "create the world with ground=None");
    }
    return ok;
  }
  ok = w.CreateObjects();
  if (ok.ok()) {
    ok = Guarded("the scene", "Layout/InitState", [&] {
      w.Layout();
      return sdk::Status::Ok();
    });
  }
  if (ok.ok()) {
    for (uint32_t i = 0; i < w.entries.size() && ok.ok(); ++i) {
      Entry& e = w.entries[i];
      w.preparing = i;
      sdk::Status s = sdk::Status::Ok();
      sdk::Status called =
          Guarded("object " + e.Describe(), "Prepare", [&] { s = e.owned.object->Prepare(w); });
      if (!called.ok()) {
        ok = sdk::Status::Error(e.where.Prefix() + called.message());
      } else if (!s.ok()) {
        ok = sdk::Status::Error(e.where.Prefix() + "object " + e.Describe() + ": " + s.message());
      }
    }
  }
  if (ok.ok()) {
    // the common interface first, then what the object adds
    for (Entry& e : w.entries) {
      e.iface = {};
      if (e.kind() == CHOREO_KIND_SIMULATOR) {
        sdk::Simulator* sim = e.simulator();
        e.iface.probes.push_back({"q", "Generalized coordinates (nq).",
                                  [](sdk::ConstStateView s, sdk::ProbeValue& out) {
                                    out.data.assign(s.q.begin(), s.q.end());
                                    out.shape = {static_cast<int64_t>(s.q.size())};
                                  },
                                  true});
        e.iface.probes.push_back({"qdot", "Generalized velocities (nv).",
                                  [](sdk::ConstStateView s, sdk::ProbeValue& out) {
                                    out.data.assign(s.v.begin(), s.v.end());
                                    out.shape = {static_cast<int64_t>(s.v.size())};
                                  },
                                  true});
        e.iface.probes.push_back({"positions", "The points the body consists of (N×3, m).",
                                  [sim](sdk::ConstStateView s, sdk::ProbeValue& out) {
                                    std::vector<glm::dvec3> pts;
                                    sim->Positions(s, pts);
                                    out.data.resize(pts.size() * 3);
                                    for (size_t k = 0; k < pts.size(); ++k) {
                                      for (int c = 0; c < 3; ++c) out.data[3 * k + c] = pts[k][c];
                                    }
                                    out.shape = {static_cast<int64_t>(pts.size()), 3};
                                  },
                                  true});
        e.iface.probes.push_back({"center_of_mass", "Mass-weighted mean position (3, m).",
                                  [sim](sdk::ConstStateView s, sdk::ProbeValue& out) {
                                    glm::dvec3 c = sim->CenterOfMass(s);
                                    out.data = {c.x, c.y, c.z};
                                    out.shape = {3};
                                  },
                                  true});
        e.iface.actions.push_back({"set_q", "Sets all nq coordinates.",
                                   [](sdk::StateView s, std::span<const double> a) {
                                     if (a.size() != s.q.size()) {
                                       return sdk::Status::Error(
                                           "set_q expects " + std::to_string(s.q.size()) +
                                           " values, got " + std::to_string(a.size()));
                                     }
                                     std::copy(a.begin(), a.end(), s.q.begin());
                                     return sdk::Status::Ok();
                                   }});
        e.iface.actions.push_back({"set_qdot", "Sets all nv velocities.",
                                   [](sdk::StateView s, std::span<const double> a) {
                                     if (a.size() != s.v.size()) {
                                       return sdk::Status::Error(
                                           "set_qdot expects " + std::to_string(s.v.size()) +
                                           " values, got " + std::to_string(a.size()));
                                     }
                                     std::copy(a.begin(), a.end(), s.v.begin());
                                     return sdk::Status::Ok();
                                   }});
      }
      ok = Guarded("object " + e.Describe(), "DescribeInterface", [&] {
        e.owned.object->DescribeInterface(e.iface);
        return sdk::Status::Ok();
      });
      if (!ok.ok()) break;
    }
  }
  if (!ok.ok()) {
    w.DestroyAll();
    return ok;
  }
  w.step_errors.assign(w.entries.size(), "");
  w.step_reports.assign(w.entries.size(), {});
  w.run_reports.assign(w.entries.size(), {});
  size_t largest = 0;
  for (uint32_t i = 0; i < w.entries.size(); ++i) {
    w.entries[i].access = std::make_unique<ObjectAccess>(&w, i);
    const sdk::StateLayout& l = w.entries[i].layout;
    largest = std::max<size_t>(largest, std::max({l.nq, l.nv, l.naux}));
  }
  w.zeros.assign(largest, 0.0);
  w.PlanControllerWaves();
  w.prepared = true;
  return sdk::Status::Ok();
}

namespace {

// true when every |x| ≤ kExplosionBound (NaN fails). Branch-free over the high 32 bits of |x|, so
// the compiler vectorises it: positive doubles order like their bit patterns, and NaN and Inf sit
// above every finite bound.
bool AllWithinBound(std::span<const double> values) {
  uint64_t bound_bits;
  std::memcpy(&bound_bits, &kExplosionBound, 8);
  const uint32_t bound_hi = static_cast<uint32_t>(bound_bits >> 32);
  uint32_t bad = 0;
  for (double x : values) {
    uint64_t bits;
    std::memcpy(&bits, &x, 8);
    const uint32_t hi = static_cast<uint32_t>(bits >> 32) & 0x7fffffffu;
    bad |= hi > bound_hi;
  }
  return bad == 0;
}

}  // namespace

sdk::Status World::Impl::CheckFinite(const Entry& e) {
  auto scan = [&](std::span<const double> values, const char* what) -> sdk::Status {
    if (AllWithinBound(values)) return sdk::Status::Ok();
    // the slow path names the first bad value
    for (size_t k = 0; k < values.size(); ++k) {
      if (!std::isfinite(values[k]) || std::fabs(values[k]) > kExplosionBound) {
        std::ostringstream m;
        m.precision(17);
        m << "simulator " << e.Describe() << " produced " << (std::isfinite(values[k]) ? "an exploding" : "a non-finite")
          << " value at step " << step << " (t = " << time << " s): " << what << "[" << k
          << "] = " << values[k] << "; the run stopped and everything recorded up to step "
          << step << " is kept\nhint: reduce dt (now " << settings.dt
          << " s) or check the simulator's parameters";
        return sdk::Status::Error(m.str());
      }
    }
    return sdk::Status::Ok();
  };
  sdk::ConstStateView s = ConstView(e);
  sdk::Status ok = scan(s.q, "q");
  if (ok.ok()) ok = scan(s.v, "qdot");
  if (ok.ok()) ok = scan(s.aux, "aux");
  return ok;
}

sdk::Status World::Impl::StepOnce() {
  sdk::StepContext base;
  base.time = time;
  base.dt = settings.dt;
  base.step = step;
  base.gravity = settings.gravity;
  // 1. environments apply pending edits, in scene order, on this thread
  phase = Phase::kBetweenSteps;
  for (uint32_t i : environments) {
    Entry& e = entries[i];
    sdk::StepContext ctx = base;
    ctx.host = e.host.get();
    ctx.world = e.access.get();
    sdk::Status ok = Guarded([&] { return "environment " + e.Describe(); }, "ApplyEdits", [&] {
      static_cast<sdk::Environment*>(e.owned.object)->ApplyEdits(ctx, View(e));
    }, step);
    if (!ok.ok()) return ok;
  }
  // 2. controllers compute commands; additive slots with a writer start from zero each step (an
  // unbound one keeps its initial value, so it need not be rewritten)
  for (uint32_t i : simulators) {
    Entry& e = entries[i];
    for (size_t s = 0; s < e.slots.size(); ++s) {
      if (e.slots[s].additive && !e.slot_writers[s].empty()) {
        std::fill_n(cmd.begin() + static_cast<long>(e.cmd_off + e.slot_offsets[s]), e.slots[s].size, 0.0);
      }
    }
  }
  // wave by wave; inside a wave no two controllers share a target or read each other, so they
  // run in parallel and the result is that of scene order
  phase = Phase::kControllers;
  for (const std::vector<uint32_t>& wave : controller_waves) {
    pool->ParallelFor(wave.size(), [&](size_t k) {
      Entry& e = entries[wave[k]];
      sdk::StepContext ctx = base;
      ctx.host = e.host.get();
      ctx.world = e.access.get();
      sdk::Status ok = Guarded([&] { return "controller " + e.Describe(); }, "Compute", [&] {
        static_cast<sdk::Controller*>(e.owned.object)->Compute(ctx, View(e), e.commands());
      }, step);
      if (!ok.ok()) step_errors[wave[k]] = ok.message();
    });
  }
  phase = Phase::kBetweenSteps;
  for (uint32_t i : controllers) {
    if (!step_errors[i].empty()) return TakeStepError(i);
  }
  // 3. simulators advance, independently, then project
  phase = Phase::kSimulators;
  pool->ParallelFor(simulators.size(), [&](size_t k) {
    Entry& e = entries[simulators[k]];
    sdk::StepContext ctx = base;
    ctx.host = e.host.get();
    ctx.world = e.access.get();
    step_reports[simulators[k]] = {};
    ctx.report = &step_reports[simulators[k]];
    sdk::Simulator* sim = e.simulator();
    std::string integrator_error;
    sdk::Status ok = Guarded([&] { return "simulator " + e.Describe(); }, "its step", [&] {
      sdk::StateView state = View(e);
      std::span<const double> commands = Commands(e);
      if (sim->SelfIntegrating()) {
        sim->Step(ctx, state, commands);
        return;
      }
      // the state before the step, for Project, copied only for simulators that read it
      thread_local std::vector<double> before;
      const bool keep_before = sim->NeedsStateBeforeStep();
      if (keep_before) {
        before.assign(state.q.begin(), state.q.end());
        before.insert(before.end(), state.v.begin(), state.v.end());
      }
      sdk::Status advanced = static_cast<sdk::Integrator*>(e.integrator.object)
                                 ->Advance(ctx, *sim, state, commands, settings.dt);
      if (!advanced.ok()) {
        integrator_error = advanced.message();
        return;
      }
      sdk::ConstStateView prior;
      if (keep_before) {
        prior = sdk::ConstStateView(std::span<const double>(before.data(), state.q.size()),
                                    std::span<const double>(before.data() + state.q.size(), state.v.size()),
                                    state.aux);
      }
      sim->Project(ctx, prior, state);
    }, step);
    if (!ok.ok()) {
      step_errors[simulators[k]] = ok.message();
      return;
    }
    if (!integrator_error.empty()) {
      step_errors[simulators[k]] = "simulator " + e.Describe() + ": integrator: " + integrator_error;
      return;
    }
    // a read of another simulator recorded by CheckRead
    if (!step_errors[simulators[k]].empty()) return;
    // 4. the guard, on the same thread while the state is in cache: a non-finite or exploding
    // value stops the run
    sdk::Status finite = CheckFinite(e);
    if (!finite.ok()) step_errors[simulators[k]] = finite.message();
  });
  MergeStepReports();
  phase = Phase::kBetweenSteps;
  // the first simulator in scene order with a problem is the one reported, whatever the threads
  for (uint32_t i : simulators) {
    if (!step_errors[i].empty()) return TakeStepError(i);
  }
  // time is a multiple of dt, never a running sum, so it does not drift over long runs
  ++step;
  time = static_cast<double>(step) * settings.dt;
  // 5. the recorder samples at its rate
  if (recorder && step % recorder->every() == 0) return SampleRecording();
  return sdk::Status::Ok();
}

void World::Impl::MergeStepReports() {
  for (uint32_t i : simulators) {
    const sdk::StepReport& r = step_reports[i];
    SimulatorReport& run = run_reports[i];
    ++run.steps;
    run.flags |= r.flags;
    run.newton_iterations += r.newton_iterations;
    run.max_residual = std::max(run.max_residual, r.max_residual);
    if (r.tolerance > 0.0) run.tolerance = r.tolerance;
    if (r.max_iterations > 0) run.max_iterations = r.max_iterations;
    run.last = r;
    if (!(r.flags & sdk::StepReport::kNotConverged)) continue;
    if (++run.not_converged_steps > 1) continue;
    // the first time per simulator: one line with what happened and what to change
    run.first_not_converged_step = step;
    run.first_not_converged_time = time;
    const Entry& e = entries[i];
    const std::string integ = e.integrator_id.empty() ? settings.integrator : e.integrator_id;
    char residual[32];
    std::snprintf(residual, sizeof(residual), "%.3g", r.max_residual);
    Warn("simulator " + e.Describe() + ": integrator " + integ + " did not converge at step " +
         std::to_string(step) + " (t = " + sdk::FormatValue(time) + " s): residual " + residual +
         " after " + std::to_string(r.newton_iterations) + " Newton iteration" +
         (r.newton_iterations == 1 ? "" : "s") + ", tolerance " + sdk::FormatValue(r.tolerance) +
         "; the step kept the last iterate\nhint: raise newton_iterations (now " +
         std::to_string(r.max_iterations) + "), loosen tolerance or lower dt (now " +
         sdk::FormatValue(settings.dt) + " s); this is logged once per simulator, "
         "step_report() counts every step");
  }
}

void World::Impl::CollectRecordedFields(std::vector<RecordedField>& out) {
  for (Entry& e : entries) {
    for (const sdk::Probe& p : e.iface.probes) {
      if (!p.recorded) continue;
      sdk::ProbeValue value;
      p.read(ConstView(e), value);
      out.push_back({e.name, p.name, value.shape});
    }
  }
}

sdk::Status World::Impl::SampleRecording() {
  record_buffer.clear();
  sdk::ProbeValue value;
  for (Entry& e : entries) {
    for (const sdk::Probe& p : e.iface.probes) {
      if (!p.recorded) continue;
      sdk::Status ok = Guarded([&] { return "object " + e.Describe(); },
                               [&] { return "probe '" + p.name + "'"; },
                               [&] { p.read(ConstView(e), value); }, step);
      if (!ok.ok()) return ok;
      record_buffer.insert(record_buffer.end(), value.data.begin(), value.data.end());
    }
  }
  return recorder->Append(time, record_buffer);
}

void World::Impl::MaybeFrame(World& self) {
  if (!frame_fn || time + 0.5 * settings.dt < next_frame_time) return;
  next_frame_time += frame_interval;
  // frames are a view of the world: a failing one is dropped, the simulation goes on
  sdk::Status ok = Guarded("the frame callback", "a frame", [&] { return frame_fn(self); }, step);
  if (!ok.ok()) {
    frame_error = ok;
    frame_fn = nullptr;
    Warn("frames stopped at t = " + sdk::FormatValue(time) + " s: " + ok.message() +
         "; the simulation and its recording go on");
  }
}

sdk::Status World::Step(int64_t n) {
  sdk::Status ok = Prepare();
  if (!ok.ok()) return ok;
  if (!impl_->fault.empty()) return sdk::Status::Error(impl_->fault);
  impl_->MaybeFrame(*this);
  for (int64_t k = 0; k < n; ++k) {
    ok = impl_->StepOnce();
    if (!ok.ok()) {
      impl_->fault = ok.message();
      return ok;
    }
    impl_->MaybeFrame(*this);
  }
  return sdk::Status::Ok();
}

void World::SetFrameCallback(double interval, FrameFn fn) {
  impl_->frame_fn = std::move(fn);
  impl_->frame_interval = interval > 0.0 ? interval : impl_->settings.dt;
  impl_->next_frame_time = impl_->time;
  impl_->frame_error = sdk::Status::Ok();
}

const sdk::Status& World::frame_error() const { return impl_->frame_error; }
void World::SetView(View view) { impl_->view = std::move(view); }
const World::View& World::view() const { return impl_->view; }

sdk::Status World::RunUntil(double until, const ProgressFn& progress) {
  sdk::Status ok = Prepare();
  if (!ok.ok()) return ok;
  if (!std::isfinite(until)) {
    return sdk::Status::Error("run(until=" + sdk::FormatValue(until) + "): until must be finite");
  }
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last_report = start;
  Progress p;
  p.start_time = impl_->time;
  p.until = until;
  const double dt = impl_->settings.dt;
  // the number of steps is fixed up front so the end time does not depend on rounding drift
  const int64_t total = std::max<int64_t>(0, static_cast<int64_t>(std::llround((until - impl_->time) / dt)));
  impl_->MaybeFrame(*this);  // a run of no steps still shows its first frame
  for (int64_t k = 0; k < total; ++k) {
    ok = Step(1);
    if (!ok.ok()) break;
    if (progress && (k & 63) == 0) {
      auto now = Clock::now();
      if (now - last_report > std::chrono::milliseconds(250)) {
        last_report = now;
        p.time = impl_->time;
        p.steps = k + 1;
        p.wall_seconds = std::chrono::duration<double>(now - start).count();
        progress(p);
      }
    }
  }
  if (progress) {
    p.time = impl_->time;
    p.steps = total;
    p.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    p.finished = true;
    progress(p);
  }
  return ok;
}

double World::time() const { return impl_->time; }
int64_t World::step_count() const { return impl_->step; }
const WorldSettings& World::settings() const { return impl_->settings; }

std::vector<ObjectInfo> World::Objects() const {
  std::vector<ObjectInfo> out;
  for (const Entry& e : impl_->entries) {
    ObjectInfo info{e.name, e.type_id, CHOREO_KIND_SIMULATOR, e.where, ""};
    if (e.info) {
      info.kind = e.kind();
      info.plugin_version = e.info->plugin_version;
    }
    out.push_back(std::move(info));
  }
  return out;
}

sdk::Result<uint32_t> World::Find(const std::string& name) const {
  return impl_->ResolveRef(sdk::ObjectRef{.name = name});
}

sdk::Result<uint32_t> World::Resolve(ObjectHandle handle) const {
  return impl_->ResolveRef(sdk::ObjectRef{handle.index, handle.generation, ""});
}

ObjectHandle World::HandleOf(uint32_t index) const {
  return {index, impl_->entries.at(index).generation};
}

uint32_t World::generation() const { return impl_->generation; }

sdk::Object* World::ObjectAt(uint32_t index) const {
  return index < impl_->entries.size() ? impl_->entries[index].owned.object : nullptr;
}

sdk::ConstStateView World::StateOf(uint32_t index) const { return impl_->StateOf(index); }
std::span<const double> World::CommandsOf(uint32_t index) const { return impl_->CommandsOf(index); }

std::vector<std::string> World::ProbeNames(uint32_t index) const {
  std::vector<std::string> out;
  for (const sdk::Probe& p : impl_->entries.at(index).iface.probes) out.push_back(p.name);
  return out;
}

std::vector<std::string> World::ActionNames(uint32_t index) const {
  std::vector<std::string> out;
  for (const sdk::Action& a : impl_->entries.at(index).iface.actions) out.push_back(a.name);
  return out;
}

sdk::Result<sdk::ProbeValue> World::ReadProbe(uint32_t index, const std::string& probe) {
  sdk::Status ok = Prepare();
  if (!ok.ok()) return ok;
  Entry& e = impl_->entries.at(index);
  for (const sdk::Probe& p : e.iface.probes) {
    if (p.name != probe) continue;
    sdk::ProbeValue out;
    ok = Guarded("object " + e.Describe(), ("probe '" + probe + "'").c_str(), [&] {
      p.read(impl_->ConstView(e), out);
      return sdk::Status::Ok();
    });
    if (!ok.ok()) return ok;
    return out;
  }
  std::string msg = "object " + e.Describe() + " has no probe '" + probe + "'";
  std::string nearest = NearestName(probe, ProbeNames(index));
  if (!nearest.empty()) msg += "; did you mean '" + nearest + "'?";
  return sdk::Status::Error(msg);
}

sdk::Status World::ApplyAction(uint32_t index, const std::string& action,
                               std::span<const double> args) {
  sdk::Status ok = Prepare();
  if (!ok.ok()) return ok;
  Entry& e = impl_->entries.at(index);
  for (const sdk::Action& a : e.iface.actions) {
    if (a.name != action) continue;
    // an action edits a copy, so a failing one leaves the state as it was
    std::vector<double> q(impl_->View(e).q.begin(), impl_->View(e).q.end());
    std::vector<double> v(impl_->View(e).v.begin(), impl_->View(e).v.end());
    std::vector<double> aux(impl_->View(e).aux.begin(), impl_->View(e).aux.end());
    ok = Guarded("object " + e.Describe(), ("action '" + action + "'").c_str(),
                 [&] { return a.apply(sdk::StateView{q, v, aux}, args); });
    if (!ok.ok()) {
      return ok.message().rfind("object ", 0) == 0 ? ok
                                                     : sdk::Status::Error("object " + e.Describe() + ": " + ok.message());
    }
    sdk::StateView state = impl_->View(e);
    std::copy(q.begin(), q.end(), state.q.begin());
    std::copy(v.begin(), v.end(), state.v.begin());
    std::copy(aux.begin(), aux.end(), state.aux.begin());
    return Guarded("object " + e.Describe(), "OnRestore", [&] {
      e.owned.object->OnRestore(impl_->ConstView(e));
      return sdk::Status::Ok();
    });
  }
  std::string msg = "object " + e.Describe() + " has no action '" + action + "'";
  std::string nearest = NearestName(action, ActionNames(index));
  if (!nearest.empty()) msg += "; did you mean '" + nearest + "'?";
  return sdk::Status::Error(msg);
}

sdk::Result<std::vector<ChoreoParamSpec>> World::Schema(uint32_t index) const {
  const Entry& e = impl_->entries.at(index);
  const FactoryInfo* info = e.info;
  if (!info) {
    auto found = impl_->registry->Find(e.type_id);
    if (!found.ok()) return found.status();
    info = found.value();
  }
  return std::vector<ChoreoParamSpec>(info->factory->params,
                                      info->factory->params + info->factory->param_count);
}

sdk::Result<sdk::Value> World::GetParam(uint32_t index, const std::string& name) const {
  const Entry& e = impl_->entries.at(index);
  auto schema = Schema(index);
  if (!schema.ok()) return schema.status();
  for (const ChoreoParamSpec& spec : schema.value()) {
    if (spec.name != name) continue;
    if (impl_->prepared) return e.params.Get(name);
    auto it = e.raw.find(name);
    if (it != e.raw.end()) return it->second;
    return DefaultValue(spec);
  }
  std::vector<std::string> names;
  for (const ChoreoParamSpec& spec : schema.value()) names.push_back(spec.name);
  std::string msg = "object " + e.Describe() + " has no parameter '" + name + "'";
  std::string nearest = NearestName(name, names);
  if (!nearest.empty()) msg += "; did you mean '" + nearest + "'?";
  return sdk::Status::Error(msg);
}

sdk::Status World::SetParam(uint32_t index, const std::string& name, const sdk::Value& value) {
  Entry& e = impl_->entries.at(index);
  auto current = GetParam(index, name);
  if (!current.ok()) return current.status();
  if (!impl_->prepared) {
    e.raw[name] = value;
    return sdk::Status::Ok();
  }
  const auto schema = Schema(index);
  for (const ChoreoParamSpec& spec : schema.value()) {
    if (spec.name != name) continue;
    if (!(spec.flags & CHOREO_PARAM_LIVE)) {
      return sdk::Status::Error("object " + e.Describe() + ": parameter '" + name +
                                "' is not live; it can only be set before the world starts");
    }
    auto v = ValidateValue(spec, value);
    if (!v.ok()) return sdk::Status::Error("object " + e.Describe() + ": " + v.status().message());
    sdk::Status ok = Guarded("object " + e.Describe(), "SetLiveParam",
                             [&] { return e.owned.object->SetLiveParam(name, v.value()); });
    if (!ok.ok()) return sdk::Status::Error("object " + e.Describe() + ": " + ok.message());
    e.params.Set(name, v.value());
    return sdk::Status::Ok();
  }
  return sdk::Status::Error("unreachable");
}

std::string World::Snapshot() const {
  const Impl& w = *impl_;
  std::string out(kSnapshotMagic, 8);
  auto put = [&](const void* p, size_t n) { out.append(static_cast<const char*>(p), n); };
  uint64_t layout = 0;
  for (const Entry& e : w.entries) {
    layout = Fnv1a(e.name.data(), e.name.size(), layout ^ 0x9e37);
    layout = Fnv1a(e.type_id.data(), e.type_id.size(), layout);
  }
  const uint64_t sizes[4] = {w.q.size(), w.v.size(), w.aux.size(), w.cmd.size()};
  put(&layout, 8);
  put(sizes, sizeof(sizes));
  put(&w.time, 8);
  put(&w.step, 8);
  put(w.q.data(), 8 * w.q.size());
  put(w.v.data(), 8 * w.v.size());
  put(w.aux.data(), 8 * w.aux.size());
  put(w.cmd.data(), 8 * w.cmd.size());
  return out;
}

sdk::Status World::Restore(const std::string& bytes) {
  sdk::Status ok = Prepare();
  if (!ok.ok()) return ok;
  Impl& w = *impl_;
  const std::string fresh = Snapshot();
  const size_t header = 8 + 8 + 32 + 16;
  if (bytes.size() < header || std::memcmp(bytes.data(), kSnapshotMagic, 8) != 0) {
    return sdk::Status::Error("restore: these bytes are not a Choreo snapshot");
  }
  if (std::memcmp(bytes.data() + 8, fresh.data() + 8, 8 + 32) != 0 || bytes.size() != fresh.size()) {
    return sdk::Status::Error(
        "restore: the snapshot was taken from a different scene (objects, types or state sizes "
        "differ)");
  }
  const char* p = bytes.data() + 48;
  std::memcpy(&w.time, p, 8);
  std::memcpy(&w.step, p + 8, 8);
  p += 16;
  auto get = [&](std::vector<double>& v) {
    std::memcpy(v.data(), p, 8 * v.size());
    p += 8 * v.size();
  };
  get(w.q);
  get(w.v);
  get(w.aux);
  get(w.cmd);
  w.fault.clear();
  for (Entry& e : w.entries) {
    ok = Guarded("object " + e.Describe(), "OnRestore", [&] {
      e.owned.object->OnRestore(w.ConstView(e));
      return sdk::Status::Ok();
    });
    if (!ok.ok()) return ok;
  }
  return sdk::Status::Ok();
}

uint64_t World::StateHash() const {
  const Impl& w = *impl_;
  uint64_t h = Fnv1a(&w.time, 8);
  h = Fnv1a(&w.step, 8, h);
  h = Fnv1a(w.q.data(), 8 * w.q.size(), h);
  h = Fnv1a(w.v.data(), 8 * w.v.size(), h);
  h = Fnv1a(w.aux.data(), 8 * w.aux.size(), h);
  h = Fnv1a(w.cmd.data(), 8 * w.cmd.size(), h);
  return h;
}

sdk::Status World::Record(const std::string& path, int64_t every) {
  if (every < 1) {
    return sdk::Status::Error("record('" + path + "', every=" + std::to_string(every) +
                              "): every must be at least 1 step");
  }
  sdk::Status ok = Prepare();
  if (!ok.ok()) return ok;
  std::vector<RecordedField> fields;
  impl_->CollectRecordedFields(fields);
  auto writer = RecordingWriter::Open(path, impl_->settings.dt, every, std::move(fields));
  if (!writer.ok()) return writer.status();
  impl_->recorder = std::move(writer).value();
  return impl_->SampleRecording();
}

void World::StopRecording() { impl_->recorder.reset(); }

void World::BuildDrawList(sdk::DrawList& out) const {
  for (const Entry& e : impl_->entries) {
    if (!e.owned.object) continue;
    // a failing Draw leaves that object out of the frame; the log says why
    sdk::Status ok = Guarded("object " + e.Describe(), "Draw", [&] {
      e.owned.object->Draw(impl_->ConstView(e), out);
      return sdk::Status::Ok();
    });
    if (!ok.ok()) Log(sdk::LogLevel::kWarning, ok.message());
  }
}

const std::vector<std::string>& World::warnings() const { return impl_->warnings; }

sdk::Result<SimulatorReport> World::StepReportOf(uint32_t index) const {
  const Impl& w = *impl_;
  if (index >= w.entries.size()) {
    return sdk::Status::Error("step report: no object at index " + std::to_string(index));
  }
  const Entry& e = w.entries[index];
  if (e.info && e.kind() != CHOREO_KIND_SIMULATOR) {
    return sdk::Status::Error("step report: object " + e.Describe() + " is " +
                              Article(KindName(e.kind())) + "; only simulators have one");
  }
  return index < w.run_reports.size() ? w.run_reports[index] : SimulatorReport{};
}

ProgressFn TerminalProgress() {
  if (!isatty(STDERR_FILENO)) return {};
  return [](const Progress& p) {
    const double done = p.time - p.start_time;
    const double total = p.until - p.start_time;
    const double rate = p.wall_seconds > 0 ? p.steps / p.wall_seconds : 0.0;
    const double eta = done > 0 ? p.wall_seconds * (total - done) / done : 0.0;
    std::fprintf(stderr, "\r  t = %.3f / %.3f s   %.0f steps/s   ETA %.1f s   ", p.time, p.until,
                 rate, p.finished ? 0.0 : eta);
    if (p.finished) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  };
}

}  // namespace choreo::core
