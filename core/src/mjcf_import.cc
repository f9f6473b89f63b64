// placeholder: being written
#include "mjcf_import.h"

namespace choreo::core {

sdk::Status ImportMjcf(std::string_view path, sdk::CharacterModel& out) {
  (void)out;
  return sdk::Status::Error("MJCF import is not built yet: " + std::string(path));
}

}  // namespace choreo::core
