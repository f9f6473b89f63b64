// What every character simulator shows Python and renderers alike, so that a scene can switch
// engines (articulated ↔ mujoco) with one line: the same probes, actions and drawing.
#pragma once

#include <vector>

#include "choreo/sdk/character.h"
#include "choreo/sdk/draw_list.h"
#include "choreo/sdk/export.h"
#include "choreo/sdk/state.h"

namespace choreo::sdk {

/// Adds the probes `q` (nq), `qdot` (nv), `center_of_mass`, `linear_momentum`,
/// `angular_momentum` (about the centre of mass), `body_positions` (bodies × 3), `contact_heights`
/// (lowest point of each contact sphere above z = 0) and the actions `set_q`, `set_qdot` (length
/// checked; quaternions renormalised; the message names the expected length and the coordinates).
/// `model` must outlive the interface. `q`, `qdot`, `center_of_mass` and the momenta are recorded.
CHOREO_SDK_API void AddCharacterInterface(const CharacterModel& model, Interface& out);

/// Draws the character's shapes (or, for bodies without shapes, a capsule to each child) at q.
CHOREO_SDK_API void DrawCharacter(const CharacterModel& model, const double* q, const Color& color,
                                  DrawList& out);

}  // namespace choreo::sdk
