// ABI glue of choreo.forces: forces that push a character and that its estimators are told of.
// The parameters are PushSettings (push.h).
#include "choreo/sdk/plugin.h"

#include "push.h"

using namespace choreo;
CHOREO_PLUGIN("choreo.forces", "1.0.0",
              sdk::MakeFactory<forces::Push>(
                  "push",
                  "A force on one body of a character (step, pulse or profile), applied as J^T f "
                  "and reported to estimators (force source)",
                  "target=@arm body='link2' point=(0.35,0,0) force=(0,0,10) frame=body",
                  "world dt=0.001; arm=choreo.articulated.character model='rig_arm2'"));
