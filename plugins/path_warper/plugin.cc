// ABI glue of choreo.path_warper: motion path editing (digest 003, Gleicher 2001).
#include "choreo/sdk/plugin.h"

#include "editor.h"
#include "warp.h"

using namespace choreo;
CHOREO_PLUGIN("choreo.path_warper", "1.0.0",
              sdk::MakeFactory<path_warper::WarpFilter>(
                  "warp",
                  "A motion re-pathed along a new curve (Eq. 1 of Gleicher 2001), its foot "
                  "plants restored by per-frame IK and a B-spline displacement filter"),
              sdk::MakeFactory<path_warper::Editor>(
                  "editor",
                  "Interactive path editor: drag the control points of a motion's path in the "
                  "viewer; re-warps live, restores the foot plants at each release"));
