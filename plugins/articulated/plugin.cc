// ABI glue of choreo.articulated: the reduced-coordinate character simulator and its PD controller.
#include "character.h"
#include "choreo/sdk/plugin.h"
#include "pd.h"

namespace choreo::articulated {

constexpr sdk::ParamSpec kCharacterParams[] = {
    CHOREO_CHARACTER_PARAMS,
    sdk::Real("contact_stiffness", "N/m", 1e5, {1.0, 1e9},
              "Normal and tangential spring of each contact point against a ground plane."),
    sdk::Real("contact_damping", "N*s/m", 300.0, {0.0, 1e7},
              "Normal and tangential damper of each contact point."),
    sdk::Real("friction_scale", "1", 1.0, {0.0, 100.0},
              "Multiplies the plane's Coulomb friction coefficient.", CHOREO_PARAM_LIVE),
    sdk::Real("joint_damping", "N*m*s/rad", 0.0, {0.0, 1e6},
              "Viscous damping added to every joint's own (a limp ragdoll comes to rest with ~1)."),
    sdk::Bool("joint_limits", true, "Push joints back inside their limits with a stiff spring."),
    sdk::Real("limit_stiffness", "N*m/rad", 1000.0, {0.0, 1e9},
              "Spring past a joint limit (N/m on prismatic joints)."),
    sdk::Real("limit_damping", "N*m*s/rad", 10.0, {0.0, 1e7},
              "Damper while past a joint limit (only against the outward motion)."),
};

constexpr sdk::ParamSpec kPdParams[] = {
    sdk::ObjectParam("target", "simulator",
                     "The character simulator whose 'torque' slot this drives (added earlier)."),
    sdk::Real("kp", "N*m/rad", 500.0, {0.0, 1e9}, "Proportional gain of every actuated velocity.",
              CHOREO_PARAM_LIVE),
    sdk::Real("kd", "N*m*s/rad", 20.0, {0.0, 1e9}, "Derivative gain of every actuated velocity.",
              CHOREO_PARAM_LIVE),
    sdk::RealList("kp_list", "N*m/rad", "[]", {0.0, 1e9},
                  "Per-velocity proportional gains (nv values; [] = kp everywhere)."),
    sdk::RealList("kd_list", "N*m*s/rad", "[]", {0.0, 1e9},
                  "Per-velocity derivative gains (nv values; [] = kd everywhere)."),
    sdk::RealList("targets", "1", "[]", sdk::kAnyReal,
                  "Target coordinates q* (nq values; [] = hold the pose at the first step)."),
};

}  // namespace choreo::articulated

using namespace choreo;
CHOREO_PLUGIN("choreo.articulated", "1.0.0",
              sdk::MakeFactory<articulated::ArticulatedCharacter>(
                  "character", articulated::kCharacterParams,
                  "Articulated character in reduced coordinates (ABA), penalty ground contact "
                  "with Coulomb friction, joint limits",
                  nullptr, "world dt=0.001"),
              sdk::MakeFactory<articulated::PdController>(
                  "pd", articulated::kPdParams,
                  "Joint-space PD control of a character simulator's torque slot", "target=@arm",
                  "world dt=0.001; arm=choreo.articulated.character model='rig_arm2'"));
