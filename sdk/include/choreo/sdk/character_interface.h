// What every character simulator shows Python and renderers alike, so that a scene can switch
// engines (articulated ↔ mujoco) with one line: the same probes, actions and drawing.
#pragma once

#include <vector>

#include "choreo/sdk/character.h"
#include "choreo/sdk/draw_list.h"
#include "choreo/sdk/export.h"
#include "choreo/sdk/object.h"
#include "choreo/sdk/params.h"
#include "choreo/sdk/state.h"

namespace choreo::sdk {

/// The parameters every character simulator takes, first in its schema, so that a scene switches
/// engines by changing the type id only.
#define CHOREO_CHARACTER_PARAMS                                                                    \
  ::choreo::sdk::String("model", "human",                                                          \
                        "A built-in character (human, rig_hinge, rig_arm2, rig_torso_arm), a .bvh " \
                        "file or an MJCF .xml file."),                                             \
      ::choreo::sdk::Vec3("position", "m", "(0, 0, 0)", ::choreo::sdk::kAnyReal,                   \
                          "Added to the root's neutral position (free and free_euler roots)."),    \
      ::choreo::sdk::Real("yaw", "rad", 0.0, {-10.0, 10.0},                                        \
                          "Turns a free root about +z before the start."),                         \
      ::choreo::sdk::RealList("q0", "1", "[]", ::choreo::sdk::kAnyReal,                            \
                              "Initial coordinates (nq values; [] = the neutral pose, moved by "   \
                              "position and yaw)."),                                               \
      ::choreo::sdk::RealList("qdot0", "1", "[]", ::choreo::sdk::kAnyReal,                         \
                              "Initial velocities (nv values; [] = at rest)."),                    \
      ::choreo::sdk::Bool("ground_contact", true,                                                  \
                          "The contact points touch the ground plane z = 0.")

/// The ability of every character simulator (Object::As<CharacterAbility>()): its model, which
/// controllers (PD, antagonistic actuators) and motion tools read.
class CHOREO_SDK_API CharacterAbility : public Ability {
 public:
  static constexpr const char* kAbilityId = "choreo.ability.character";
  ~CharacterAbility() override;
  /// The simulated model; its q and v layout is the simulator's state layout.
  virtual const CharacterModel& Model() const = 0;
};

class Host;

/// The character a simulator's CHOREO_CHARACTER_PARAMS name: LoadCharacter on `model`, then
/// PlaceFixedRoots. The error starts with "parameter 'model': ". Every engine loads through this,
/// so characters are placed the same way whichever engine runs them.
CHOREO_SDK_API Result<CharacterModel> LoadCharacterFromParams(Host& host, const Params& params);

/// Moves the roots that are welded or hinged to the world (not free ones: InitialCharacterState
/// places those in q) by the `position` and `yaw` of CHOREO_CHARACTER_PARAMS, so two fixed-base
/// characters can stand side by side.
CHOREO_SDK_API void PlaceFixedRoots(CharacterModel& model, const Params& params);

/// The initial state the CHOREO_CHARACTER_PARAMS describe; the error names the parameter, the
/// length given and the length the model needs.
CHOREO_SDK_API Status InitialCharacterState(const CharacterModel& model, const Params& params,
                                            std::vector<double>& q0, std::vector<double>& v0);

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
