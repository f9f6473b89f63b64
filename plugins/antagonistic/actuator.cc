// choreo.antagonistic.actuator (see actuator.h).
#include "actuator.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "choreo/sdk/kinematics.h"

namespace choreo::antagonistic {
namespace {

constexpr double kRadToDeg = 57.29577951308232;

// the fields of each record of `animation`
constexpr sdk::ParamSpec kPoseFields[] = {
    sdk::Real("time", "s", 0.0, {0.0, 1e9}, "When the pose starts."),
    sdk::Real("duration", "s", 1.0, {0.0, 1e9}, "How long its transition takes (0 = at once)."),
    sdk::String("joints", "",
                "The DOFs it moves, named as in the actuator's 'joints' (\"\" = all of the "
                "actuator's DOFs)."),
    sdk::RealList("pose", "rad", "[]", sdk::kAnyReal,
                  "Target angle per listed DOF (one value = every listed DOF; [] = a tension "
                  "change only, along each DOF's isoangle line, which needs no estimate of E)."),
    sdk::RealList("tension", "N*m/rad", "[]", sdk::kAnyReal,
                  "Tension K at the end of the transition, per listed DOF (one value = every "
                  "listed DOF; [] = keep the current tension)."),
    sdk::RealList("start_tension", "N*m/rad", "[]", sdk::kAnyReal,
                  "Tension at the start, reached at once along the current isoangle line "
                  "(G10; [] = the current tension)."),
    sdk::Enum("transition", "hermite", "hermite|linear|step",
              "Progress s(u) of the transition: cubic Hermite with end tangents m0, m1, "
              "linear, or a step at the start (the 'actuated' set-point jump)."),
    sdk::Real("m0", "1", 0.0, {-100.0, 100.0},
              "Hermite tangent at the start (0 = ease in; < 0 = recoil)."),
    sdk::Real("m1", "1", 0.0, {-100.0, 100.0},
              "Hermite tangent at the end (0 = ease out; < 0 = overshoot)."),
    sdk::Enum("warp", "none", "none|exponential",
              "Time re-parameterisation before s(u): u' = (exp(a u) - 1)/(exp(a) - 1)."),
    sdk::Real("warp_rate", "1", 0.0, {-50.0, 50.0},
              "a of the exponential warp (> 0 starts slow, < 0 starts fast)."),
    sdk::Enum("tension_timing", "progress", "progress|time",
              "K(t) follows the progress s(u) (G7) or runs linearly in time."),
    sdk::Enum("path", "actuator", "actuator|curved|straight",
              "Gain path of this pose: the actuator's 'gain_path', a solve at every update "
              "(curved), or a straight line in gain space to the end gains (straight)."),
};

std::string Deg(double rad) {
  std::ostringstream s;
  s.precision(6);
  s << rad * kRadToDeg << " deg";
  return s.str();
}

std::string Num(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

double Get(const sdk::Record& r, const char* name) { return std::get<double>(r.Get(name)); }
const std::string& Text(const sdk::Record& r, const char* name) {
  return std::get<std::string>(r.Get(name));
}
const std::vector<double>& List(const sdk::Record& r, const char* name) {
  return std::get<std::vector<double>>(r.Get(name));
}

}  // namespace

sdk::FieldList<ActuatorSettings> ActuatorSettings::Fields() {
  using S = ActuatorSettings;
  return sdk::Fields<S>(
      sdk::Field("target", &S::target, "simulator",
                 "The character simulator (choreo.articulated.character or "
                 "choreo.mujoco.character) whose 'torque' slot the springs drive."),
      sdk::Field("joints", &S::joints,
                 "The DOFs driven, names separated by spaces or commas: a joint ('elbow_l'; a "
                 "ball joint = its three rotation-vector components), or one component "
                 "('hip_l:y', 'spine:0'). \"\" = every scalar DOF but the root's."),
      sdk::Field("angle", &S::angle, "rad", sdk::kAnyReal,
                 "The angle to hold per DOF, inside (low_set_point, high_set_point) (one value = "
                 "every DOF; [] = the pose the character starts in).",
                 CHOREO_PARAM_LIVE),
      sdk::Field("tension", &S::tension, "N*m/rad", sdk::kAnyReal,
                 "Tension K = k_L + k_H per DOF (one value = every DOF); changed live, the gains "
                 "move along each DOF's isoangle line.",
                 CHOREO_PARAM_LIVE),
      sdk::Field("low_set_point", &S::low_set_point, "rad", sdk::kAnyReal,
                 "theta_L per DOF, below the joint's lower limit (one value = every DOF; [] = "
                 "the lower limit - 0.5, -pi - 0.5 without limits)."),
      sdk::Field("high_set_point", &S::high_set_point, "rad", sdk::kAnyReal,
                 "theta_H per DOF, above the joint's upper limit ([] = the upper limit + 0.5)."),
      sdk::EnumField("compensation", &S::compensation, "none|gravity|all",
                     "What the gains balance: nothing (plain PD at the angle: the limb sags), "
                     "gravity, or gravity plus every force the objects in 'loads' report."),
      sdk::Field("loads", &S::loads,
                 "Force sources added to the estimate with compensation = all, names separated "
                 "by spaces or commas (choreo.forces.push, choreo.balance.static, the character "
                 "itself for its ground contact)."),
      sdk::EnumField("damping_mode", &S::damping_mode, "paper|ratio|zeta|absolute",
                     "k_d = 0.1 s * K (the paper's rule), 'damping' * K, 2 'damping' "
                     "sqrt(K I) with I the DOF's mass-matrix diagonal, or 'damping' itself."),
      sdk::Field("damping", &S::damping, "1", {0.0, 1e9},
                 "The damping_mode's number: c (s) for ratio, zeta for zeta, N*m*s/rad for "
                 "absolute (paper ignores it)."),
      sdk::EnumField("update", &S::update, "predict|sample",
                     "Where E is evaluated: at the kinematic preview (the DOFs at their "
                     "transition angles, at rest) or at the current state (sampling, for a lower "
                     "body on the ground)."),
      sdk::Field("sample_rate", &S::sample_rate, "Hz", {0.0, 1e9},
                 "How often the gains are updated (0 = every step; between updates they are "
                 "held)."),
      sdk::EnumField("gain_path", &S::gain_path, "curved|straight",
                     "Default gain path of the poses: solve for the transition angle at every "
                     "update, or a straight line in gain space to the end gains (E predicted at "
                     "the end pose only)."),
      sdk::EnumField("stability", &S::stability, "raise|warn|allow",
                     "A tension below the minimum that holds the angle, or below the stability "
                     "bound 1.2 dE/dtheta: raise it (with a warning), keep it with a warning, or "
                     "keep it silently (a deliberate collapse)."),
      sdk::Field("animation", &S::animation, kPoseFields, sdk::kAnyCount,
                 "Poses {time, duration, joints, pose, tension, start_tension, transition, m0, "
                 "m1, warp, warp_rate, tension_timing, path}; the most recently started pose owns "
                 "a DOF (G12).",
                 CHOREO_PARAM_LIVE));
}

std::string ActuatorController::DampingText() const {
  switch (settings_.damping_mode) {
    case DampingMode::kPaper:
      return "damping_mode=paper (k_d = 0.1 s * K)";
    case DampingMode::kRatio:
      return "damping_mode=ratio (k_d = " + Num(settings_.damping) + " s * K)";
    case DampingMode::kZeta:
      return "damping_mode=zeta (k_d = 2 * " + Num(settings_.damping) + " * sqrt(K I))";
    case DampingMode::kAbsolute:
      return "damping_mode=absolute (k_d = " + Num(settings_.damping) + " N*m*s/rad)";
  }
  return "";
}

void ActuatorController::Warn(const std::string& message, sdk::LogLevel level) const {
  if (host_) host_->Log(level, who_ + ": " + message + " [" + DampingText() + "]");
}

void ActuatorController::CheckAngle(size_t d, double angle, const std::string& where) const {
  const Dof& dof = dofs_->dofs()[d];
  if (!(angle > dof.set_points.low && angle < dof.set_points.high)) {
    throw sdk::Error(who_ + ": " + where + " of DOF '" + dof.name + "' = " + Num(angle) + " rad (" +
                     Deg(angle) +
                     ") is outside the open interval between its set "
                     "points (" +
                     Num(dof.set_points.low) + ", " + Num(dof.set_points.high) +
                     ") rad, where no pair of pulling springs holds it");
  }
}

ActuatorController::ActuatorController(const ActuatorSettings& settings, sdk::Host& host)
    : settings_(settings), host_(&host) {
  who_ = "antagonistic actuator '" + host.Name() + "'";
  model_ = &sdk::TargetCharacter(host, settings.target, "this actuator");
  dofs_ = std::make_unique<DofMap>(*model_, settings.joints, who_);
  if (dofs_->size() == 0) {
    throw sdk::Error(who_ + ": character '" + model_->name + "' has no DOF to drive");
  }
  const size_t n = dofs_->size();
  ApplySetPoints(*dofs_, settings.low_set_point, settings.high_set_point, who_);  // G2
  const std::vector<Dof>& dofs = dofs_->dofs();
  tension_ = PerDof(settings.tension, n, who_, "tension", 100.0);
  for (size_t d = 0; d < n; ++d) {
    if (!(tension_[d] >= 0.0) || !std::isfinite(tension_[d])) {
      throw sdk::Error(who_ + ": parameter 'tension' of DOF '" + dofs[d].name + "' = " +
                       Num(tension_[d]) + " N*m/rad; allowed: a finite K >= 0 (springs only pull)");
    }
  }
  if (!settings.angle.empty()) {
    angle_ = PerDof(settings.angle, n, who_, "angle", 0.0);
    for (size_t d = 0; d < n; ++d) {
      CheckAngle(d, angle_[d], "parameter 'angle'");
      const double clamped = std::clamp(angle_[d], dofs[d].lower, dofs[d].upper);
      if (clamped != angle_[d]) {
        Warn("parameter 'angle' of DOF '" + dofs[d].name + "' = " + Num(angle_[d]) +
             " rad is past its joint limit; held at " + Num(clamped) + " rad (G13)");
        angle_[d] = clamped;
      }
    }
  }
  poses_ = ReadAnimation(settings.animation);
  const size_t nq = static_cast<size_t>(model_->nq), nv = static_cast<size_t>(model_->nv);
  q_.assign(nq, 0.0);
  theta_.assign(n, 0.0), theta_dot_.assign(n, 0.0), e_.assign(n, 0.0), torque_.assign(n, 0.0);
  k_.assign(n, 0.0), theta_eval_.assign(n, 0.0), theta_end_.assign(n, 0.0),
      progress_.assign(n, 0.0), e_plus_.assign(n, 0.0), e_minus_.assign(n, 0.0);
  load_.assign(nv, 0.0), tau_.assign(nv, 0.0);
  q_eval_.assign(nq, 0.0);
  jacobian_.setZero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  warned_.assign(n, 0);
  const glm::dvec3 g = host.Gravity();
  gravity_ = {g.x, g.y, g.z};
  report_.forces.reserve(64);
  if (settings.compensation != Compensation::kAll && !settings.loads.empty()) {
    Warn("parameter 'loads' is ignored with compensation = " +
         std::string(settings.compensation == Compensation::kNone ? "none" : "gravity") +
         " (the loads count with compensation = all)");
  }
}

std::vector<Pose> ActuatorController::ReadAnimation(const sdk::RecordList& records) const {
  std::vector<Pose> poses;
  for (size_t i = 0; i < records.size(); ++i) {
    const sdk::Record& r = records[i];
    const std::string where = "animation[" + std::to_string(i) + "]";
    Pose p;
    p.time = Get(r, "time");
    p.duration = Get(r, "duration");
    const DofMap sub(*model_, Text(r, "joints"), who_ + ": " + where);
    if (Text(r, "joints").empty()) {
      for (size_t d = 0; d < dofs_->size(); ++d) p.dofs.push_back(static_cast<int>(d));
    } else {
      for (const Dof& dof : sub.dofs()) {
        const int d = dofs_->Find(dof.name);
        if (d < 0) {
          throw sdk::Error(who_ + ": " + where + ": joints: DOF '" + dof.name +
                           "' is not one this actuator drives (its 'joints' = '" +
                           settings_.joints + "')");
        }
        p.dofs.push_back(d);
      }
    }
    const size_t n = p.dofs.size();
    auto per = [&](const char* name) {
      const std::vector<double>& v = List(r, name);
      if (v.empty()) return std::vector<double>{};
      if (v.size() == 1) return std::vector<double>(n, v[0]);
      if (v.size() != n) {
        throw sdk::Error(who_ + ": " + where + ": '" + name + "' has " + std::to_string(v.size()) +
                         " values for " + std::to_string(n) +
                         " DOFs (one value = every listed DOF)");
      }
      return v;
    };
    p.angle = per("pose");
    p.tension = per("tension");
    p.start_tension = per("start_tension");
    for (size_t j = 0; j < n; ++j) {
      const Dof& dof = dofs_->dofs()[static_cast<size_t>(p.dofs[j])];
      if (!p.angle.empty()) {
        CheckAngle(static_cast<size_t>(p.dofs[j]), p.angle[j], where + " 'pose'");
        p.angle[j] = std::clamp(p.angle[j], dof.lower, dof.upper);
      }
      for (const std::vector<double>* t : {&p.tension, &p.start_tension}) {
        if (!t->empty() && (!((*t)[j] >= 0.0) || !std::isfinite((*t)[j]))) {
          throw sdk::Error(who_ + ": " + where + ": tension of DOF '" + dof.name +
                           "' = " + Num((*t)[j]) + " N*m/rad; allowed: a finite K >= 0");
        }
      }
    }
    const std::string& tr = Text(r, "transition");
    p.transition = tr == "linear" ? Transition::kLinear
                   : tr == "step" ? Transition::kStep
                                  : Transition::kHermite;
    p.m0 = Get(r, "m0");
    p.m1 = Get(r, "m1");
    p.warp = Text(r, "warp") == "exponential" ? TimeWarp::kExponential : TimeWarp::kNone;
    p.warp_rate = Get(r, "warp_rate");
    p.tension_by_time = Text(r, "tension_timing") == "time";
    const std::string& path = Text(r, "path");
    p.path = path == "straight" ? GainPath::kStraight
             : path == "curved" ? GainPath::kCurved
                                : settings_.gain_path;
    poses.push_back(std::move(p));
  }
  std::stable_sort(poses.begin(), poses.end(),
                   [](const Pose& a, const Pose& b) { return a.time < b.time; });
  return poses;
}

sdk::StateLayout ActuatorController::Layout() const {
  return {0, 0, static_cast<int32_t>(kPerDof * dofs_->size() + kGlobals)};
}

void ActuatorController::InitState(sdk::StateView state) const {
  std::fill(state.aux.begin(), state.aux.end(), 0.0);
  for (size_t d = 0; d < dofs_->size(); ++d) state.aux[kPerDof * d + kOwner] = -1.0;
}

sdk::Status ActuatorController::Prepare(sdk::PrepareContext& scene) {
  auto binding = scene.BindCommand(settings_.target, "torque");
  if (!binding.ok()) return binding.status();
  binding_ = binding.value();
  auto index = scene.IndexOf(settings_.target);
  if (!index.ok()) return index.status();
  target_index_ = index.value();
  sdk::Object* target = host_->Lookup(settings_.target);
  if (settings_.compensation == Compensation::kAll) {
    for (const std::string& name : sdk::SplitNames(settings_.loads)) {
      sdk::ObjectRef ref;
      ref.name = name;
      sdk::Object* object = host_->Lookup(ref);
      const sdk::ForceSourceAbility* source =
          object ? object->As<sdk::ForceSourceAbility>() : nullptr;
      if (!source) {
        return sdk::Status::Error(
            who_ + ": parameter 'loads': '" + name + "' is " +
            (object ? "not a force source" : "not an object of the scene") +
            " (allowed: objects that report forces at a state: choreo.forces.push, "
            "choreo.balance.static, a character for its ground contact)");
      }
      if (host_->Lookup(source->ForceTarget()) != target) {
        return sdk::Status::Error(
            who_ + ": parameter 'loads': '" + name + "' acts on '" + source->ForceTarget().name +
            "', not on this actuator's target '" + settings_.target.name + "'");
      }
      Load load;
      load.source = source;
      if (object != target) {
        auto i = scene.IndexOf(ref);
        if (!i.ok()) return i.status();
        load.index = i.value();
      } else {
        load.index = target_index_;
      }
      load.has_state = true;
      loads_.push_back(load);
    }
  }
  const Eigen::VectorXd q0 = model_->NeutralQ();
  if (settings_.damping_mode == DampingMode::kZeta) {
    sdk::MassMatrix<double>(*model_, q0.data(), ws_, mass_);
  }
  // the largest tension a step carries per DOF, the ceiling of the stability raise
  const double dt = host_->TimeStep();
  if (dt > 0.0) {
    const Eigen::VectorXd inertia = sdk::EffectiveInertias(*model_, q0.data());
    carried_.resize(dofs_->size());
    for (size_t d = 0; d < dofs_->size(); ++d) {
      carried_[d] = 0.04 * inertia[dofs_->dofs()[d].v] / (dt * dt);
    }
  }
  CheckStep();
  return sdk::Status::Ok();
}

void ActuatorController::CheckStep() const {
  // G4: the engines do not lower an actuator's gains; say where they exceed what the step
  // carries (ω_n·dt ≤ 0.2, k_d·dt ≤ I/2) and which step would carry them
  const double dt = host_ ? host_->TimeStep() : 0.0;
  if (dt <= 0.0) return;
  const Eigen::VectorXd q0 = model_->NeutralQ();
  const Eigen::VectorXd inertia = sdk::EffectiveInertias(*model_, q0.data());
  double worst = 0.0, needed = dt, worst_omega = 0.0, worst_damper = 0.0;
  std::string name;
  for (size_t d = 0; d < dofs_->size(); ++d) {
    double k = tension_[d];
    for (const Pose& p : poses_) {
      for (size_t j = 0; j < p.dofs.size(); ++j) {
        if (static_cast<size_t>(p.dofs[j]) != d) continue;
        if (!p.tension.empty()) k = std::max(k, p.tension[j]);
        if (!p.start_tension.empty()) k = std::max(k, p.start_tension[j]);
      }
    }
    const double I = inertia[dofs_->dofs()[d].v];
    const double omega_dt = std::sqrt(k / I) * dt, damper_dt = DamperOf(k, d) * dt / I;
    const double ratio = std::max(omega_dt / 0.2, damper_dt / 0.5);
    if (ratio > worst) {
      worst = ratio, name = dofs_->dofs()[d].name;
      worst_omega = omega_dt, worst_damper = damper_dt;
    }
    needed = std::min(needed, dt / std::max(ratio, 1.0));
  }
  const std::string numbers = "omega_n * dt = " + Num(worst_omega) +
                              " (carried: <= 0.2), k_d * dt / I = " + Num(worst_damper) +
                              " (carried: <= 0.5), I = 1/(H^-1)_ii";
  if (worst > 1.0) {
    Warn("DOF '" + name + "' is stiffer than a step of " + Num(dt) + " s carries: " + numbers +
         "; the gains are kept as asked: use a step of at most " + Num(needed) +
         " s or an implicit integrator (G4)");
  } else if (host_) {
    Warn("drives " + std::to_string(dofs_->size()) + " DOFs of '" + settings_.target.name +
             "' with a step of " + Num(dt) + " s; stiffest DOF '" + name + "': " + numbers,
         sdk::LogLevel::kInfo);
  }
}

double DamperGain(DampingMode mode, double damping, double tension, double inertia) {
  switch (mode) {
    case DampingMode::kPaper:
      return 0.1 * tension;
    case DampingMode::kRatio:
      return damping * tension;
    case DampingMode::kZeta:
      return 2.0 * damping * std::sqrt(tension * inertia);
    case DampingMode::kAbsolute:
      return damping;
  }
  return 0.0;
}

double ActuatorController::DamperOf(double tension, size_t d) const {
  const int v = dofs_->dofs()[d].v;
  const double inertia = mass_.rows() > v ? mass_(v, v) : 0.0;  // the zeta mode's only
  return DamperGain(settings_.damping_mode, settings_.damping, tension, inertia);
}

void ActuatorController::EstimateLoads(const sdk::StepContext& ctx, const double* q,
                                       const double* v, bool current, Compensation what,
                                       double* out) {
  const size_t n = dofs_->size();
  if (what == Compensation::kNone) {
    std::fill(out, out + n, 0.0);
    return;
  }
  report_.Clear();
  if (what == Compensation::kAll) {
    for (const Load& load : loads_) {
      sdk::ForceQuery query;
      query.time = ctx.time;
      query.q = q;
      query.v = v;
      query.current = current;
      if (load.has_state && ctx.world) query.own = ctx.world->StateOf(load.index);
      load.source->ForcesAt(query, report_);
    }
  }
  // gravity and the loads at rest, O(n) (sdk::StaticLoads: −g(q) + Σ Jᵀf, the RNEA at rest)
  sdk::StaticLoads(*model_, q, gravity_, report_.forces, ws_.kin, load_.data());
  const size_t nv = static_cast<size_t>(model_->nv);
  if (report_.generalized.size() == nv) {
    for (size_t i = 0; i < nv; ++i) load_[i] += report_.generalized[i];
  }
  dofs_->LoadsOnDofs(q, load_.data(), out);
}

void ActuatorController::LoadsAtAngles(const sdk::StepContext& ctx, const double* theta,
                                       double* out, Compensation what) {
  std::copy(q_.begin(), q_.end(), q_eval_.begin());
  dofs_->SetAngles(theta, q_eval_.data());
  EstimateLoads(ctx, q_eval_.data(), nullptr, false, what, out);
}

bool ActuatorController::CheckStability(const sdk::StepContext& ctx, const double* theta,
                                        double* tension, const char* when) {
  // ∂E/∂θ by central differences of the known loads (gravity and the listed sources, whatever
  // the compensation: the springs meet them either way), then diag(K) − sym(∂E/∂θ) ≻ 0 (§3)
  const size_t n = dofs_->size();
  const Compensation known = settings_.compensation == Compensation::kNone ? Compensation::kGravity
                                                                           : settings_.compensation;
  const double h = 1e-6;
  std::vector<double>& t = theta_eval_;
  std::copy(theta, theta + n, t.begin());
  for (size_t j = 0; j < n; ++j) {
    t[j] = theta[j] + h;
    LoadsAtAngles(ctx, t.data(), e_plus_.data(), known);
    t[j] = theta[j] - h;
    LoadsAtAngles(ctx, t.data(), e_minus_.data(), known);
    t[j] = theta[j];
    for (size_t i = 0; i < n; ++i) {
      jacobian_(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          (e_plus_[i] - e_minus_[i]) / (2.0 * h);
    }
  }
  auto stiffness = [&](const double* k) {
    Eigen::MatrixXd m = -0.5 * (jacobian_ + jacobian_.transpose());
    for (size_t i = 0; i < n; ++i)
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)) += k[i];
    return m;
  };
  auto positive = [&](const double* k) {
    Eigen::LLT<Eigen::MatrixXd> llt(stiffness(k));
    return llt.info() == Eigen::Success;
  };
  const bool stable = positive(tension);
  if (stable) return true;
  std::string list;
  for (size_t i = 0; i < n; ++i) {
    const double bound = jacobian_(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i));
    if (tension[i] <= bound) {
      list += (list.empty() ? "" : "; ") + std::string("DOF '") + dofs_->dofs()[i].name +
              "' K = " + Num(tension[i]) + " <= dE/dtheta = " + Num(bound) + " N*m/rad at " +
              Deg(theta[i]);
    }
  }
  if (list.empty()) list = "the DOFs together (diag(K) - dE/dq is not positive definite)";
  if (settings_.stability == StabilityPolicy::kRaise) {
    // raised, but never past what the step carries (ω_n·dt ≤ 0.2, G4): on a free-root character
    // the test holds the root still, which for legs carrying ground reactions can ask for far
    // more than the real body needs
    asked_.assign(tension, tension + n);
    const std::vector<double>& asked = asked_;
    auto cap = [&](size_t i, double k) {
      const double limit = carried_.empty() ? k : std::max(asked[i], carried_[i]);
      return std::min(k, limit);
    };
    for (size_t i = 0; i < n; ++i) {
      const double bound = jacobian_(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i));
      if (tension[i] <= bound) tension[i] = cap(i, 1.2 * bound);
    }
    bool capped = false;
    for (size_t i = 0; i < n; ++i)
      capped = capped || (!carried_.empty() && tension[i] >= carried_[i] && tension[i] > asked[i]);
    Warn(std::string("unstable request ") + when + ": " + list +
         "; the DOFs below their bound raised to 1.2 dE/dtheta (G9; stability = raise; 'allow' "
         "keeps them)" +
         (positive(tension) ? "" : "; the DOFs together still fail the test") +
         (capped ? "; some only up to what the step carries (omega_n * dt = 0.2): still unstable "
                   "by this test, which holds a free root still"
                 : ""));
  } else {
    Warn(std::string("unstable request ") + when + ": " + list +
             " (the pose can fall to another equilibrium; kept: stability = " +
             (settings_.stability == StabilityPolicy::kWarn ? "warn)" : "allow)"),
         settings_.stability == StabilityPolicy::kWarn ? sdk::LogLevel::kWarning
                                                       : sdk::LogLevel::kInfo);
  }
  return false;
}

namespace {
// the gains for (θ*, K, E) under the policy: feasible as solved; below K_min raised to it, or
// the negative gain clamped to 0 (the pose sags)
Gains Solve(const SetPoints& sp, double target, double* tension, double external,
            StabilityPolicy policy, bool* infeasible) {
  GainSolution s = SolveGains(sp, target, *tension, external);
  *infeasible = !s.feasible;
  if (s.feasible) return s.gains;
  if (policy == StabilityPolicy::kRaise) {
    *tension = s.minimum_tension;
    s = SolveGains(sp, target, *tension, external);
  }
  return {std::max(0.0, s.gains.low), std::max(0.0, s.gains.high)};
}
}  // namespace

void ActuatorController::StartPose(const sdk::StepContext& ctx, size_t index, double* aux) {
  const Pose& p = poses_[index];
  const size_t n = dofs_->size();
  for (size_t j = 0; j < p.dofs.size(); ++j) {
    const size_t d = static_cast<size_t>(p.dofs[j]);
    double* a = aux + kPerDof * d;
    const SetPoints& sp = dofs_->dofs()[d].set_points;
    Gains g{a[kLow], a[kHigh]};
    if (!p.start_tension.empty())
      g = ChangeTensionAtAngle(g, sp, a[kCommanded], p.start_tension[j]);
    a[kLow] = g.low, a[kHigh] = g.high;
    a[kOwner] = static_cast<double>(index);
    a[kTheta0] = a[kCommanded];
    a[kTheta1] = p.angle.empty() ? a[kCommanded] : p.angle[j];
    a[kTension0] = g.Tension();
    a[kTension1] = p.tension.empty() ? g.Tension() : p.tension[j];
    a[kStartLow] = g.low, a[kStartHigh] = g.high;
  }
  // the predicted end state: every owned DOF at its pose's end angle (§4.3 prediction, step 2)
  for (size_t d = 0; d < n; ++d) {
    theta_end_[d] = aux[kPerDof * d + kTheta1];
    if (aux[kPerDof * d + kOwner] < 0.0) theta_end_[d] = aux[kPerDof * d + kCommanded];
    k_[d] = aux[kPerDof * d + kTension1];
  }
  const std::string when = "for animation pose at t = " + Num(p.time) + " s";
  const bool stable = CheckStability(ctx, theta_end_.data(), k_.data(), when.c_str());
  aux[kPerDof * n + kStable] = stable ? 1.0 : 0.0;
  for (size_t j = 0; j < p.dofs.size(); ++j) {
    const size_t d = static_cast<size_t>(p.dofs[j]);
    aux[kPerDof * d + kTension1] = k_[d];
  }
  if (p.path == GainPath::kStraight && !p.angle.empty()) {
    LoadsAtAngles(ctx, theta_end_.data(), e_.data(), settings_.compensation);
    for (size_t j = 0; j < p.dofs.size(); ++j) {
      const size_t d = static_cast<size_t>(p.dofs[j]);
      double* a = aux + kPerDof * d;
      double k = a[kTension1];
      bool infeasible = false;
      const Gains g1 = Solve(dofs_->dofs()[d].set_points, a[kTheta1], &k, e_[d],
                             settings_.stability, &infeasible);
      a[kEndLow] = g1.low, a[kEndHigh] = g1.high, a[kTension1] = k;
      a[kExternal] = e_[d];
    }
  }
}

void ActuatorController::UpdateGains(const sdk::StepContext& ctx, double* aux) {
  const size_t n = dofs_->size();
  bool need_loads = false;
  for (size_t d = 0; d < n; ++d) {
    const double* a = aux + kPerDof * d;
    const int owner = static_cast<int>(a[kOwner]);
    double theta = a[kCommanded], k = a[kTension1], s = 1.0;
    if (owner >= 0) {
      const Pose& p = poses_[static_cast<size_t>(owner)];
      const double u = p.duration > 0.0 ? (ctx.time - p.time) / p.duration : 1.0;
      s = Progress(p.transition, p.m0, p.m1, p.warp, p.warp_rate, u);
      const double sk = p.tension_by_time ? std::clamp(u, 0.0, 1.0) : std::clamp(s, 0.0, 1.0);
      theta = a[kTheta0] + s * (a[kTheta1] - a[kTheta0]);
      k = a[kTension0] + sk * (a[kTension1] - a[kTension0]);
      const bool solved = !p.angle.empty() && p.path == GainPath::kCurved;
      need_loads = need_loads || solved;
    } else {
      need_loads = true;
    }
    theta_eval_[d] = theta;
    k_[d] = k;
    progress_[d] = s;
  }
  if (need_loads && settings_.compensation != Compensation::kNone) {
    if (settings_.update == UpdateMethod::kSample) {
      const sdk::ConstStateView body = ctx.world->StateOf(target_index_);
      EstimateLoads(ctx, body.q.data(), body.v.data(), true, settings_.compensation, e_.data());
    } else {
      LoadsAtAngles(ctx, theta_eval_.data(), e_.data(), settings_.compensation);
    }
  } else {
    std::fill(e_.begin(), e_.end(), 0.0);
  }
  if (settings_.damping_mode == DampingMode::kZeta) {
    std::copy(q_.begin(), q_.end(), q_eval_.begin());
    dofs_->SetAngles(theta_eval_.data(), q_eval_.data());
    sdk::MassMatrix<double>(*model_, q_eval_.data(), ws_, mass_);
  }
  for (size_t d = 0; d < n; ++d) {
    double* a = aux + kPerDof * d;
    const int owner = static_cast<int>(a[kOwner]);
    const SetPoints& sp = dofs_->dofs()[d].set_points;
    double k = k_[d];
    Gains g;
    if (owner >= 0 && poses_[static_cast<size_t>(owner)].angle.empty()) {
      // a tension change at a fixed angle: along the isoangle line, no estimate of E (§2.4)
      g = ChangeTensionAtAngle({a[kStartLow], a[kStartHigh]}, sp, a[kTheta0], k);
    } else if (owner >= 0 && poses_[static_cast<size_t>(owner)].path == GainPath::kStraight) {
      const double s = progress_[d];
      g = {std::max(0.0, a[kStartLow] + s * (a[kEndLow] - a[kStartLow])),
           std::max(0.0, a[kStartHigh] + s * (a[kEndHigh] - a[kStartHigh]))};
    } else {
      bool infeasible = false;
      g = Solve(sp, theta_eval_[d], &k, e_[d], settings_.stability, &infeasible);
      a[kExternal] = e_[d];
      if (infeasible && !warned_[d] && settings_.stability != StabilityPolicy::kAllow) {
        warned_[d] = 1;
        const double kmin = MinimumTension(sp, theta_eval_[d], e_[d]);
        Warn("DOF '" + dofs_->dofs()[d].name + "': tension " + Num(k_[d]) +
             " N*m/rad cannot hold " + Deg(theta_eval_[d]) + " against E = " + Num(e_[d]) +
             " N*m with springs that only pull; allowed: K >= K_min = " + Num(kmin) +
             (settings_.stability == StabilityPolicy::kRaise ? " (raised to K_min)"
                                                             : " (kept: the pose sags)"));
      }
    }
    a[kLow] = g.low, a[kHigh] = g.high;
    a[kCommanded] = theta_eval_[d];
    a[kDamper] = DamperOf(g.Tension(), d);
  }
}

void ActuatorController::Compute(const sdk::StepContext& ctx, sdk::StateView state,
                                 sdk::CommandView commands) {
  const sdk::ConstStateView body = ctx.world->StateOf(target_index_);
  std::copy(body.q.begin(), body.q.end(), q_.begin());
  double* aux = state.aux.data();
  const size_t n = dofs_->size();
  double* global = aux + kPerDof * n;
  dofs_->Angles(body.q.data(), body.v.data(), theta_.data(), theta_dot_.data());
  if (global[kStarted] == 0.0) {
    // the first step: hold the asked angles (or the start pose) at the asked tensions
    for (size_t d = 0; d < n; ++d) {
      double* a = aux + kPerDof * d;
      a[kCommanded] = angle_.empty() ? theta_[d] : angle_[d];
      a[kTension1] = tension_[d];
      a[kOwner] = -1.0;
      k_[d] = tension_[d];
      theta_end_[d] = a[kCommanded];
    }
    const bool stable = CheckStability(ctx, theta_end_.data(), k_.data(), "at the start");
    for (size_t d = 0; d < n; ++d) aux[kPerDof * d + kTension1] = k_[d];
    global[kStable] = stable ? 1.0 : 0.0;
    global[kStarted] = 1.0;
    global[kNextPose] = 0.0;
    // the gains of the start pose, which the first poses start from (G10)
    UpdateGains(ctx, aux);
    global[kLastUpdate] = -1e300;
  }
  if (pending_tension_) {
    pending_tension_ = false;
    for (size_t d = 0; d < n; ++d) {
      double* a = aux + kPerDof * d;
      const SetPoints& sp = dofs_->dofs()[d].set_points;
      const Gains g = ChangeTensionAtAngle({a[kLow], a[kHigh]}, sp, a[kCommanded], tension_[d]);
      a[kLow] = g.low, a[kHigh] = g.high;
      a[kTension1] = tension_[d];
      if (a[kOwner] >= 0.0) {
        const Gains end =
            ChangeTensionAtAngle({a[kEndLow], a[kEndHigh]}, sp, a[kTheta1], tension_[d]);
        a[kStartLow] = g.low, a[kStartHigh] = g.high, a[kTension0] = tension_[d];
        a[kTheta0] = a[kCommanded];
        a[kEndLow] = end.low, a[kEndHigh] = end.high;
      }
    }
  }
  if (pending_angle_) {
    pending_angle_ = false;
    for (size_t d = 0; d < n; ++d) {
      aux[kPerDof * d + kCommanded] = angle_[d];
      aux[kPerDof * d + kOwner] = -1.0;
    }
  }
  if (pending_animation_) {
    pending_animation_ = false;
    size_t next = 0;
    while (next < poses_.size() && poses_[next].time <= ctx.time + 1e-12) ++next;
    global[kNextPose] = static_cast<double>(next);
    for (size_t d = 0; d < n; ++d) {
      double* a = aux + kPerDof * d;
      const int owner = static_cast<int>(a[kOwner]);
      if (owner < 0) continue;
      const auto& dofs = owner < static_cast<int>(poses_.size())
                             ? poses_[static_cast<size_t>(owner)].dofs
                             : std::vector<int>{};
      const auto it = std::find(dofs.begin(), dofs.end(), static_cast<int>(d));
      if (it == dofs.end()) {
        a[kOwner] = -1.0;
        continue;
      }
      const Pose& p = poses_[static_cast<size_t>(owner)];
      const size_t j = static_cast<size_t>(it - dofs.begin());
      if (!p.angle.empty()) a[kTheta1] = p.angle[j];
      if (!p.tension.empty()) a[kTension1] = p.tension[j];
    }
  }
  size_t next = static_cast<size_t>(global[kNextPose]);
  while (next < poses_.size() && poses_[next].time <= ctx.time + 1e-12) {
    StartPose(ctx, next, aux);
    ++next;
  }
  global[kNextPose] = static_cast<double>(next);
  const double period = settings_.sample_rate > 0.0 ? 1.0 / settings_.sample_rate : 0.0;
  if (period == 0.0 || ctx.time - global[kLastUpdate] >= period - 1e-9) {
    UpdateGains(ctx, aux);
    global[kLastUpdate] = ctx.time;
  }
  for (size_t d = 0; d < n; ++d) {
    double* a = aux + kPerDof * d;
    const Gains g{a[kLow], a[kHigh]};
    torque_[d] =
        SpringTorque(g, dofs_->dofs()[d].set_points, theta_[d]) - a[kDamper] * theta_dot_[d];
    a[kTorque] = torque_[d];
  }
  dofs_->AddTorques(body.q.data(), torque_.data(), commands[binding_].data());
}

void ActuatorController::DescribeInterface(sdk::Interface& out) {
  const size_t n = dofs_->size();
  auto column = [n](int slot) { return AuxColumn(n, kPerDof, static_cast<size_t>(slot)); };
  out.probes.push_back({"gains", "Spring gains per DOF (DOFs x 2: k_L, k_H), N*m/rad.",
                        [n](sdk::ConstStateView s, sdk::ProbeValue& v) {
                          v.data.resize(2 * n);
                          for (size_t d = 0; d < n; ++d) {
                            v.data[2 * d] = s.aux[kPerDof * d + kLow];
                            v.data[2 * d + 1] = s.aux[kPerDof * d + kHigh];
                          }
                          v.shape = {static_cast<int64_t>(n), 2};
                        },
                        true});
  out.probes.push_back({"stiffness", "Tension K = k_L + k_H per DOF, N*m/rad.",
                        [n](sdk::ConstStateView s, sdk::ProbeValue& v) {
                          v.data.resize(n);
                          for (size_t d = 0; d < n; ++d) {
                            v.data[d] = s.aux[kPerDof * d + kLow] + s.aux[kPerDof * d + kHigh];
                          }
                          v.shape = {static_cast<int64_t>(n)};
                        },
                        true});
  const DofMap* dofs = dofs_.get();
  out.probes.push_back(
      {"equilibrium",
       "The equilibrium of the current gains under the current estimate E per DOF, rad: "
       "(k_L theta_L + k_H theta_H + E)/K.",
       [n, dofs](sdk::ConstStateView s, sdk::ProbeValue& v) {
         v.data.resize(n);
         for (size_t d = 0; d < n; ++d) {
           const double* a = s.aux.data() + kPerDof * d;
           v.data[d] = Equilibrium({a[kLow], a[kHigh]}, dofs->dofs()[d].set_points, a[kExternal]);
         }
         v.shape = {static_cast<int64_t>(n)};
       },
       true});
  out.probes.push_back({"commanded", "The angle asked for now per DOF (theta_des(t)), rad.",
                        column(kCommanded), true});
  out.probes.push_back(
      {"external", "The estimate E per DOF at its last solve, N*m.", column(kExternal), false});
  out.probes.push_back({"torques",
                        "The springs' and damper's torque per DOF at the last step, N*m.",
                        column(kTorque), true});
  out.probes.push_back({"damper", "Damper gain k_d per DOF, N*m*s/rad.", column(kDamper), false});
  out.probes.push_back(
      {"stable",
       "1 when the last stability test (at the start, at each pose's end state) passed: "
       "diag(K) - dE/dtheta positive definite; 0 when it failed (before any raise).",
       [n](sdk::ConstStateView s, sdk::ProbeValue& v) {
         v.data = {s.aux[kPerDof * n + kStable]};
         v.shape = {1};
       },
       false});
  out.probes.push_back({"set_points", "theta_L, theta_H per DOF (DOFs x 2), rad.",
                        [n, dofs](sdk::ConstStateView, sdk::ProbeValue& v) {
                          v.data.resize(2 * n);
                          for (size_t d = 0; d < n; ++d) {
                            v.data[2 * d] = dofs->dofs()[d].set_points.low;
                            v.data[2 * d + 1] = dofs->dofs()[d].set_points.high;
                          }
                          v.shape = {static_cast<int64_t>(n), 2};
                        },
                        false});
}

sdk::Status ActuatorController::SetLiveParam(std::string_view name, const sdk::Value& value) {
  try {
    if (name == "tension") {
      std::vector<double> t =
          PerDof(std::get<std::vector<double>>(value), dofs_->size(), who_, "tension", 100.0);
      for (size_t d = 0; d < t.size(); ++d) {
        if (!(t[d] >= 0.0) || !std::isfinite(t[d])) {
          return sdk::Status::Error(who_ + ": parameter 'tension' of DOF '" +
                                    dofs_->dofs()[d].name + "' = " + Num(t[d]) +
                                    " N*m/rad; allowed: a finite K >= 0");
        }
      }
      tension_ = std::move(t);
      pending_tension_ = true;
    } else if (name == "angle") {
      std::vector<double> a =
          PerDof(std::get<std::vector<double>>(value), dofs_->size(), who_, "angle", 0.0);
      for (size_t d = 0; d < a.size(); ++d) {
        CheckAngle(d, a[d], "parameter 'angle'");
        a[d] = std::clamp(a[d], dofs_->dofs()[d].lower, dofs_->dofs()[d].upper);
      }
      angle_ = std::move(a);
      pending_angle_ = true;
    } else if (name == "animation") {
      poses_ = ReadAnimation(std::get<sdk::RecordList>(value));
      pending_animation_ = true;
    } else {
      return sdk::Status::Error("parameter '" + std::string(name) +
                                "' cannot change while running");
    }
  } catch (const sdk::Error& e) {
    return sdk::Status::Error(e.what());
  }
  return sdk::Status::Ok();
}

}  // namespace choreo::antagonistic
