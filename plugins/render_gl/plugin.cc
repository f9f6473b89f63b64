// ABI glue of choreo.render_gl.
#include "choreo/sdk/plugin.h"
#include "viewer.h"

namespace choreo::render_gl {
constexpr sdk::ParamSpec kViewerParams[] = {
    sdk::Int("msaa", 4, {0, 16},
             "Multisample anti-aliasing samples per pixel (0 or 1: off); windows on a software "
             "rasteriser such as Mesa's llvmpipe, or without a multisampled visual, go without."),
    sdk::Bool("vsync", true, "Wait for the display's refresh between window frames."),
    sdk::Vec3("background", "1", "(0.62, 0.74, 0.92)", {0, 1},
              "Background colour, linear RGB in [0, 1]; it also tints the ambient light."),
    sdk::Vec3(
        "sun", "1", "(0.45, -0.35, 0.82)", {-1, 1},
        "Direction towards the sun, per component in [-1, 1] (normalised; must be non-zero)."),
    sdk::Bool("grid", true, "Draw grid lines on planes."),
    sdk::Real("grid_spacing", "m", 1.0, {1e-3, 1e6}, "Distance between grid lines on planes."),
    sdk::Int("steps_per_frame", 10, {1, 100000},
             "World steps per drawn frame while playing (the starting playback speed)."),
    sdk::Bool("autoplay", true, "Start playing as soon as the window opens."),
};
}  // namespace choreo::render_gl

using namespace choreo;
CHOREO_PLUGIN("choreo.render_gl", "1.0.0",
              sdk::MakeFactory<render_gl::Viewer>(
                  "viewer", render_gl::kViewerParams,
                  "OpenGL 3.3 viewer: `choreo view` window with playback, timeline, live "
                  "parameters and picking; offscreen frames through EGL"));
