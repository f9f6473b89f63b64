// Reference systems the conformance kit measures plugins against, registered in-process as the
// builtin plugin "choreo.conformance":
//   choreo.conformance.oscillator        x'' = −ω²x (analytic solution, sparse Jacobian)
//   choreo.conformance.symplectic_euler  the kit's own integrator, so simulator checks do not
//                                        depend on any other plugin being installed
#pragma once

#include "choreo/core/plugin_registry.h"

namespace choreo::conformance {

/// Registers the reference systems with `registry` (idempotent).
void RegisterReferenceSystems(core::PluginRegistry& registry);

inline constexpr const char* kOscillatorId = "choreo.conformance.oscillator";
inline constexpr const char* kKitIntegratorId = "choreo.conformance.symplectic_euler";

}  // namespace choreo::conformance
