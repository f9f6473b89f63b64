// ABI glue of choreo.integrators.
#include "choreo/sdk/plugin.h"
#include "integrators.h"

namespace choreo::integrators {
constexpr sdk::ParamSpec kImplicitParams[] = {
    sdk::Int("newton_iterations", 8, {1, 100}, "Newton iterations per step at most."),
    sdk::Real("tolerance", "m/s", 1e-12, {0.0, 1.0},
              "Stop iterating when every velocity residual is below this."),
    sdk::Int("max_fd_size", 64, {1, 4096},
             "Largest system (velocities) solved with a finite-difference Jacobian when the "
             "simulator offers none."),
};
}  // namespace choreo::integrators

using namespace choreo;
CHOREO_PLUGIN("choreo.integrators", "1.0.0",
              sdk::MakeFactory<integrators::ExplicitEuler>(
                  "explicit_euler", "Forward Euler on (q, v): first order, not symplectic"),
              sdk::MakeFactory<integrators::SemiImplicitEuler>(
                  "semi_implicit_euler", "Symplectic Euler: velocity first, then position"),
              sdk::MakeFactory<integrators::VelocityVerlet>(
                  "velocity_verlet", "Kick-drift-kick velocity Verlet: second order, symplectic"),
              sdk::MakeFactory<integrators::Rk4>("rk4", "Classical fourth-order Runge-Kutta"),
              sdk::MakeFactory<integrators::ImplicitEuler>(
                  "implicit_euler", integrators::kImplicitParams,
                  "Backward Euler with Newton iterations on the simulator's sparse Jacobian"));
