// choreo.antagonistic.pd: the PD baseline of the antagonistic actuator on the same DOFs (digest
// 002 §2.1, §2.6, §2.9): τ = k_s(θ_d − θ) − k_d θ̇ per DOF. The set point θ_d is given, or
// compensated once for the asked angle at the start (θ_d = θ* − E(θ*)/k_s, §2.9); raising k_s
// afterwards pulls the limb to θ_d, not to θ* (CT-05's "exactly the wrong effect"). The probe
// `antagonistic_gains` is the exact twin (k_L, k_H) of each setting (eq. 16).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "actuator.h"

namespace choreo::antagonistic {

/// The parameters of choreo.antagonistic.pd (defaults are the initialisers).
struct PdSettings {
  sdk::ObjectRef target;
  std::string joints;
  std::vector<double> angle;             ///< θ* the set point is compensated for ([] = start)
  std::vector<double> set_point;         ///< θ_d per DOF ([] = from angle and compensation)
  std::vector<double> stiffness{100.0};  ///< k_s per DOF, N·m/rad
  Compensation compensation = Compensation::kGravity;  ///< none or gravity (all = gravity here)
  DampingMode damping_mode = DampingMode::kPaper;
  double damping = 0.1;
  std::vector<double> low_set_point, high_set_point;  ///< for the map to (k_L, k_H) only

  static sdk::FieldList<PdSettings> Fields();
};

class PdController final : public sdk::Controller {
 public:
  using Settings = PdSettings;
  PdController(const PdSettings& settings, sdk::Host& host);

  sdk::StateLayout Layout() const override;
  void InitState(sdk::StateView state) const override;
  sdk::Status Prepare(sdk::PrepareContext& scene) override;
  void Compute(const sdk::StepContext& ctx, sdk::StateView state,
               sdk::CommandView commands) override;
  void DescribeInterface(sdk::Interface& out) override;
  sdk::Status SetLiveParam(std::string_view name, const sdk::Value& value) override;

 private:
  enum Slot : int { kSetPoint, kStiffness, kDamper, kTorque, kPerDof };
  double DamperOf(double k, size_t d) const;

  PdSettings settings_;
  sdk::Host* host_ = nullptr;
  const sdk::CharacterModel* model_ = nullptr;
  std::unique_ptr<DofMap> dofs_;
  std::vector<double> angle_, set_point_, stiffness_;
  bool pending_stiffness_ = false;
  uint32_t target_index_ = 0;
  sdk::CommandBinding binding_;
  Eigen::Vector3d gravity_{0.0, 0.0, -9.81};
  std::vector<double> q_, theta_, theta_dot_, load_, e_, torque_;
  sdk::MatrixXT<double> mass_;
  std::string who_;
};

}  // namespace choreo::antagonistic
