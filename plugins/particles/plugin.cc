// ABI glue of choreo.particles.
#include "choreo/sdk/plugin.h"
#include "spring_chain.h"

namespace choreo::particles {
constexpr sdk::ParamSpec kChainParams[] = {
    sdk::Int("masses", 10, {2, 10000000}, "Number of point masses."),
    sdk::Real("mass", "kg", 0.1, {1e-9, 1e9}, "Mass of each point."),
    sdk::Real("spacing", "m", 0.1, {1e-9, 1e6}, "Initial distance and rest length between neighbours."),
    sdk::Real("stiffness", "N/m", 100.0, {1e-9, 1e12}, "Spring constant of every spring.",
              CHOREO_PARAM_LIVE),
    sdk::Real("damping", "N*s/m", 0.1, {0.0, 1e9}, "Damping along every spring.",
              CHOREO_PARAM_LIVE),
    sdk::Vec3("start", "m", "(0, 0, 1)", sdk::kAnyReal, "Position of the first mass."),
    sdk::Vec3("direction", "1", "(1, 0, 0)", sdk::kAnyReal,
              "Direction in which the chain is laid out (normalised; must be non-zero)."),
    sdk::RealList("pinned", "1", "[]", {0, 1e7}, "Indices of masses held fixed in space."),
    sdk::Bool("ground_contact", true,
              "Collide the masses with the planes of the geometry service (the ground)."),
};
}  // namespace choreo::particles

using namespace choreo;
CHOREO_PLUGIN("choreo.particles", "1.0.0",
              sdk::MakeFactory<particles::SpringChain>(
                  "spring_chain", particles::kChainParams,
                  "Point masses joined by damped springs: the kernel's reference simulator"));
