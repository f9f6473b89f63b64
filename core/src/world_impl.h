// Private to the world's files (core/src/world*.cc, object_host.cc): the bookkeeping of one
// world, the per-object entry with its host and state accessor, and World::Impl with the flat
// state arrays. Nothing outside core/src includes this.
#pragma once

#include <algorithm>
#include <atomic>
#include <cctype>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <type_traits>
#include <vector>

#include "choreo/core/log.h"
#include "choreo/core/param_validation.h"
#include "choreo/core/schema_json.h"
#include "choreo/core/world.h"
#include "choreo/sdk/controller.h"
#include "choreo/sdk/environment.h"
#include "choreo/sdk/integrator.h"
#include "choreo/sdk/simulator.h"
#include "choreo/sdk/step_report.h"
#include "geometry_service.h"
#include "mjcf_import.h"
#include "recorder.h"
#include "thread_pool.h"

namespace choreo::core {

inline constexpr const char* kGroundId = "choreo.environments.ground";
// a state value beyond this is treated as an explosion, as a NaN would be
inline constexpr double kExplosionBound = 1e12;

// "a simulator", "an environment"
inline std::string Article(const std::string& noun) {
  const bool vowel = !noun.empty() && std::string("aeiou").find(noun[0]) != std::string::npos;
  return (vowel ? "an " : "a ") + noun;
}

inline bool ValidObjectName(const std::string& name) {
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
inline std::atomic<uint32_t> g_world_generation{0};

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
  uint32_t preparing = 0;                // index of the object inside Prepare (for BindCommand)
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
                                Article(e.info ? KindName(e.kind()) : "object") +
                                ", not a simulator");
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
                              std::string(slot) +
                              "'; its slots: " + (names.empty() ? "(none)" : names));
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
  // one step: the phases of kPhases (world_step.cc) in order
  sdk::Status StepOnce();
  sdk::Status RunEnvironments(const sdk::StepContext& base);
  sdk::Status RunControllers(const sdk::StepContext& base);
  sdk::Status RunSimulators(const sdk::StepContext& base);
  void AdvanceSimulator(const sdk::StepContext& base, uint32_t index);
  sdk::Status AdvanceTimeAndRecord(const sdk::StepContext& base);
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

}  // namespace choreo::core
