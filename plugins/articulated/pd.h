// choreo.articulated.pd: joint-space PD control of any character simulator (articulated or
// mujoco) through its additive "torque" slot: tau = kp·(q* ⊖ q) − kd·v, with the quaternion
// error of ball joints taken on the manifold. The root's velocities get no torque.
#pragma once

#include <vector>

#include "choreo/sdk/character_interface.h"
#include "choreo/sdk/controller.h"
#include "choreo/sdk/settings.h"

namespace choreo::articulated {

/// The parameters of choreo.articulated.pd (Fields() names, bounds and docs; defaults are the
/// initialisers).
struct PdSettings {
  sdk::ObjectRef target;        ///< the character simulator driven (required)
  double kp = 500.0;            ///< N·m/rad, every actuated velocity
  double kd = 20.0;             ///< N·m·s/rad
  std::vector<double> kp_list;  ///< per velocity (nv; empty = kp everywhere)
  std::vector<double> kd_list;  ///< per velocity (nv; empty = kd everywhere)
  std::vector<double> targets;  ///< q* (nq; empty = hold the pose at the first step)

  /// The field table of the `pd` factory.
  static sdk::FieldList<PdSettings> Fields();
};

class PdController final : public sdk::Controller {
 public:
  using Settings = PdSettings;
  /// Checks what the schema cannot: the target is a character, the lists fit its nv and nq.
  PdController(const PdSettings& settings, sdk::Host& host);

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
