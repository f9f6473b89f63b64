// SceneRuntime: what the host app tells the scene scripts it runs (through the Python module,
// which shares this library with the app), and what they leave behind for it.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "choreo/core/world.h"

namespace choreo::core {

/// How `choreo run` / `choreo check` runs a script. The Python module reads these when a world
/// is created and when World.run() is called; plain `import choreo` sees the defaults.
struct SceneRunOptions {
  std::optional<double> until;        ///< --until: replaces every run(until=...) target
  std::optional<std::string> record;  ///< --record: recording path for the first world
  int64_t record_every = 1;           ///< steps between recorded frames with --record
  bool check_only = false;            ///< `choreo check`: prepare but never step
  bool progress = true;               ///< show progress on a terminal
};

/// Process-wide state of the scene runtime.
class SceneRuntime {
 public:
  static SceneRuntime& Get();
  SceneRunOptions options;
  /// Worlds the script created, in order (kept alive for the host app after the script ends).
  std::vector<std::shared_ptr<World>> worlds;
  /// Worlds on which the script called run() or step().
  std::vector<World*> stepped;
  /// Called by the Python module for each world a script creates (the host app attaches its
  /// renderer to the first one).
  std::function<void(World&)> on_world_created;
};

}  // namespace choreo::core
