// ABI glue of choreo.articulated: the reduced-coordinate character simulator and its PD controller.
// The parameters are ArticulatedSettings (character.h) and PdSettings (pd.h).
#include "character.h"
#include "choreo/sdk/plugin.h"
#include "pd.h"

using namespace choreo;
CHOREO_PLUGIN("choreo.articulated", "1.0.0",
              sdk::MakeFactory<articulated::ArticulatedCharacter>(
                  "character",
                  "Articulated character in reduced coordinates (ABA), penalty ground contact "
                  "with Coulomb friction, joint limits",
                  nullptr, "world dt=0.001"),
              sdk::MakeFactory<articulated::PdController>(
                  "pd", "Joint-space PD control of a character simulator's torque slot",
                  "target=@arm",
                  "world dt=0.001; arm=choreo.articulated.character model='rig_arm2'"));
