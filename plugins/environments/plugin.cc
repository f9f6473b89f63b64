// ABI glue of choreo.environments.
#include "choreo/sdk/plugin.h"
#include "ground.h"

namespace choreo::environments {
constexpr sdk::ParamSpec kGroundParams[] = {
    sdk::Real("height", "m", 0.0, {-1e6, 1e6}, "Offset of the plane along its normal."),
    sdk::Vec3("normal", "1", "(0, 0, 1)", {-1, 1}, "Upward normal of the plane (normalised)."),
    sdk::Real("friction", "1", 0.8, {0.0, 100.0}, "Coulomb friction coefficient."),
    sdk::Real("restitution", "1", 0.0, {0.0, 1.0}, "Normal restitution (0: inelastic)."),
    sdk::Real("extent", "m", 400.0, {1e-3, 1e6}, "Side of the square drawn for the plane."),
};
}  // namespace choreo::environments

using namespace choreo;
CHOREO_PLUGIN("choreo.environments", "1.0.0",
              sdk::MakeFactory<environments::Ground>(
                  "ground", environments::kGroundParams,
                  "Infinite ground plane with friction, added to every world by default"));
