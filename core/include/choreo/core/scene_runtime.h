// SceneRuntime: the hook through which a host app (`choreo run`, `check`, `view`) shapes the
// worlds of the scene scripts it runs. The Python module shares this library with the app; a
// script imported from plain Python finds no host, so its worlds do exactly what it says.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "choreo/core/world.h"
#include "choreo/sdk/status.h"

namespace choreo::core {

/// A script asking a world to advance: World.run(until) or World.step(n).
struct SteppingRequest {
  /// run(): the target time (s), which the host may replace; step(): nullopt.
  std::optional<double> until;
  /// run(): whether the script wants progress shown; the host may turn it off.
  bool progress = true;
  /// run(): how progress is shown, set by the host (the app's terminal line). Left empty, and
  /// with no host at all, the Python module reports to `choreo._report_progress`.
  ProgressFn on_progress;
  /// Set by the host to leave the world where it is (already prepared, so still validated).
  bool skip = false;
};

/// A script asking a world to record: World.record(path, every).
struct RecordRequest {
  std::string path;   ///< recording file; the host may replace it
  int64_t every = 1;  ///< steps between frames; the host may replace it
  bool skip = false;  ///< set by the host to record nothing (the world is prepared instead)
};

/// What a host app does to the worlds a script builds. Every hook is called by the Python module
/// on the script's thread, with the GIL held, and must not keep `World&` beyond the call; a host
/// that needs a world later keeps the shared_ptr given to WorldCreated (strong: the host keeps it
/// alive; weak: the script's references decide).
class SceneHost {
 public:
  virtual ~SceneHost() = default;
  /// Called right after the script creates `world`, before anything is added to it.
  virtual void WorldCreated(const std::shared_ptr<World>& /*world*/) {}
  /// Called after the world is prepared and before it steps. An error status is raised in the
  /// script as a SceneError.
  virtual sdk::Status BeforeStepping(World& /*world*/, SteppingRequest& /*request*/) {
    return sdk::Status::Ok();
  }
  /// Called before the world starts a recording the script asked for.
  virtual sdk::Status BeforeRecord(World& /*world*/, RecordRequest& /*request*/) {
    return sdk::Status::Ok();
  }
};

/// Process-wide link between the host app and the Python module. It holds no world.
class SceneRuntime {
 public:
  static SceneRuntime& Get();
  /// The host running the current script, or null (plain `import choreo`). Not owned: the host
  /// installs itself before it runs a script and removes itself before it is destroyed.
  SceneHost* host = nullptr;
};

}  // namespace choreo::core
