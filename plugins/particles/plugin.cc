// ABI glue of choreo.particles. The parameters are SpringChainSettings (spring_chain.h).
#include "choreo/sdk/plugin.h"
#include "spring_chain.h"

using namespace choreo;
CHOREO_PLUGIN("choreo.particles", "1.0.0",
              sdk::MakeFactory<particles::SpringChain>(
                  "spring_chain",
                  "Point masses joined by damped springs: the kernel's reference simulator"));
