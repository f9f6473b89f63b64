// World: holds the objects of a scene, their state in flat world-owned arrays, and steps them in
// the fixed order of DESIGN.md §4. Used by the host app, the Python module and the conformance kit.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "choreo/core/plugin_registry.h"
#include "choreo/sdk/draw_list.h"
#include "choreo/sdk/object.h"
#include "choreo/sdk/params.h"
#include "choreo/sdk/state.h"

namespace choreo::core {

/// Where in a scene script something was written ("scenes/x.py", 14); line 0 when unknown.
struct SourceLocation {
  std::string file;
  int line = 0;
  /// "scenes/x.py:14: " (or "" when unknown).
  std::string Prefix() const;
};

/// A handle to an object of a world: index plus generation. Every world of the process has its own
/// generation, so a handle used on a world it does not belong to is refused as stale.
struct ObjectHandle {
  uint32_t index = 0xffffffffu;
  uint32_t generation = 0;
};

/// Progress of a long run, passed to the callback of RunUntil about four times a second.
struct Progress {
  double time = 0.0;           ///< simulated time now, s
  double start_time = 0.0;     ///< simulated time when the run began, s
  double until = 0.0;          ///< target simulated time, s
  int64_t steps = 0;           ///< steps taken in this run
  double wall_seconds = 0.0;   ///< wall time since the run began
  bool finished = false;       ///< the last call of a run
};
using ProgressFn = std::function<void(const Progress&)>;

/// How a world is set up. Validated by World::Create.
struct WorldSettings {
  double dt = 0.001;                        ///< time step, s
  glm::dvec3 gravity{0.0, 0.0, -9.81};      ///< m/s²
  int threads = 1;                          ///< worker threads for stepping simulators
  uint64_t seed = 0;                        ///< mixed with each object's name for its random stream
  bool ground = true;                       ///< add choreo.environments.ground at prepare
  std::string integrator = "choreo.integrators.semi_implicit_euler";  ///< the default integrator
  std::map<std::string, sdk::Value> integrator_params;                ///< its parameters
  SourceLocation where;                     ///< where the world was made (for messages)
};

/// A recording read back from disk.
struct Recording {
  struct Field {
    std::vector<int64_t> shape;  ///< shape of one sample
    std::vector<double> data;    ///< frames × prod(shape), row-major
  };
  double dt = 0.0;
  int64_t every = 1;
  std::vector<double> time;
  /// object name → field name → samples, in recording order.
  std::vector<std::pair<std::string, std::vector<std::pair<std::string, Field>>>> objects;
  /// Character objects → the model their simulator loaded: a built-in name or a file path.
  std::vector<std::pair<std::string, std::string>> models;
  /// True when the file ended inside a frame (a crash mid-write): the partial frame is dropped.
  bool truncated = false;
};

/// Reads a recording written by World::Record; the error names the file and what is wrong.
sdk::Result<Recording> LoadRecording(const std::string& path);

/// Describes an object of a world (for listings and messages).
struct ObjectInfo {
  std::string name;
  std::string type_id;
  ChoreoKind kind = CHOREO_KIND_SIMULATOR;
  SourceLocation where;
  std::string plugin_version;
};

/// One simulator's numerical trouble over the world's life: every step's sdk::StepReport, merged
/// after the simulator phase in scene order (so the totals do not depend on the thread count).
struct SimulatorReport {
  int64_t steps = 0;                      ///< steps the simulator was advanced
  uint32_t flags = 0;                     ///< OR of every step's sdk::StepReport flags
  int64_t not_converged_steps = 0;        ///< steps flagged StepReport::kNotConverged
  int64_t first_not_converged_step = -1;  ///< index of the first such step, -1 when none
  double first_not_converged_time = 0.0;  ///< its start time, s
  int64_t newton_iterations = 0;          ///< Newton iterations over all steps
  double max_residual = 0.0;              ///< worst final residual over all steps
  double tolerance = 0.0;                 ///< the solver's tolerance (0 when nothing solved)
  int32_t max_iterations = 0;             ///< the solver's iteration limit (0 when none)
  sdk::StepReport last;                   ///< the latest step's report
};

class World {
 public:
  /// A world with validated settings; the error names the bad setting.
  static sdk::Result<std::unique_ptr<World>> Create(WorldSettings settings,
                                                    PluginRegistry* registry = nullptr);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // ---- building the scene (validated all at once by Prepare) ----

  /// Adds an object. Nothing is validated or created until Prepare(); an empty `name` is
  /// generated from the type ("spring_chain", "spring_chain_2"). `integrator` (optional)
  /// overrides the world's integrator for a simulator.
  sdk::Result<ObjectHandle> Add(const std::string& type_id, const std::string& name,
                                std::map<std::string, sdk::Value> params, SourceLocation where,
                                const std::string& integrator = "",
                                std::map<std::string, sdk::Value> integrator_params = {});
  /// Sets the world's default integrator (before Prepare).
  sdk::Status UseIntegrator(const std::string& type_id, std::map<std::string, sdk::Value> params,
                            SourceLocation where);
  /// Validates every object and parameter (reporting every problem at once), then creates the
  /// objects in scene order, lays out the state and calls Prepare on each. On error nothing stays
  /// created. Idempotent once it has succeeded.
  sdk::Status Prepare();
  bool prepared() const;

  // ---- time ----

  /// Takes `n` steps (prepares first if needed). Stops at the first NaN/Inf or exploding value
  /// with an error naming the simulator, the step and the value; the world then refuses to step.
  sdk::Status Step(int64_t n = 1);
  /// Steps until time() ≥ until (to within half a step).
  sdk::Status RunUntil(double until, const ProgressFn& progress = {});
  double time() const;
  int64_t step_count() const;
  const WorldSettings& settings() const;

  // ---- objects ----

  /// Objects in scene order (the default ground first when present); valid after Prepare for
  /// kinds and versions, before it for names and types.
  std::vector<ObjectInfo> Objects() const;
  /// The index of the object called `name`, or an error suggesting the nearest name.
  sdk::Result<uint32_t> Find(const std::string& name) const;
  /// The index behind a handle, or an error when it is stale.
  sdk::Result<uint32_t> Resolve(ObjectHandle handle) const;
  ObjectHandle HandleOf(uint32_t index) const;
  /// The generation every handle of this world carries (unique among the process's worlds).
  uint32_t generation() const;
  /// The plugin object (after Prepare).
  sdk::Object* ObjectAt(uint32_t index) const;
  /// The state of an object (after Prepare).
  sdk::ConstStateView StateOf(uint32_t index) const;
  /// The command array of a simulator (after Prepare), read-only: plugins see only the slots
  /// they bound (sdk::CommandView).
  std::span<const double> CommandsOf(uint32_t index) const;

  /// Probe and action names of an object (after Prepare).
  std::vector<std::string> ProbeNames(uint32_t index) const;
  std::vector<std::string> ActionNames(uint32_t index) const;
  /// Reads a probe (prepares first if needed).
  sdk::Result<sdk::ProbeValue> ReadProbe(uint32_t index, const std::string& probe);
  /// Applies an action between steps, then calls the object's OnRestore.
  sdk::Status ApplyAction(uint32_t index, const std::string& action, std::span<const double> args);
  /// The current value of a parameter.
  sdk::Result<sdk::Value> GetParam(uint32_t index, const std::string& name) const;
  /// Sets a parameter: before Prepare any parameter (validated at Prepare); after, LIVE ones only.
  sdk::Status SetParam(uint32_t index, const std::string& name, const sdk::Value& value);
  /// The schema of an object's factory (after Prepare, or when its type id is known).
  sdk::Result<std::vector<ChoreoParamSpec>> Schema(uint32_t index) const;

  // ---- snapshots, hashes, recording, drawing ----

  /// All state (objects, commands, time) as opaque bytes.
  std::string Snapshot() const;
  /// Restores a snapshot of this same scene; the error says what does not match.
  sdk::Status Restore(const std::string& bytes);
  /// FNV-1a hash of all state bits and time: equal hashes mean bit-identical worlds.
  uint64_t StateHash() const;
  /// Records every `every` steps to `path` (append-only, crash-safe). The first frame is written
  /// at the current time.
  sdk::Status Record(const std::string& path, int64_t every);
  /// Stops recording and closes the file.
  void StopRecording();
  /// Every simulator and environment describes itself.
  void BuildDrawList(sdk::DrawList& out) const;

  /// Called with the world between steps at a fixed simulated-time interval (the display or
  /// video rate): once when first called for, then whenever time has advanced by `interval`.
  /// A callback that returns an error is dropped and the run goes on (a failed render never
  /// loses the simulation); the error is kept in frame_error().
  using FrameFn = std::function<sdk::Status(World& world)>;
  void SetFrameCallback(double interval, FrameFn fn);
  /// The error of a dropped frame callback, or Ok.
  const sdk::Status& frame_error() const;

  /// How the scene wants to be seen (set by the scene script; renderers read it).
  struct View {
    std::optional<glm::dvec3> eye;     ///< camera position, m (default: framed from the scene)
    std::optional<glm::dvec3> target;  ///< looked-at point, m
    std::string follow;                ///< object whose centre of mass the camera tracks
    double vertical_fov = 0.8;         ///< rad
  };
  void SetView(View view);
  const View& view() const;

  /// Messages for the log: the kernel's and the objects' warnings since creation.
  const std::vector<std::string>& warnings() const;
  /// The step report of the simulator at `index` since Prepare (zeros before the first step), or
  /// an error naming the object when it is not a simulator. The first step of a run flagged
  /// not converged also logs one warning per simulator (naming simulator, integrator, step,
  /// residual and tolerance); later ones are only counted here.
  sdk::Result<SimulatorReport> StepReportOf(uint32_t index) const;

  struct Impl;  ///< private; public only so the kernel's helper classes can name it

 private:
  World();
  std::unique_ptr<Impl> impl_;
};

}  // namespace choreo::core
