// ABI glue of choreo.obstacles.
#include "choreo/sdk/plugin.h"
#include "field.h"

namespace choreo::obstacles {
constexpr sdk::ParamSpec kFieldParams[] = {
    sdk::Enum("layout", "random", "random|grid|peg_row|list",
              "How cylinders are placed: seeded Poisson disk, grid, alternating peg row, list."),
    sdk::Int("count", 40, {0, 100000}, "Number of cylinders to place (random layout)."),
    sdk::Real("radius_min", "1", 0.5, {1e-3, 1e3},
              "Smallest radius (random), or the radius of every cylinder (grid, peg_row)."),
    sdk::Real("radius_max", "1", 1.5, {1e-3, 1e3}, "Largest radius (random layout)."),
    sdk::Real("gap", "1", 3.0, {0.0, 1e3},
              "Least free distance between neighbouring cylinders (random layout)."),
    sdk::Vec2("region_min", "1", "(-10, -20)", sdk::kAnyReal, "Lower corner (x, y) of the region."),
    sdk::Vec2("region_max", "1", "(60, 20)", sdk::kAnyReal, "Upper corner (x, y) of the region."),
    sdk::Real("pitch", "1", 3.5, {1e-3, 1e4}, "Centre spacing of the grid or peg row."),
    sdk::Real("row_start", "1", -16.0, {-1e6, 1e6}, "x of the first peg (peg_row)."),
    sdk::Real("row_end", "1", 80.0, {-1e6, 1e6}, "Largest x of a peg (peg_row)."),
    sdk::Real("row_offset", "1", 1.3, {0.0, 1e3},
              "|y| of the pegs, alternating -, + from the first (peg_row)."),
    sdk::Vec3List("centres", "1", "[]", sdk::kAnyReal, "Cylinder centres (list layout; z ignored)."),
    sdk::RealList("radii", "1", "[0.5]", {1e-3, 1e3},
                  "Radii (list layout): one for all, or one per centre."),
    sdk::Real("height", "1", 2.0, {1e-3, 1e3}, "Cylinder height above the floor."),
    sdk::ObjectParam("clear_of", "simulator",
                     "A creature whose start pose the cylinders must keep clear of.", true),
    sdk::Real("clearance", "1", 0.0, {0.0, 1e3},
              "Extra free distance kept between the start pose and any cylinder."),
};
}  // namespace choreo::obstacles

using namespace choreo;
CHOREO_PLUGIN("choreo.obstacles", "1.0.0",
              sdk::MakeFactory<obstacles::Field>(
                  "field", obstacles::kFieldParams,
                  "Vertical cylinders (random Poisson disk, grid, peg row or list) for snakes"));
