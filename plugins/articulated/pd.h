// choreo.articulated.pd: joint-space PD control of any character simulator (articulated or
// mujoco) through its additive "torque" slot: tau = kp·(q* ⊖ q) − kd·v, with the quaternion
// error of ball joints taken on the manifold. The root's velocities get no torque.
#pragma once

#include <vector>

#include "choreo/sdk/character_interface.h"
#include "choreo/sdk/controller.h"

namespace choreo::articulated {

class PdController final : public sdk::Controller {
 public:
  PdController(const sdk::Params& params, sdk::Host& host);

  sdk::StateLayout Layout() const override;
  void InitState(sdk::StateView state) const override;
  sdk::Status Prepare(sdk::PrepareContext& scene) override;
  void Compute(const sdk::StepContext& ctx, sdk::StateView state,
               sdk::CommandView commands) override;
  void DescribeInterface(sdk::Interface& out) override;
  sdk::Status SetLiveParam(std::string_view name, const sdk::Value& value) override;

 private:
  void ComputeGains();

  sdk::ObjectRef target_;
  const sdk::CharacterModel* model_ = nullptr;
  sdk::Host* host_ = nullptr;
  double kp_ = 0.0, kd_ = 0.0;
  std::vector<double> kp_list_, kd_list_;  // per velocity, as given ([] = uniform)
  std::vector<double> initial_target_;     // nq
  std::vector<double> kp_eff_, kd_eff_;    // per velocity, after the stability clamp
  std::vector<bool> unactuated_;
  uint32_t target_index_ = 0;
  sdk::CommandBinding binding_;
  std::vector<double> error_;  // scratch (nv)
};

}  // namespace choreo::articulated
