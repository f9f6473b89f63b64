// choreo.mujoco.character: the character of sdk::CharacterModel stepped by MuJoCo's mj_step.
#include "mujoco_character.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "choreo/sdk/kinematics.h"

namespace choreo::mujoco {

namespace {

std::string MujocoIntegrator(const std::string& name) {
  if (name == "euler") return "Euler";
  if (name == "implicit") return "implicit";
  if (name == "rk4") return "RK4";
  throw sdk::Error("parameter 'mujoco_integrator' = '" + name + "' is not one of rk4|euler|implicit");
}

// MuJoCo's default error handler ends the process. Errors become exceptions instead, which the
// kernel's guard around every plugin call turns into a message naming the object (Debian builds
// MuJoCo's C code with unwind tables, so the exception crosses its frames).
[[noreturn]] void ThrowMujocoError(const char* message) {
  throw std::runtime_error(std::string("MuJoCo error: ") + message);
}

// MuJoCo's default warning handler also appends to MUJOCO_LOG.TXT in the working folder; the
// warnings go to stderr only (a bad state also stops the run, see Step)
void PrintMujocoWarning(const char* message) { std::fprintf(stderr, "MuJoCo warning: %s\n", message); }

struct InstallErrorHandler {
  InstallErrorHandler() {
    mju_user_error = &ThrowMujocoError;
    mju_user_warning = &PrintMujocoWarning;
  }
};
const InstallErrorHandler kInstallErrorHandler;

// MuJoCo resets its data and carries on when the state goes bad; these warnings say it did
int BadStateWarnings(const mjData* d) {
  return d->warning[mjWARN_BADQPOS].number + d->warning[mjWARN_BADQVEL].number +
         d->warning[mjWARN_BADQACC].number;
}

}  // namespace

MujocoCharacter::MujocoCharacter(sdk::CharacterModel model, CharacterSettings settings)
    : model_(std::move(model)), settings_(std::move(settings)) {
  if (settings_.substeps < 1) {
    throw sdk::Error("parameter 'substeps' = " + std::to_string(settings_.substeps) +
                     " must be >= 1");
  }
  if (!(settings_.dt > 0.0)) {
    throw sdk::Error("the world time step " + std::to_string(settings_.dt) + " s must be > 0");
  }
  MjcfOptions options;
  options.timestep = settings_.dt / settings_.substeps;
  options.gravity = settings_.gravity;
  options.integrator = MujocoIntegrator(settings_.integrator);
  options.friction = settings_.friction;
  options.joint_limits = settings_.joint_limits;
  options.ground_contact = settings_.ground_contact;
  auto built = BuildMujocoModel(model_, options);
  if (!built.ok()) throw sdk::Error(built.status().message());
  mj_ = std::move(built.value());
  data_.reset(mj_makeData(mj_.model.get()));
  scratch_.reset(mj_makeData(mj_.model.get()));
  self_.name = model_.name;
  if (!data_ || !scratch_)
    throw sdk::Error("character '" + model_.name + "': MuJoCo could not allocate its data");
  dt_ = settings_.dt;
  unactuated_ = model_.UnactuatedVelocities();
  for (int i = 0; i < model_.nv; ++i) {
    if (unactuated_[static_cast<size_t>(i)]) root_velocities_.push_back(i);
  }

  // the initial state: given, or neutral and at rest
  q0_ = settings_.q0;
  v0_ = settings_.v0;
  if (q0_.empty()) {
    const Eigen::VectorXd n = model_.NeutralQ();
    q0_.assign(n.data(), n.data() + n.size());
  }
  if (v0_.empty()) v0_.assign(static_cast<size_t>(model_.nv), 0.0);
  if (q0_.size() != static_cast<size_t>(model_.nq) ||
      v0_.size() != static_cast<size_t>(model_.nv)) {
    throw sdk::Error("character '" + model_.name + "': the initial state has " +
                     std::to_string(q0_.size()) + " coordinates and " + std::to_string(v0_.size()) +
                     " velocities; the model needs " + std::to_string(model_.nq) + " and " +
                     std::to_string(model_.nv));
  }
}

sdk::FieldList<MujocoSettings> MujocoSettings::Fields() {
  using S = MujocoSettings;
  using E = CharacterSettings;
  return sdk::Fields<S>(
      sdk::Embed(&S::character),
      sdk::Embed(
          &S::engine,
          sdk::Fields<E>(
              sdk::EnumField("mujoco_integrator", &E::integrator, "rk4|euler|implicit",
                             "MuJoCo's integrator: 4th-order Runge-Kutta, semi-implicit Euler, or "
                             "implicit in velocity."),
              sdk::Field("substeps", &E::substeps, {1, 1000},
                         "mj_step calls per world step (MuJoCo's timestep = world dt / substeps)."),
              sdk::Field("friction", &E::friction, "1", {0.0, 100.0},
                         "Sliding friction coefficient of the contact spheres and the ground."),
              sdk::Field("joint_limits", &E::joint_limits,
                         "Enforce the model's joint ranges as MuJoCo limits."),
              // the colour is drawn as RGBA; the parameter is its RGB
              sdk::CustomField<E>(
                  sdk::Vec3("color", "1", "(0.85, 0.55, 0.35)", {0.0, 1.0},
                            "Drawing colour, RGB in [0, 1]."),
                  [](E& e, const sdk::Value& v) {
                    const glm::dvec3 c = std::get<glm::dvec3>(v);
                    e.color = sdk::Color(c.x, c.y, c.z, 1.0);
                  },
                  [](const E& e) {
                    return sdk::Value{glm::dvec3(e.color.r, e.color.g, e.color.b)};
                  }))));
}

CharacterSettings MujocoCharacter::FromSettings(const sdk::CharacterModel& model,
                                                const MujocoSettings& settings,
                                                const sdk::Host& host) {
  CharacterSettings s = settings.engine;
  s.dt = host.TimeStep();
  const glm::dvec3 g = host.Gravity();
  s.gravity = Eigen::Vector3d(g.x, g.y, g.z);
  s.ground_contact = settings.character.ground_contact;
  const sdk::Status ok = sdk::InitialCharacterState(model, settings.character, s.q0, s.v0);
  if (!ok.ok()) throw sdk::Error(ok.message());
  return s;
}

sdk::Ability* MujocoCharacter::FindAbility(std::string_view id) {
  if (id == sdk::CharacterAbility::kAbilityId) return static_cast<sdk::CharacterAbility*>(this);
  if (id == sdk::ForceSourceAbility::kAbilityId) {
    return static_cast<sdk::ForceSourceAbility*>(this);
  }
  return nullptr;
}

void MujocoCharacter::GroundForces(const double* q, const double* v,
                                   std::vector<sdk::ExternalForce<double>>& out) const {
  const size_t nc = model_.contacts.size();
  out.assign(nc, sdk::ExternalForce<double>{});
  for (size_t c = 0; c < nc; ++c) out[c].body = model_.contacts[c].body;
  if (nc == 0) return;
  const mjModel* m = mj_.model.get();
  std::lock_guard<std::mutex> lock(scratch_mutex_);
  mjData* d = scratch_.get();
  // the state in MuJoCo's order, no applied force, zero acceleration
  for (size_t i = 0; i < mj_.qpos_of_q.size(); ++i) d->qpos[mj_.qpos_of_q[i]] = q[i];
  for (size_t i = 0; i < mj_.dof_of_v.size(); ++i) {
    d->qvel[mj_.dof_of_v[i]] = v ? v[i] : 0.0;
  }
  mju_zero(d->qfrc_applied, m->nv);
  mju_zero(d->xfrc_applied, 6 * m->nbody);
  mju_zero(d->qacc, m->nv);
  for (int i = 0; i < m->na; ++i) d->act[i] = 0.0;
  mj_inverse(m, d);
  // each contact of a sphere with the ground, rotated from the contact frame (rows: normal,
  // tangents; the normal points from geom1 to geom2) to the world; the force is the one geom2
  // receives, so a sphere that is geom1 gets its opposite
  std::vector<bool> touching(nc, false);
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& con = d->contact[i];
    for (size_t c = 0; c < nc; ++c) {
      const int g = mj_.contact_geom[c];
      if (con.geom1 != g && con.geom2 != g) continue;
      mjtNum local[6];
      mj_contactForce(m, d, i, local);
      Eigen::Vector3d world = Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) {
        world += local[k] * Eigen::Vector3d(con.frame[3 * k], con.frame[3 * k + 1],
                                            con.frame[3 * k + 2]);
      }
      out[c].force += con.geom2 == g ? world : Eigen::Vector3d(-world);
      out[c].point = Eigen::Vector3d(con.pos[0], con.pos[1], con.pos[2]);
      touching[c] = true;
      break;
    }
  }
  for (size_t c = 0; c < nc; ++c) {
    if (touching[c]) continue;
    const int g = mj_.contact_geom[c];
    out[c].point = Eigen::Vector3d(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1],
                                   d->geom_xpos[3 * g + 2] - m->geom_size[3 * g]);
  }
}

void MujocoCharacter::ForcesAt(const sdk::ForceQuery& query, sdk::ForceReport& out) const {
  std::vector<sdk::ExternalForce<double>> forces;
  GroundForces(query.q, query.v, forces);
  for (const sdk::ExternalForce<double>& f : forces) {
    if (!f.force.isZero(0.0)) out.forces.push_back(f);
  }
}

sdk::StateLayout MujocoCharacter::Layout() const { return {model_.nq, model_.nv, model_.nv}; }

void MujocoCharacter::InitState(sdk::StateView state) const {
  std::copy(q0_.begin(), q0_.end(), state.q.begin());
  std::copy(v0_.begin(), v0_.end(), state.v.begin());
  std::fill(state.aux.begin(), state.aux.end(), 0.0);
}

std::vector<sdk::CommandSlot> MujocoCharacter::CommandSlots() const {
  return sdk::CharacterCommandSlots(model_);
}

void MujocoCharacter::DescribeInterface(sdk::Interface& out) {
  sdk::AddCharacterInterface(model_, out);
  sdk::AddContactForceProbes(
      [this](sdk::ConstStateView s, std::vector<sdk::ExternalForce<double>>& f) {
        GroundForces(s.q.data(), s.v.data(), f);
      },
      "held still (MuJoCo's soft contact at zero acceleration)", out);
}

void MujocoCharacter::Draw(sdk::ConstStateView state, sdk::DrawList& out) const {
  sdk::DrawCharacter(model_, state.q.data(), settings_.color, out);
}

void MujocoCharacter::Load(const sdk::StepContext& ctx, sdk::ConstStateView state,
                           std::span<const double> commands) {
  mjModel* m = mj_.model.get();
  mjData* d = data_.get();
  // the world's step and gravity, should they differ from the ones the model was built with
  if (ctx.dt > 0.0 && ctx.dt != dt_) {
    dt_ = ctx.dt;
    m->opt.timestep = dt_ / settings_.substeps;
  }
  m->opt.gravity[0] = ctx.gravity.x;
  m->opt.gravity[1] = ctx.gravity.y;
  m->opt.gravity[2] = ctx.gravity.z;
  d->time = ctx.time;
  // the state, in MuJoCo's order
  for (size_t i = 0; i < mj_.qpos_of_q.size(); ++i) d->qpos[mj_.qpos_of_q[i]] = state.q[i];
  for (size_t i = 0; i < mj_.dof_of_v.size(); ++i) {
    const int dof = mj_.dof_of_v[i];
    d->qvel[dof] = state.v[i];
    d->qfrc_applied[dof] = (unactuated_[i] || i >= commands.size()) ? 0.0 : commands[i];
  }
  // the 'root_force' slot follows 'torque'
  const size_t nv = mj_.dof_of_v.size(), roots = root_velocities_.size();
  if (roots > 0 && commands.size() >= nv + roots) {
    for (size_t k = 0; k < roots; ++k) {
      d->qfrc_applied[mj_.dof_of_v[static_cast<size_t>(root_velocities_[k])]] = commands[nv + k];
    }
  }
  // the warm start is state (aux), everything else mj_forward recomputes
  if (state.aux.size() == static_cast<size_t>(m->nv)) {
    std::copy(state.aux.begin(), state.aux.end(), d->qacc_warmstart);
  } else {
    mju_zero(d->qacc_warmstart, m->nv);
  }
  for (int i = 0; i < m->na; ++i) d->act[i] = 0.0;
}

void MujocoCharacter::Step(const sdk::StepContext& ctx, sdk::StateView state,
                           std::span<const double> commands) {
  Load(ctx, state, commands);
  mjModel* m = mj_.model.get();
  mjData* d = data_.get();
  const int bad_before = BadStateWarnings(d);
  for (int s = 0; s < settings_.substeps; ++s) mj_step(m, d);
  if (BadStateWarnings(d) != bad_before) {
    // MuJoCo blew up and silently reset: hand the kernel a NaN so its guard stops the run and
    // names this simulator and step, instead of continuing from the reset pose
    std::fill(state.v.begin(), state.v.end(), std::numeric_limits<double>::quiet_NaN());
    return;
  }
  // back to the character's order (MuJoCo keeps its quaternions normalised)
  for (size_t i = 0; i < mj_.qpos_of_q.size(); ++i) state.q[i] = d->qpos[mj_.qpos_of_q[i]];
  for (size_t i = 0; i < mj_.dof_of_v.size(); ++i) state.v[i] = d->qvel[mj_.dof_of_v[i]];
  if (state.aux.size() == static_cast<size_t>(m->nv)) {
    std::copy(d->qacc_warmstart, d->qacc_warmstart + m->nv, state.aux.begin());
  }
}

void MujocoCharacter::Accelerations(const sdk::StepContext& ctx, sdk::ConstStateView state,
                                    std::span<const double> commands, std::span<double> out_a) {
  Load(ctx, state, commands);
  mj_forward(mj_.model.get(), data_.get());
  for (size_t i = 0; i < mj_.dof_of_v.size() && i < out_a.size(); ++i) {
    out_a[i] = data_->qacc[mj_.dof_of_v[i]];
  }
}

void MujocoCharacter::Positions(sdk::ConstStateView state, std::vector<glm::dvec3>& out) const {
  sdk::Kinematics<double> kin;
  sdk::ForwardKinematics(model_, state.q.data(), kin);
  out.resize(kin.body.size());
  for (size_t b = 0; b < kin.body.size(); ++b) {
    out[b] = glm::dvec3(kin.body[b].p.x(), kin.body[b].p.y(), kin.body[b].p.z());
  }
}

glm::dvec3 MujocoCharacter::CenterOfMass(sdk::ConstStateView state) const {
  sdk::Kinematics<double> kin;
  sdk::ForwardKinematics(model_, state.q.data(), kin);
  const Eigen::Vector3d c = sdk::CenterOfMass(model_, kin);
  return {c.x(), c.y(), c.z()};
}

}  // namespace choreo::mujoco
