// Forces at a hypothetical state (force_source.h).
#include "choreo/sdk/force_source.h"

namespace choreo::sdk {

ForceSourceAbility::~ForceSourceAbility() = default;

void AddGeneralizedForce(const CharacterModel& model, const double* q,
                         std::span<const ExternalForce<double>> forces,
                         DynamicsWorkspace<double>& ws, double* out) {
  if (forces.empty()) return;
  // inverse dynamics at rest without gravity is −Σ Jᵀf: the joint forces that cancel the loads
  thread_local std::vector<double> tau;
  tau.resize(static_cast<size_t>(model.nv));
  InverseDynamics<double>(model, q, nullptr, nullptr, Eigen::Vector3d::Zero(), forces, ws,
                          tau.data());
  for (int i = 0; i < model.nv; ++i) out[i] -= tau[static_cast<size_t>(i)];
}

}  // namespace choreo::sdk
