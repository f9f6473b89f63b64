// ABI glue of choreo.motion: the kinematic playback character. Its parameters are
// PlaybackSettings (playback.h).
#include "choreo/sdk/plugin.h"

#include "playback.h"

using namespace choreo;
CHOREO_PLUGIN("choreo.motion", "1.0.0",
              sdk::MakeFactory<motion::Playback>(
                  "playback",
                  "Kinematic character whose pose each step comes from a Motion (looped or held) "
                  "or from its 'q_target' slot"));
