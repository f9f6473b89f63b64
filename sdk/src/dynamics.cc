// The double instantiations of dynamics.h, compiled once into the SDK library.
#include "choreo/sdk/dynamics_impl.h"

namespace choreo::sdk {

template void MassMatrix<double>(const CharacterModel&, const double*, DynamicsWorkspace<double>&,
                                 MatrixXT<double>&);
template MatrixXT<double> MassMatrix<double>(const CharacterModel&, const double*);
template void InverseDynamics<double>(const CharacterModel&, const double*, const double*,
                                      const double*, const Eigen::Vector3d&,
                                      std::span<const ExternalForce<double>>,
                                      DynamicsWorkspace<double>&, double*);
template VectorXT<double> InverseDynamics<double>(const CharacterModel&, const double*,
                                                  const double*, const double*,
                                                  const Eigen::Vector3d&,
                                                  std::span<const ExternalForce<double>>);
template void BiasForces<double>(const CharacterModel&, const double*, const double*,
                                 const Eigen::Vector3d&, DynamicsWorkspace<double>&, double*);
template VectorXT<double> BiasForces<double>(const CharacterModel&, const double*, const double*,
                                             const Eigen::Vector3d&);
template void GeneralizedGravity<double>(const CharacterModel&, const double*,
                                         const Eigen::Vector3d&, DynamicsWorkspace<double>&,
                                         double*);
template VectorXT<double> GeneralizedGravity<double>(const CharacterModel&, const double*,
                                                     const Eigen::Vector3d&);
template void CentroidalMomentumMatrix<double>(const CharacterModel&, const double*,
                                               DynamicsWorkspace<double>&, Matrix6XT<double>&);
template Matrix6XT<double> CentroidalMomentumMatrix<double>(const CharacterModel&, const double*);
template VectorXT<double> EffectiveInertias<double>(const CharacterModel&, const double*);

}  // namespace choreo::sdk
