// ABI glue of choreo.antagonistic: the antagonistic joint actuator with shape control and its PD
// baseline (digest 002). The parameters are ActuatorSettings (actuator.h) and PdSettings (pd.h).
#include "choreo/sdk/plugin.h"

#include "actuator.h"
#include "pd.h"

using namespace choreo;
CHOREO_PLUGIN("choreo.antagonistic", "1.0.0",
              sdk::MakeFactory<antagonistic::ActuatorController>(
                  "actuator",
                  "Antagonistic spring pair per DOF: exact equilibrium control with tension, "
                  "shape control by poses, gravity and load compensation",
                  "target=@arm tension=[60]",
                  "world dt=0.001; arm=choreo.articulated.character model='rig_arm2'"),
              sdk::MakeFactory<antagonistic::PdController>(
                  "pd", "PD baseline of the antagonistic actuator, with its exact gain twin",
                  "target=@arm",
                  "world dt=0.001; arm=choreo.articulated.character model='rig_arm2'"));
