// choreo.articulated.pd: joint-space PD control of any character simulator (articulated or
// mujoco) through its additive "torque" slot: tau = kp·(q* ⊖ q) + kd·(v* − v), with the
// quaternion error of ball joints taken on the manifold. The target q* is fixed (v* = 0) or, with
// `motion`, the motion sampled at the world time, v* its manifold velocity there. The root's
// velocities get no torque; with root = track a stiff PD on them pushes the root along the
// target through the character's "root_force" slot (a hand of god: no physical force does that).
#pragma once

#include <string>
#include <vector>

#include "choreo/sdk/character_interface.h"
#include "choreo/sdk/controller.h"
#include "choreo/sdk/motion.h"
#include "choreo/sdk/settings.h"

namespace choreo::articulated {

/// Past a target motion's last frame.
enum class PdMotionEnd : int { kLoop, kHold };
/// What happens to the root's velocities, which carry no joint torque.
enum class PdRoot : int {
  kFree,   ///< nothing: the character balances (or falls) on its own
  kTrack,  ///< a PD on the root too, through the target's "root_force" slot
};

/// The parameters of choreo.articulated.pd (Fields() names, bounds and docs; defaults are the
/// initialisers).
struct PdSettings {
  sdk::ObjectRef target;        ///< the character simulator driven (required)
  double kp = 500.0;            ///< N·m/rad, every actuated velocity
  double kd = 20.0;             ///< N·m·s/rad
  std::vector<double> kp_list;  ///< per velocity (nv; empty = kp everywhere)
  std::vector<double> kd_list;  ///< per velocity (nv; empty = kd everywhere)
  std::vector<double> targets;  ///< q* (nq; empty = hold the pose at the first step)
  sdk::MotionPtr motion;        ///< q*(t) follows it (null = the fixed targets)
  PdMotionEnd motion_end = PdMotionEnd::kLoop;
  PdRoot root = PdRoot::kFree;
  double root_kp = 2e4;  ///< N/m on the root's translations, N·m/rad on its rotations
  double root_kd = 2e3;  ///< N·s/m, N·m·s/rad

  /// The field table of the `pd` factory.
  static sdk::FieldList<PdSettings> Fields();
};

class PdController final : public sdk::Controller {
 public:
  using Settings = PdSettings;
  /// Checks what the schema cannot: the target is a character, the lists fit its nv and nq, the
  /// motion's coordinates are the character's.
  PdController(const PdSettings& settings, sdk::Host& host);

  sdk::StateLayout Layout() const override;
  void InitState(sdk::StateView state) const override;
  sdk::Status Prepare(sdk::PrepareContext& scene) override;
  void Compute(const sdk::StepContext& ctx, sdk::StateView state,
               sdk::CommandView commands) override;
  void DescribeInterface(sdk::Interface& out) override;
  sdk::Status SetLiveParam(std::string_view name, const sdk::Value& value) override;

  /// The target at world time t from the motion: q* (nq) and v* (nv); false without a motion.
  bool MotionTarget(double t, double* out_q, double* out_v) const;

 private:
  void ComputeGains();
  void UseMotion(const sdk::Motion& motion);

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
  // the target motion, its velocities (frames × nv) and the target velocity now (scratch, nv)
  PdSettings settings_;
  sdk::Motion motion_;
  std::vector<double> motion_v_;
  std::vector<double> v_target_;
  // root tracking: the root's velocities, their gains after the stability clamp, the slot
  std::vector<int> root_velocities_;
  std::vector<double> root_kp_eff_, root_kd_eff_;
  sdk::CommandBinding root_binding_;
};

}  // namespace choreo::articulated
