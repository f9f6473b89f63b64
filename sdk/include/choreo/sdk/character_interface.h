// What every character simulator shows Python and renderers alike, so that a scene can switch
// engines (articulated ↔ mujoco) with one line: the same probes, actions and drawing.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "choreo/sdk/character.h"
#include "choreo/sdk/draw_list.h"
#include "choreo/sdk/export.h"
#include "choreo/sdk/object.h"
#include "choreo/sdk/params.h"
#include "choreo/sdk/settings.h"
#include "choreo/sdk/state.h"

namespace choreo::sdk {

/// The parameters every character simulator takes, first in its schema, so that a scene switches
/// engines by changing the type id only. An engine embeds this block in its own settings struct
/// (`sdk::Embed(&MySettings::character)` in its field table).
struct CharacterSettings {
  std::string model = "human";     ///< built-in name, .bvh or MJCF .xml file
  glm::dvec3 position{0.0};        ///< m, added to the root's neutral position
  double yaw = 0.0;                ///< rad about +z, applied to a free root before the start
  std::vector<double> q0;          ///< initial coordinates (nq; empty = neutral pose)
  std::vector<double> qdot0;       ///< initial velocities (nv; empty = at rest)
  bool ground_contact = true;      ///< contact points touch the plane z = 0

  /// The field table of the block: model, position, yaw, q0, qdot0, ground_contact.
  CHOREO_SDK_API static FieldList<CharacterSettings> Fields();
};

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

/// The model of the character simulator `target` refers to (an object with CharacterAbility),
/// for the objects that drive or push one. Throws sdk::Error "parameter 'target' = 'N' is not a
/// character simulator added before <what> (allowed: choreo.articulated.character or
/// choreo.mujoco.character)" otherwise; `what` names the asking object ("this push").
CHOREO_SDK_API const CharacterModel& TargetCharacter(Host& host, const ObjectRef& target,
                                                     std::string_view what);

/// The names of a name-list parameter (joints, feet, loads): separated by spaces, tabs, newlines
/// or commas; empty entries dropped.
CHOREO_SDK_API std::vector<std::string> SplitNames(std::string_view text);

/// The character the settings name: LoadCharacter on `model`, then PlaceFixedRoots. The error
/// starts with "parameter 'model': ". Every engine loads through this, so characters are placed
/// the same way whichever engine runs them.
CHOREO_SDK_API Result<CharacterModel> LoadCharacterFromSettings(Host& host,
                                                                const CharacterSettings& settings);

/// Moves the roots that are welded or hinged to the world (not free ones: InitialCharacterState
/// places those in q) by the `position` and `yaw` of the settings, so two fixed-base characters
/// can stand side by side.
CHOREO_SDK_API void PlaceFixedRoots(CharacterModel& model, const CharacterSettings& settings);

/// The initial state the settings describe; the error names the parameter, the length given and
/// the length the model needs (a rule across the model and q0/qdot0 that no schema can state).
CHOREO_SDK_API Status InitialCharacterState(const CharacterModel& model,
                                            const CharacterSettings& settings,
                                            std::vector<double>& q0, std::vector<double>& v0);

/// Adds the probes `q` (nq), `qdot` (nv), `center_of_mass`, `linear_momentum`,
/// `angular_momentum` (about the centre of mass), `body_positions` (bodies × 3), `contact_heights`
/// (lowest point of each contact sphere above z = 0) and the actions `set_q`, `set_qdot` (length
/// checked; quaternions renormalised; the message names the expected length and the coordinates).
/// `model` must outlive the interface. `q`, `qdot`, `center_of_mass` and the momenta are recorded.
CHOREO_SDK_API void AddCharacterInterface(const CharacterModel& model, Interface& out);

/// The command slots of a physical character engine: the additive `torque` (nv) and, when the
/// model has a free root, the additive `root_force` on the root's velocities (its
/// UnactuatedVelocities, in order), a hand of god for tracking.
CHOREO_SDK_API std::vector<CommandSlot> CharacterCommandSlots(const CharacterModel& model);

/// Draws the character's shapes (or, for bodies without shapes, a capsule to each child) at q.
CHOREO_SDK_API void DrawCharacter(const CharacterModel& model, const double* q, const Color& color,
                                  DrawList& out);

}  // namespace choreo::sdk
