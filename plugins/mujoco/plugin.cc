// ABI glue of choreo.mujoco: the character of the SDK (built-in rigs, BVH and MJCF files) stepped
// by MuJoCo 2.2, a drop-in for choreo.articulated.character.
#include "choreo/sdk/plugin.h"

#include "choreo/sdk/character_interface.h"
#include "mujoco_character.h"

namespace choreo::mujoco {

namespace {

sdk::CharacterModel LoadModel(const sdk::Params& params, sdk::Host& host) {
  auto loaded = sdk::LoadCharacterFromParams(host, params);
  if (!loaded.ok()) throw sdk::Error(loaded.status().message());
  return std::move(loaded.value());
}

}  // namespace

// the factory's type: loads the model its parameters name, then builds the MuJoCo model
class Character final : public MujocoCharacter {
 public:
  Character(const sdk::Params& p, sdk::Host& h) : Character(LoadModel(p, h), p, h) {}

 private:
  Character(sdk::CharacterModel model, const sdk::Params& p, sdk::Host& h)
      : MujocoCharacter(model, FromParams(model, p, h)) {}
};

constexpr sdk::ParamSpec kCharacterParams[] = {
    CHOREO_CHARACTER_PARAMS,
    sdk::Enum("mujoco_integrator", "rk4", "rk4|euler|implicit",
              "MuJoCo's integrator: 4th-order Runge-Kutta, semi-implicit Euler, or implicit in "
              "velocity."),
    sdk::Int("substeps", 1, {1, 1000},
             "mj_step calls per world step (MuJoCo's timestep = world dt / substeps)."),
    sdk::Real("friction", "1", 1.0, {0.0, 100.0},
              "Sliding friction coefficient of the contact spheres and the ground."),
    sdk::Bool("joint_limits", true, "Enforce the model's joint ranges as MuJoCo limits."),
    sdk::Vec3("color", "1", "(0.85, 0.55, 0.35)", {0.0, 1.0}, "Drawing colour, RGB in [0, 1]."),
};

}  // namespace choreo::mujoco

using namespace choreo;
CHOREO_PLUGIN("choreo.mujoco", "1.0.0",
              sdk::MakeFactory<mujoco::Character>(
                  "character", mujoco::kCharacterParams,
                  "Articulated character (built-in, BVH or MJCF) simulated by MuJoCo 2.2"));
