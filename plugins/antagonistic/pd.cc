// choreo.antagonistic.pd (see pd.h).
#include "pd.h"

#include <algorithm>
#include <cmath>

namespace choreo::antagonistic {

sdk::FieldList<PdSettings> PdSettings::Fields() {
  using S = PdSettings;
  return sdk::Fields<S>(
      sdk::Field("target", &S::target, "simulator",
                 "The character simulator whose 'torque' slot the PD drives."),
      sdk::Field("joints", &S::joints,
                 "The DOFs driven, named as for choreo.antagonistic.actuator (\"\" = every scalar "
                 "DOF but the root's)."),
      sdk::Field("angle", &S::angle, "rad", sdk::kAnyReal,
                 "The angle the set point is compensated for at the start (one value = every "
                 "DOF; [] = the start pose)."),
      sdk::Field("set_point", &S::set_point, "rad", sdk::kAnyReal,
                 "theta_d per DOF ([] = angle - E(angle)/k_s with the start stiffness, or the "
                 "angle itself with compensation = none)."),
      sdk::Field("stiffness", &S::stiffness, "N*m/rad", {0.0, 1e12},
                 "k_s per DOF (one value = every DOF); changed live, the set point stays.",
                 CHOREO_PARAM_LIVE),
      sdk::EnumField("compensation", &S::compensation, "none|gravity|all",
                     "What the start set point is offset for (all counts gravity only here)."),
      sdk::EnumField("damping_mode", &S::damping_mode, "paper|ratio|zeta|absolute",
                     "As for choreo.antagonistic.actuator, with K = k_s."),
      sdk::Field("damping", &S::damping, "1", {0.0, 1e9}, "The damping_mode's number."),
      sdk::Field("low_set_point", &S::low_set_point, "rad", sdk::kAnyReal,
                 "theta_L per DOF for the probe 'antagonistic_gains' ([] = lower limit - 0.5)."),
      sdk::Field("high_set_point", &S::high_set_point, "rad", sdk::kAnyReal,
                 "theta_H per DOF for the probe 'antagonistic_gains' ([] = upper limit + 0.5)."));
}

PdController::PdController(const PdSettings& settings, sdk::Host& host)
    : settings_(settings), host_(&host) {
  who_ = "antagonistic PD '" + host.Name() + "'";
  model_ = &sdk::TargetCharacter(host, settings.target, "this controller");
  dofs_ = std::make_unique<DofMap>(*model_, settings.joints, who_);
  const size_t n = dofs_->size();
  ApplySetPoints(*dofs_, settings.low_set_point, settings.high_set_point, who_);
  stiffness_ = PerDof(settings.stiffness, n, who_, "stiffness", 100.0);
  if (!settings.angle.empty()) angle_ = PerDof(settings.angle, n, who_, "angle", 0.0);
  if (!settings.set_point.empty())
    set_point_ = PerDof(settings.set_point, n, who_, "set_point", 0.0);
  q_.assign(static_cast<size_t>(model_->nq), 0.0);
  load_.assign(static_cast<size_t>(model_->nv), 0.0);
  theta_.assign(n, 0.0), theta_dot_.assign(n, 0.0), e_.assign(n, 0.0), torque_.assign(n, 0.0);
  const glm::dvec3 g = host.Gravity();
  gravity_ = {g.x, g.y, g.z};
}

sdk::StateLayout PdController::Layout() const {
  return {0, 0, static_cast<int32_t>(kPerDof * dofs_->size() + 1)};
}

void PdController::InitState(sdk::StateView state) const {
  std::fill(state.aux.begin(), state.aux.end(), 0.0);
}

sdk::Status PdController::Prepare(sdk::PrepareContext& scene) {
  auto binding = scene.BindCommand(settings_.target, "torque");
  if (!binding.ok()) return binding.status();
  binding_ = binding.value();
  auto index = scene.IndexOf(settings_.target);
  if (!index.ok()) return index.status();
  target_index_ = index.value();
  if (settings_.damping_mode == DampingMode::kZeta) {
    const Eigen::VectorXd q0 = model_->NeutralQ();
    mass_ = sdk::MassMatrix<double>(*model_, q0.data());
  }
  return sdk::Status::Ok();
}

double PdController::DamperOf(double k, size_t d) const {
  const int v = dofs_->dofs()[d].v;
  const double inertia = mass_.rows() > v ? mass_(v, v) : 0.0;  // the zeta mode's only
  return DamperGain(settings_.damping_mode, settings_.damping, k, inertia);
}

void PdController::Compute(const sdk::StepContext& ctx, sdk::StateView state,
                           sdk::CommandView commands) {
  const sdk::ConstStateView body = ctx.world->StateOf(target_index_);
  const size_t n = dofs_->size();
  double* aux = state.aux.data();
  dofs_->Angles(body.q.data(), body.v.data(), theta_.data(), theta_dot_.data());
  if (aux[kPerDof * n] == 0.0) {
    aux[kPerDof * n] = 1.0;
    // θ_d: given, or compensated once for θ* at the start stiffness (§2.9)
    std::copy(body.q.begin(), body.q.end(), q_.begin());
    for (size_t d = 0; d < n; ++d) e_[d] = angle_.empty() ? theta_[d] : angle_[d];
    if (set_point_.empty() && settings_.compensation != Compensation::kNone) {
      dofs_->SetAngles(e_.data(), q_.data());
      sdk::VectorXT<double> g = sdk::GeneralizedGravity<double>(*model_, q_.data(), gravity_);
      for (size_t i = 0; i < load_.size(); ++i) load_[i] = -g[static_cast<Eigen::Index>(i)];
      std::vector<double> external(n, 0.0);
      dofs_->LoadsOnDofs(q_.data(), load_.data(), external.data());
      for (size_t d = 0; d < n; ++d) e_[d] -= external[d] / stiffness_[d];
    }
    for (size_t d = 0; d < n; ++d) {
      double* a = aux + kPerDof * d;
      a[kSetPoint] = set_point_.empty() ? e_[d] : set_point_[d];
      a[kStiffness] = stiffness_[d];
      a[kDamper] = DamperOf(stiffness_[d], d);
    }
  }
  if (pending_stiffness_) {
    pending_stiffness_ = false;
    for (size_t d = 0; d < n; ++d) {
      aux[kPerDof * d + kStiffness] = stiffness_[d];
      aux[kPerDof * d + kDamper] = DamperOf(stiffness_[d], d);
    }
  }
  for (size_t d = 0; d < n; ++d) {
    double* a = aux + kPerDof * d;
    torque_[d] = a[kStiffness] * (a[kSetPoint] - theta_[d]) - a[kDamper] * theta_dot_[d];
    a[kTorque] = torque_[d];
  }
  dofs_->AddTorques(body.q.data(), torque_.data(), commands[binding_].data());
}

void PdController::DescribeInterface(sdk::Interface& out) {
  const size_t n = dofs_->size();
  auto column = [n](int slot) { return AuxColumn(n, kPerDof, static_cast<size_t>(slot)); };
  out.probes.push_back(
      {"pd_gains", "The PD setting per DOF (DOFs x 3: k_s N*m/rad, theta_d rad, k_d N*m*s/rad).",
       [n](sdk::ConstStateView s, sdk::ProbeValue& v) {
         v.data.resize(3 * n);
         for (size_t d = 0; d < n; ++d) {
           v.data[3 * d] = s.aux[kPerDof * d + kStiffness];
           v.data[3 * d + 1] = s.aux[kPerDof * d + kSetPoint];
           v.data[3 * d + 2] = s.aux[kPerDof * d + kDamper];
         }
         v.shape = {static_cast<int64_t>(n), 3};
       },
       true});
  out.probes.push_back(
      {"torques", "The PD torque per DOF at the last step, N*m.", column(kTorque), true});
  const DofMap* dofs = dofs_.get();
  out.probes.push_back({"antagonistic_gains",
                        "The exact antagonistic twin of each setting (DOFs x 2: k_L, k_H; eq. 16).",
                        [n, dofs](sdk::ConstStateView s, sdk::ProbeValue& v) {
                          v.data.resize(2 * n);
                          for (size_t d = 0; d < n; ++d) {
                            const Gains g =
                                FromPd(dofs->dofs()[d].set_points, s.aux[kPerDof * d + kStiffness],
                                       s.aux[kPerDof * d + kSetPoint]);
                            v.data[2 * d] = g.low, v.data[2 * d + 1] = g.high;
                          }
                          v.shape = {static_cast<int64_t>(n), 2};
                        },
                        false});
}

sdk::Status PdController::SetLiveParam(std::string_view name, const sdk::Value& value) {
  if (name != "stiffness") {
    return sdk::Status::Error("parameter '" + std::string(name) + "' cannot change while running");
  }
  try {
    stiffness_ =
        PerDof(std::get<std::vector<double>>(value), dofs_->size(), who_, "stiffness", 100.0);
  } catch (const sdk::Error& e) {
    return sdk::Status::Error(e.what());
  }
  pending_stiffness_ = true;
  return sdk::Status::Ok();
}

}  // namespace choreo::antagonistic
