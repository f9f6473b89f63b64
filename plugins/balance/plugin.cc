// ABI glue of choreo.balance: the static balance controller, a force source for actuators. The
// parameters are StaticBalanceSettings (static_balance.h).
#include "choreo/sdk/plugin.h"

#include "static_balance.h"

using namespace choreo;
CHOREO_PLUGIN("choreo.balance", "1.0.0",
              sdk::MakeFactory<balance::StaticBalance>(
                  "static",
                  "Static balance of a standing character: plans the ground reactions (CoP "
                  "feedback in the support polygon) and reports them as a force source",
                  "target=@human",
                  "world dt=0.001; human=choreo.articulated.character model='human'"));
