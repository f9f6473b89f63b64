// ABI glue of choreo.render_gl. The parameters are ViewerSettings (viewer.h).
#include "choreo/sdk/plugin.h"
#include "viewer.h"

using namespace choreo;
CHOREO_PLUGIN("choreo.render_gl", "1.0.0",
              sdk::MakeFactory<render_gl::Viewer>(
                  "viewer",
                  "OpenGL 3.3 viewer: `choreo view` window with playback, timeline, live "
                  "parameters and picking; offscreen frames through EGL"));
