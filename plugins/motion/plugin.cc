// ABI glue of choreo.motion: the kinematic playback character (PlaybackSettings, playback.h)
// and the motion filters (filters.h).
#include "choreo/sdk/plugin.h"

#include "filters.h"
#include "playback.h"

using namespace choreo;
CHOREO_PLUGIN("choreo.motion", "1.0.0",
              sdk::MakeFactory<motion::Playback>(
                  "playback",
                  "Kinematic character whose pose each step comes from a Motion (looped or held) "
                  "or from its 'q_target' slot"),
              sdk::MakeFactory<motion::ResampleFilter>(
                  "resample", "A motion at another frame rate (slerp for ball and free joints)"),
              sdk::MakeFactory<motion::DetectPlantsFilter>(
                  "detect_plants",
                  "Foot plants detected by height and speed (digest 003 §4.3), as annotations"));
