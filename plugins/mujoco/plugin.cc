// ABI glue of choreo.mujoco: the character of the SDK (built-in rigs, BVH and MJCF files) stepped
// by MuJoCo 2.2, a drop-in for choreo.articulated.character. The parameters are MujocoSettings
// (mujoco_character.h).
#include "choreo/sdk/plugin.h"

#include "choreo/sdk/character_interface.h"
#include "mujoco_character.h"

namespace choreo::mujoco {

namespace {

sdk::CharacterModel LoadModel(const MujocoSettings& settings, sdk::Host& host) {
  auto loaded = sdk::LoadCharacterFromSettings(host, settings.character);
  if (!loaded.ok()) throw sdk::Error(loaded.status().message());
  return std::move(loaded.value());
}

}  // namespace

// the factory's type: loads the model its parameters name, then builds the MuJoCo model
class Character final : public MujocoCharacter {
 public:
  using Settings = MujocoSettings;
  Character(const MujocoSettings& s, sdk::Host& h) : Character(LoadModel(s, h), s, h) {}

 private:
  Character(sdk::CharacterModel model, const MujocoSettings& s, sdk::Host& h)
      : MujocoCharacter(model, FromSettings(model, s, h)) {
    set_scene_name(h.Name());
  }
};

}  // namespace choreo::mujoco

using namespace choreo;
CHOREO_PLUGIN("choreo.mujoco", "1.0.0",
              sdk::MakeFactory<mujoco::Character>(
                  "character",
                  "Articulated character (built-in, BVH or MJCF) simulated by MuJoCo 2.2"));
