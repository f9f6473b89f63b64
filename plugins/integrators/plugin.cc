// ABI glue of choreo.integrators. Implicit Euler's parameters are ImplicitEulerSettings.
#include "choreo/sdk/plugin.h"
#include "integrators.h"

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
                  "implicit_euler",
                  "Backward Euler with Newton iterations on the simulator's sparse Jacobian"));
