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
                 "Target coordinates q* (nq values; [] = hold the pose at the first step)."),
      sdk::MotionField("motion", &S::motion,
                       "The target motion q*(t), sampled at the world time, its manifold velocity "
                       "the target v*: a choreo.Motion (choreo.read_bvh(path, scale=...)) or the "
                       "path of a BVH file in centimetres, Y up (\"\" = the fixed 'targets')."),
      sdk::EnumField("motion_end", &S::motion_end, "loop|hold",
                     "Past the motion's last frame: start again at the first one, or hold the "
                     "last."),
      sdk::EnumField("root", &S::root, "free|track",
                     "The root's velocities: free (no force: the character balances or falls), or "
                     "tracked by a PD through the target's 'root_force' slot (a hand of god)."),
      sdk::Field("root_kp", &S::root_kp, "N/m", {0.0, 1e9},
                 "Root tracking stiffness (N/m on translations, N*m/rad on rotations)."),
      sdk::Field("root_kd", &S::root_kd, "N*s/m", {0.0, 1e9},
                 "Root tracking damping (N*s/m on translations, N*m*s/rad on rotations)."));
}

PdController::PdController(const PdSettings& settings, sdk::Host& host)
    : target_(settings.target),
      host_(&host),
      kp_(settings.kp),
      kd_(settings.kd),
      kp_list_(settings.kp_list),
      kd_list_(settings.kd_list),
      settings_(settings) {
  model_ = &sdk::TargetCharacter(host, target_, "this controller");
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
                     " values; character '" + model_->name + "' has " + std::to_string(model_->nq) +
                     " coordinates ([] = hold the start pose)");
  }
  initial_target_ = given;
  unactuated_ = model_->UnactuatedVelocities();
  for (size_t i = 0; i < nv; ++i) {
    if (unactuated_[i]) root_velocities_.push_back(static_cast<int>(i));
  }
  error_.assign(nv, 0.0);
  v_target_.assign(nv, 0.0);
  ComputeGains();
  if (settings.motion) UseMotion(*settings.motion);
}

void PdController::UseMotion(const sdk::Motion& motion) {
  const std::string name = motion.Describe();
  if (!motion.model || motion.frame_count() == 0) {
    throw sdk::Error("parameter 'motion' = '" + name + "' has no frames");
  }
  // Euler or quaternion joints, whichever the character has
  auto on = sdk::MotionOnModel(motion, std::make_shared<const sdk::CharacterModel>(*model_));
  if (!on.ok()) {
    throw sdk::Error("parameter 'motion' = '" + name + "' does not fit character '" + target_.name +
                     "' (model '" + model_->name + "') that PD controller '" +
                     (host_ ? host_->Name() : std::string("pd")) +
                     "' drives: " + on.status().message() +
                     "\nhint: read the motion at the scale the character was built at "
                     "(choreo.read_bvh(path, scale=...))");
  }
  motion_ = std::move(on).value();
  motion_v_ = sdk::Velocities(motion_);
}

bool PdController::MotionTarget(double t, double* out_q, double* out_v) const {
  const size_t n = motion_.frame_count();
  if (n == 0) return false;
  const size_t nv = static_cast<size_t>(model_->nv);
  // in frames, snapped to a whole frame within 1e-9 (world time is a multiple of dt)
  double f = t * motion_.fps;
  const double whole = std::round(f);
  if (std::abs(f - whole) <= 1e-9 * std::max(1.0, std::abs(f))) f = whole;
  const double last = static_cast<double>(n - 1);
  bool outside = false;
  if (settings_.motion_end == PdMotionEnd::kLoop && last > 0.0) {
    f -= std::floor(f / last) * last;
    if (f >= last) f -= last;
    f = std::max(f, 0.0);
  } else {
    outside = f < 0.0 || f > last;
    f = std::clamp(f, 0.0, last);
  }
  motion_.Sample(f / motion_.fps, out_q);
  if (outside || n == 1) {
    std::fill(out_v, out_v + nv, 0.0);
    return true;
  }
  // the frames' velocities, interpolated linearly between the two frames around f
  const size_t i0 = std::min(static_cast<size_t>(f), n - 2);
  const double s = f - static_cast<double>(i0);
  const double* v0 = motion_v_.data() + i0 * nv;
  const double* v1 = v0 + nv;
  for (size_t i = 0; i < nv; ++i) out_v[i] = (1.0 - s) * v0[i] + s * v1[i];
  return true;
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
  // the root's tracking gains, under the same bound
  root_kp_eff_.clear();
  root_kd_eff_.clear();
  for (int i : root_velocities_) {
    double kp = settings_.root_kp, kd = settings_.root_kd;
    if (dt > 0.0) {
      const double I = inertia[i];
      kp = std::min(kp, sdk::StableStiffness(I, dt));
      kd = std::min(kd, sdk::StableDamping(I, dt));
    }
    root_kp_eff_.push_back(kp);
    root_kd_eff_.push_back(kd);
  }
  if (clamped > 0 && host_) {
    // lowering the defaults is routine (light distal joints); lowering gains the scene gave is
    // a change of what the user asked for, so it is a warning
    const PdSettings defaults;
    const bool given =
        !kp_list_.empty() || !kd_list_.empty() || kp_ != defaults.kp || kd_ != defaults.kd;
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
  if (settings_.root == PdRoot::kTrack) {
    auto root = scene.BindCommand(target_, "root_force");
    if (!root.ok()) {
      return sdk::Status::Error("parameter 'root' = 'track' needs a 'root_force' slot on '" +
                                target_.name + "': " + root.status().message());
    }
    root_binding_ = root.value();
    if (root_binding_.size != static_cast<int32_t>(root_velocities_.size())) {
      return sdk::Status::Error("parameter 'root' = 'track': the 'root_force' slot of '" +
                                target_.name + "' has " + std::to_string(root_binding_.size) +
                                " values; its model has " +
                                std::to_string(root_velocities_.size()) + " root velocities");
    }
  }
  return sdk::Status::Ok();
}

void PdController::Compute(const sdk::StepContext& ctx, sdk::StateView state,
                           sdk::CommandView commands) {
  const sdk::ConstStateView body = ctx.world->StateOf(target_index_);
  const size_t nq = static_cast<size_t>(model_->nq);
  if (MotionTarget(ctx.time, state.aux.data(), v_target_.data())) {
    // the motion's pose at the start of this step is the target (kept in the state, so the
    // probe 'target' shows it)
    state.aux[nq] = 1.0;
  } else if (state.aux[nq] == 0.0) {
    // hold the pose the character starts in (after any set_q before the run)
    std::copy(body.q.begin(), body.q.end(), state.aux.begin());
    state.aux[nq] = 1.0;
  }
  std::span<double> tau = commands[binding_];
  model_->Difference(body.q.data(), state.aux.data(), 1.0, error_.data());
  for (size_t i = 0; i < error_.size(); ++i) {
    tau[i] += kp_eff_[i] * error_[i] + kd_eff_[i] * (v_target_[i] - body.v[i]);
  }
  if (root_binding_.bound()) {
    std::span<double> force = commands[root_binding_];
    for (size_t k = 0; k < root_velocities_.size(); ++k) {
      const size_t i = static_cast<size_t>(root_velocities_[k]);
      force[k] += root_kp_eff_[k] * error_[i] + root_kd_eff_[k] * (v_target_[i] - body.v[i]);
    }
  }
}

void PdController::DescribeInterface(sdk::Interface& out) {
  out.probes.push_back({"target", "The target coordinates q* (nq).",
                        [](sdk::ConstStateView s, sdk::ProbeValue& v) {
                          v.data.assign(s.aux.begin(), s.aux.end() - 1);
                          v.shape = {static_cast<int64_t>(v.data.size())};
                        },
                        false});
  out.probes.push_back(
      {"gains", "The gains in use per velocity (nv × 2: kp, kd), after the stability clamp.",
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
  out.actions.push_back({"set_target",
                         "Sets the target coordinates q* (nq values); with a motion, the next "
                         "step's motion pose replaces them.",
                         [m](sdk::StateView s, std::span<const double> a) {
                           if (a.size() != static_cast<size_t>(m->nq)) {
                             return sdk::Status::Error("set_target of a PD controller on '" +
                                                       m->name + "' needs " +
                                                       std::to_string(m->nq) + " values, got " +
                                                       std::to_string(a.size()));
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
