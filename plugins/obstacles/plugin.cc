// ABI glue of choreo.obstacles. The parameters are FieldSettings (field.h).
#include "choreo/sdk/plugin.h"
#include "field.h"

using namespace choreo;
CHOREO_PLUGIN("choreo.obstacles", "1.0.0",
              sdk::MakeFactory<obstacles::Field>(
                  "field",
                  "Vertical cylinders (random Poisson disk, grid, peg row or list) for snakes"));
