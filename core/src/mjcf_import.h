// The kernel's character import service (DESIGN.md §3 "Characters"): MJCF through MuJoCo's own
// parser, converted to an sdk::CharacterModel.
#pragma once

#include <string_view>

#include "choreo/sdk/character.h"
#include "choreo/sdk/status.h"

namespace choreo::core {

/// Reads the MJCF file at `path` with MuJoCo (mj_loadXML) and converts its kinematic tree to a
/// validated CharacterModel. MuJoCo's own message is passed on when it rejects the file.
sdk::Status ImportMjcf(std::string_view path, sdk::CharacterModel& out);

}  // namespace choreo::core
