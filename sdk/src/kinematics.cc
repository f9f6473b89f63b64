// The double instantiations of kinematics.h, compiled once into the SDK library.
#include "choreo/sdk/kinematics.h"

namespace choreo::sdk {

template void ForwardKinematics<double>(const CharacterModel&, const double*, Kinematics<double>&);
template void BodyVelocities<double>(const CharacterModel&, const Kinematics<double>&,
                                     const double*, std::vector<BodyVelocity<double>>&);
template Vector3T<double> CenterOfMass<double>(const CharacterModel&, const Kinematics<double>&);
template Vector3T<double> LinearMomentum<double>(const CharacterModel&, const Kinematics<double>&,
                                             const std::vector<BodyVelocity<double>>&);
template Vector3T<double> AngularMomentum<double>(const CharacterModel&, const Kinematics<double>&,
                                              const std::vector<BodyVelocity<double>>&);
template void PointJacobian<double>(const CharacterModel&, const Kinematics<double>&, int,
                                    const Eigen::Vector3d&,
                                    Eigen::Matrix<double, 3, Eigen::Dynamic>&);
template void BodyJacobian<double>(const CharacterModel&, const Kinematics<double>&, int,
                                   Eigen::Matrix<double, 6, Eigen::Dynamic>&);

MomentumSummary ComputeMomentum(const CharacterModel& model, const double* q, const double* v) {
  Kinematics<double> kin;
  ForwardKinematics(model, q, kin);
  std::vector<BodyVelocity<double>> vel;
  BodyVelocities(model, kin, v, vel);
  MomentumSummary out;
  out.center_of_mass = CenterOfMass(model, kin);
  out.linear = LinearMomentum(model, kin, vel);
  out.angular = AngularMomentum(model, kin, vel);
  return out;
}

}  // namespace choreo::sdk
