// choreo.articulated.pd (see pd.h).
#include "pd.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "choreo/sdk/dynamics.h"

namespace choreo::articulated {

sdk::FieldList<PdSettings> PdSettings::Fields() {
  using S = PdSettings;
  return sdk::Fields<S>(
      sdk::Field("target", &S::target, "simulator",
                 "The character simulator whose 'torque' slot this drives (added earlier)."),
      sdk::Field("kp", &S::kp, "N*m/rad", {0.0, 1e9},
                 "Proportional gain of every actuated velocity.", CHOREO_PARAM_LIVE),
      sdk::Field("kd", &S::kd, "N*m*s/rad", {0.0, 1e9},
                 "Derivative gain of every actuated velocity.", CHOREO_PARAM_LIVE),
      sdk::Field("kp_list", &S::kp_list, "N*m/rad", {0.0, 1e9},
                 "Per-velocity proportional gains (nv values; [] = kp everywhere)."),
      sdk::Field("kd_list", &S::kd_list, "N*m*s/rad", {0.0, 1e9},
                 "Per-velocity derivative gains (nv values; [] = kd everywhere)."),
      sdk::Field("targets", &S::targets, "1", sdk::kAnyReal,
                 "Target coordinates q* (nq values; [] = hold the pose at the first step)."));
}

PdController::PdController(const PdSettings& settings, sdk::Host& host)
    : target_(settings.target),
      host_(&host),
      kp_(settings.kp),
      kd_(settings.kd),
      kp_list_(settings.kp_list),
      kd_list_(settings.kd_list) {
  sdk::Object* object = host.Lookup(target_);
  sdk::CharacterAbility* character = object ? object->As<sdk::CharacterAbility>() : nullptr;
  if (!character) {
    throw sdk::Error("parameter 'target' = '" + target_.name +
                     "' is not a character simulator added before this controller (allowed: "
                     "choreo.articulated.character or choreo.mujoco.character)");
  }
  model_ = &character->Model();
  const size_t nv = static_cast<size_t>(model_->nv);
  for (const auto* list : {&kp_list_, &kd_list_}) {
    if (!list->empty() && list->size() != nv) {
      throw sdk::Error(std::string("parameter '") + (list == &kp_list_ ? "kp_list" : "kd_list") +
                       "' has " + std::to_string(list->size()) + " values; character '" +
                       model_->name + "' has " + std::to_string(nv) +
                       " velocities ([] = the uniform gain)");
    }
  }
  const std::vector<double>& given = settings.targets;
  if (!given.empty() && given.size() != static_cast<size_t>(model_->nq)) {
    throw sdk::Error("parameter 'targets' has " + std::to_string(given.size()) +
                     " values; character '" + model_->name + "' has " +
                     std::to_string(model_->nq) + " coordinates ([] = hold the start pose)");
  }
  initial_target_ = given;
  unactuated_ = model_->UnactuatedVelocities();
  error_.assign(nv, 0.0);
  ComputeGains();
}

void PdController::ComputeGains() {
  // An explicit step stays stable for kp·dt² ≤ I/4 and kd·dt ≤ I/2, where I = 1/(H⁻¹)_ii is the
  // inertia a torque at velocity i meets with every other joint free; light distal joints
  // (forearm twist, wrists) would otherwise blow up at uniform gains.
  const size_t nv = static_cast<size_t>(model_->nv);
  const Eigen::VectorXd q0 = model_->NeutralQ();
  const Eigen::VectorXd inertia = sdk::EffectiveInertias(*model_, q0.data());
  const double dt = host_ ? host_->TimeStep() : 0.0;
  kp_eff_.assign(nv, 0.0);
  kd_eff_.assign(nv, 0.0);
  int clamped = 0;
  for (size_t i = 0; i < nv; ++i) {
    double kp = kp_list_.empty() ? kp_ : kp_list_[i];
    double kd = kd_list_.empty() ? kd_ : kd_list_[i];
    if (dt > 0.0 && !unactuated_[i]) {
      const double I = inertia[static_cast<Eigen::Index>(i)];
      const double kp_max = sdk::StableStiffness(I, dt), kd_max = sdk::StableDamping(I, dt);
      if (kp > kp_max || kd > kd_max) ++clamped;
      kp = std::min(kp, kp_max);
      kd = std::min(kd, kd_max);
    }
    kp_eff_[i] = unactuated_[i] ? 0.0 : kp;
    kd_eff_[i] = unactuated_[i] ? 0.0 : kd;
  }
  if (clamped > 0 && host_) {
    // lowering the defaults is routine (light distal joints); lowering gains the scene gave is
    // a change of what the user asked for, so it is a warning
    const PdSettings defaults;
    const bool given = !kp_list_.empty() || !kd_list_.empty() || kp_ != defaults.kp ||
                       kd_ != defaults.kd;
    host_->Log(given ? sdk::LogLevel::kWarning : sdk::LogLevel::kInfo,
               std::to_string(clamped) + " velocities have their " +
                   (given ? "given " : "default ") +
                   "gains lowered to kp <= I/(4 dt^2), kd <= I/(2 dt), where I = 1/(H^-1)_ii, for "
                   "a stable step (probe 'gains' lists them)");
  }
}

// aux: q* (nq), then 1 once q* is set (0 = take the character's pose at the first step)
sdk::StateLayout PdController::Layout() const { return {0, 0, model_->nq + 1}; }

void PdController::InitState(sdk::StateView state) const {
  // the targets live in the state so snapshots and set_target survive restores
  std::fill(state.aux.begin(), state.aux.end(), 0.0);
  if (!initial_target_.empty()) {
    std::copy(initial_target_.begin(), initial_target_.end(), state.aux.begin());
    state.aux[static_cast<size_t>(model_->nq)] = 1.0;
  }
}

sdk::Status PdController::Prepare(sdk::PrepareContext& scene) {
  auto binding = scene.BindCommand(target_, "torque");
  if (!binding.ok()) return binding.status();
  binding_ = binding.value();
  auto index = scene.IndexOf(target_);
  if (!index.ok()) return index.status();
  target_index_ = index.value();
  return sdk::Status::Ok();
}

void PdController::Compute(const sdk::StepContext& ctx, sdk::StateView state,
                           sdk::CommandView commands) {
  const sdk::ConstStateView body = ctx.world->StateOf(target_index_);
  const size_t nq = static_cast<size_t>(model_->nq);
  if (state.aux[nq] == 0.0) {
    // hold the pose the character starts in (after any set_q before the run)
    std::copy(body.q.begin(), body.q.end(), state.aux.begin());
    state.aux[nq] = 1.0;
  }
  std::span<double> tau = commands[binding_];
  model_->Difference(body.q.data(), state.aux.data(), 1.0, error_.data());
  for (size_t i = 0; i < error_.size(); ++i) {
    tau[i] += kp_eff_[i] * error_[i] - kd_eff_[i] * body.v[i];
  }
}

void PdController::DescribeInterface(sdk::Interface& out) {
  out.probes.push_back({"target", "The target coordinates q* (nq).",
                        [](sdk::ConstStateView s, sdk::ProbeValue& v) {
                          v.data.assign(s.aux.begin(), s.aux.end() - 1);
                          v.shape = {static_cast<int64_t>(v.data.size())};
                        },
                        false});
  out.probes.push_back({"gains", "The gains in use per velocity (nv × 2: kp, kd), after the stability clamp.",
                        [this](sdk::ConstStateView, sdk::ProbeValue& v) {
                          v.data.clear();
                          for (size_t i = 0; i < kp_eff_.size(); ++i) {
                            v.data.push_back(kp_eff_[i]);
                            v.data.push_back(kd_eff_[i]);
                          }
                          v.shape = {static_cast<int64_t>(kp_eff_.size()), 2};
                        },
                        false});
  const sdk::CharacterModel* m = model_;
  out.actions.push_back({"set_target", "Sets the target coordinates q* (nq values).",
                         [m](sdk::StateView s, std::span<const double> a) {
                           if (a.size() != static_cast<size_t>(m->nq)) {
                             return sdk::Status::Error("set_target of a PD controller on '" + m->name +
                                                       "' needs " + std::to_string(m->nq) +
                                                       " values, got " + std::to_string(a.size()));
                           }
                           std::copy(a.begin(), a.end(), s.aux.begin());
                           m->NormalizeQuaternions(s.aux.data());
                           s.aux[static_cast<size_t>(m->nq)] = 1.0;
                           return sdk::Status::Ok();
                         }});
}

sdk::Status PdController::SetLiveParam(std::string_view name, const sdk::Value& value) {
  if (name == "kp") {
    kp_ = std::get<double>(value);
  } else if (name == "kd") {
    kd_ = std::get<double>(value);
  } else {
    return sdk::Status::Error("parameter '" + std::string(name) + "' cannot change while running");
  }
  ComputeGains();
  return sdk::Status::Ok();
}

}  // namespace choreo::articulated
