// ABI glue of choreo.path_warper: motion path editing (digest 003, Gleicher 2001). The editor's
// parameters are EditorSettings (editor.h).

// editor.h (and so path.h) before plugin.h (and so params.h): see the note in editor.h on
// sdk::Path and params.h
// clang-format off
#include "editor.h"
#include "choreo/sdk/plugin.h"
// clang-format on

using namespace choreo;
CHOREO_PLUGIN("choreo.path_warper", "0.1.0",
              sdk::MakeFactory<path_warper::Editor>(
                  "editor",
                  "Interactive path editor: drag the control points of a motion's path in the "
                  "viewer; re-warps live, restores the foot plants at each release"));
