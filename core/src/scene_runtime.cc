// The process-wide scene runtime shared by the host app and the Python module.
#include "choreo/core/scene_runtime.h"

namespace choreo::core {

SceneRuntime& SceneRuntime::Get() {
  static SceneRuntime runtime;
  return runtime;
}

}  // namespace choreo::core
