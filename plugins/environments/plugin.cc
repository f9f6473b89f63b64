// ABI glue of choreo.environments. The parameters are GroundSettings (ground.h).
#include "choreo/sdk/plugin.h"
#include "ground.h"

using namespace choreo;
CHOREO_PLUGIN("choreo.environments", "1.0.0",
              sdk::MakeFactory<environments::Ground>(
                  "ground",
                  "Infinite ground plane with friction, added to every world by default"));
