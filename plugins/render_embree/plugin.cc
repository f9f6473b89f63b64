// ABI glue of choreo.render_embree. The parameters are TracerSettings (tracer.h).
#include "choreo/sdk/plugin.h"
#include "tracer.h"

using namespace choreo;
CHOREO_PLUGIN(
    "choreo.render_embree", "1.0.0",
    sdk::MakeFactory<render_embree::Tracer>(
        "tracer",
        "Offline ray tracer on Embree: sun and sky, hard shadows, ground grid, anti-aliasing"));
