// ABI glue of choreo.render_embree.
#include "choreo/sdk/plugin.h"
#include "tracer.h"

namespace choreo::render_embree {
constexpr sdk::ParamSpec kTracerParams[] = {
    sdk::Int("samples", 4, {1, 1024}, "Samples per pixel (rounded to a square: 1, 4, 9, 16, ...)."),
    sdk::Bool("shadows", true, "Cast hard shadows from the sun."),
    sdk::Vec3("sun", "1", "(0.45, -0.35, 0.82)", {-1, 1}, "Direction towards the sun (normalised)."),
    sdk::Real("sun_intensity", "1", 1.0, {0.0, 100.0}, "Brightness of the sun relative to white."),
    sdk::Vec3("sky", "1", "(0.62, 0.74, 0.92)", {0, 1}, "Sky colour, linear RGB: background and ambient light."),
    sdk::Bool("grid", true, "Draw grid lines on planes."),
    sdk::Real("grid_spacing", "m", 1.0, {1e-3, 1e6}, "Distance between grid lines."),
    sdk::Int("threads", 0, {0, 256}, "Render threads; 0 uses every core (the image does not depend on it)."),
};
}  // namespace choreo::render_embree

using namespace choreo;
CHOREO_PLUGIN("choreo.render_embree", "1.0.0",
              sdk::MakeFactory<render_embree::Tracer>(
                  "tracer", render_embree::kTracerParams,
                  "Offline ray tracer on Embree: sun and sky, hard shadows, ground grid, anti-aliasing"));
