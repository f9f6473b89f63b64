// choreo.articulated.character (see character.h).
#include "character.h"

#include <algorithm>
#include <cmath>

#include "choreo/sdk/dynamics.h"
#include "choreo/sdk/kinematics.h"

namespace choreo::articulated {

namespace {

// aux state per contact point: the tangential spring's anchor (x, y, z on the plane) and whether
// it is set (1) or not (0)
constexpr int kAuxPerContact = 4;

sdk::CharacterModel LoadOrThrow(const ArticulatedSettings& settings, sdk::Host& host) {
  auto model = sdk::LoadCharacterFromSettings(host, settings.character);
  if (!model.ok()) throw sdk::Error(model.status().message());
  const double extra = settings.joint_damping;
  for (sdk::Body& b : model.value().bodies) {
    if (b.parent >= 0 || (b.joint.type != sdk::JointType::kFree && b.joint.type != sdk::JointType::kFreeEuler)) {
      b.joint.damping += extra;
    }
  }
  return std::move(model).value();
}

ContactSettings ContactOf(const ArticulatedSettings& settings) {
  ContactSettings c = settings.contact;
  c.ground = settings.character.ground_contact;
  return c;
}

}  // namespace

sdk::FieldList<ArticulatedSettings> ArticulatedSettings::Fields() {
  using S = ArticulatedSettings;
  using C = ContactSettings;
  return sdk::Fields<S>(
      sdk::Embed(&S::character),
      sdk::Embed(
          &S::contact,
          sdk::Fields<C>(sdk::Field("contact_stiffness", &C::stiffness, "N/m", {1.0, 1e9},
                                    "Normal and tangential spring of each contact point against a "
                                    "ground plane."),
                         sdk::Field("contact_damping", &C::damping, "N*s/m", {0.0, 1e7},
                                    "Normal and tangential damper of each contact point."),
                         sdk::Field("friction_scale", &C::friction_scale, "1", {0.0, 100.0},
                                    "Multiplies the plane's Coulomb friction coefficient.",
                                    CHOREO_PARAM_LIVE))),
      sdk::Field("joint_damping", &S::joint_damping, "N*m*s/rad", {0.0, 1e6},
                 "Viscous damping added to every joint's own (a limp ragdoll comes to rest with "
                 "~1)."),
      sdk::Embed(
          &S::contact,
          sdk::Fields<C>(sdk::Field("joint_limits", &C::joint_limits,
                                    "Push joints back inside their limits with a stiff spring."),
                         sdk::Field("limit_stiffness", &C::limit_stiffness, "N*m/rad", {0.0, 1e9},
                                    "Spring past a joint limit (N/m on prismatic joints)."),
                         sdk::Field("limit_damping", &C::limit_damping, "N*m*s/rad", {0.0, 1e7},
                                    "Damper while past a joint limit (only against the outward "
                                    "motion)."))));
}

ArticulatedCharacter::ArticulatedCharacter(const ArticulatedSettings& settings, sdk::Host& host)
    : ArticulatedCharacter(LoadOrThrow(settings, host), ContactOf(settings)) {
  host_ = &host;
  self_.name = host.Name();
  sdk::Status ok = sdk::InitialCharacterState(model_, settings.character, q0_, v0_);
  if (!ok.ok()) throw sdk::Error(ok.message());
  const ArticulatedSettings defaults;
  given_.contacts = settings.contact.stiffness != defaults.contact.stiffness ||
                    settings.contact.damping != defaults.contact.damping;
  given_.limits = settings.contact.limit_stiffness != defaults.contact.limit_stiffness ||
                  settings.contact.limit_damping != defaults.contact.limit_damping;
  given_.damping = settings.joint_damping != defaults.joint_damping;
  FitToStep(host.TimeStep());
}

ArticulatedCharacter::ArticulatedCharacter(sdk::CharacterModel model,
                                           const ContactSettings& contact, double dt)
    : model_(std::move(model)), dyn_(model_), contact_(contact) {
  const Eigen::VectorXd n = model_.NeutralQ();
  q0_.assign(n.data(), n.data() + n.size());
  v0_.assign(static_cast<size_t>(model_.nv), 0.0);
  unactuated_ = model_.UnactuatedVelocities();
  for (int i = 0; i < model_.nv; ++i) {
    if (unactuated_[static_cast<size_t>(i)]) root_velocities_.push_back(i);
  }
  for (const sdk::ContactPoint& c : model_.contacts) contact_link_.push_back(dyn_.BodyLink(c.body));
  tau_.assign(static_cast<size_t>(model_.nv), 0.0);
  dyn_.Resize(ws_);
  dyn_.Resize(query_ws_);
  self_.name = model_.name;
  FitToStep(dt);
}

void ArticulatedCharacter::FitToStep(double dt) {
  const size_t nc = model_.contacts.size(), nv = static_cast<size_t>(model_.nv);
  contact_k_.assign(nc, contact_.stiffness);
  contact_c_.assign(nc, contact_.damping);
  limit_k_.assign(nv, contact_.limit_stiffness);
  limit_c_.assign(nv, contact_.limit_damping);
  damping_.assign(nv, 0.0);
  std::vector<bool> limited(nv, false);
  for (size_t b = 0; b < model_.bodies.size(); ++b) {
    const sdk::Joint& j = model_.bodies[b].joint;
    for (int k = 0; k < sdk::JointNv(j.type); ++k) {
      const size_t i = static_cast<size_t>(model_.v_index[b] + k);
      damping_[i] = j.damping;
      limited[i] = contact_.joint_limits && !j.lower.empty();
    }
  }
  if (!(dt > 0.0)) return;
  // fitted at the start pose (StableStiffness, StableDamping)
  int lowered = 0, damping_lowered = 0;
  const Eigen::VectorXd inertia = sdk::EffectiveInertias(model_, q0_.data());
  for (size_t i = 0; i < nv; ++i) {
    const double I = inertia[static_cast<Eigen::Index>(i)];
    const double k = std::min(limit_k_[i], sdk::StableStiffness(I, dt));
    const double c = std::min(limit_c_[i], sdk::StableDamping(I, dt));
    lowered += limited[i] && (k < limit_k_[i] || c < limit_c_[i]) ? 1 : 0;
    limit_k_[i] = k, limit_c_[i] = c;
    const double d = std::min(damping_[i], sdk::StableDamping(I, dt));
    damping_lowered += d < damping_[i] ? 1 : 0;
    damping_[i] = d;
  }
  std::vector<int> per_body(model_.bodies.size(), 0);
  for (const sdk::ContactPoint& cp : model_.contacts) ++per_body[static_cast<size_t>(cp.body)];
  int contacts_lowered = 0;
  const std::vector<double> masses = dyn_.EffectiveMasses(model_, q0_.data(), Eigen::Vector3d::UnitZ());
  for (size_t c = 0; c < nc; ++c) {
    const sdk::ContactPoint& cp = model_.contacts[c];
    // the body's contact points push in parallel, so each gets its share of the mass
    const double m = masses[c] / per_body[static_cast<size_t>(cp.body)];
    const double k = std::min(contact_k_[c], sdk::StableStiffness(m, dt));
    const double d = std::min(contact_c_[c], sdk::StableDamping(m, dt));
    contacts_lowered += (k < contact_k_[c] || d < contact_c_[c]) ? 1 : 0;
    contact_k_[c] = k, contact_c_[c] = d;
  }
  if ((lowered > 0 || contacts_lowered > 0 || damping_lowered > 0) && host_) {
    // the defaults are lowered routinely on light bodies; lowering a value the scene gave is a
    // warning
    const bool given = (lowered > 0 && given_.limits) || (contacts_lowered > 0 && given_.contacts) ||
                       (damping_lowered > 0 && given_.damping);
    host_->Log(given ? sdk::LogLevel::kWarning : sdk::LogLevel::kInfo,
               "for a stable step of " + std::to_string(dt) + " s, the limit springs of " +
                   std::to_string(lowered) + " limited velocities, the joint damping of " +
                   std::to_string(damping_lowered) + " velocities and the springs of " +
                   std::to_string(contacts_lowered) +
                   " contact points are softer than asked (probes 'limit_gains', 'joint_damping', "
                   "'contact_gains')");
  }
}

sdk::StateLayout ArticulatedCharacter::Layout() const {
  return {model_.nq, model_.nv, static_cast<int32_t>(kAuxPerContact * model_.contacts.size())};
}

void ArticulatedCharacter::InitState(sdk::StateView state) const {
  std::copy(q0_.begin(), q0_.end(), state.q.begin());
  std::copy(v0_.begin(), v0_.end(), state.v.begin());
  std::fill(state.aux.begin(), state.aux.end(), 0.0);
}

std::vector<sdk::CommandSlot> ArticulatedCharacter::CommandSlots() const {
  return sdk::CharacterCommandSlots(model_);
}

sdk::Status ArticulatedCharacter::Prepare(sdk::PrepareContext& scene) {
  (void)scene;
  RefreshPlanes();
  return sdk::Status::Ok();
}

void ArticulatedCharacter::OnRestore(sdk::ConstStateView state) {
  (void)state;
  RefreshPlanes();
}

void ArticulatedCharacter::AddPlane(const glm::dvec3& point, const glm::dvec3& normal,
                                    double friction) {
  planes_.push_back({Eigen::Vector3d(point.x, point.y, point.z),
                     Eigen::Vector3d(normal.x, normal.y, normal.z).normalized(), friction});
}

void ArticulatedCharacter::RefreshPlanes() {
  if (!host_ || !contact_.ground) return;
  const sdk::GeometryService& geo = host_->Geometry();
  if (geo.Version() == planes_version_) return;
  planes_.clear();
  geo.ForEach([&](sdk::ShapeId, const sdk::Shape& shape) {
    if (shape.type == sdk::ShapeType::kPlane) {
      AddPlane(shape.position, shape.axis, shape.friction);
    }
  });
  planes_version_ = geo.Version();
}

void ArticulatedCharacter::JointForces(sdk::ConstStateView state, std::span<const double> commands,
                                       double* tau) const {
  const int nv = model_.nv;
  for (int i = 0; i < nv; ++i) {
    tau[i] = unactuated_[static_cast<size_t>(i)] || commands.empty() ? 0.0 : commands[static_cast<size_t>(i)];
  }
  // the 'root_force' slot follows 'torque'
  const size_t roots = root_velocities_.size();
  if (roots > 0 && commands.size() >= static_cast<size_t>(nv) + roots) {
    for (size_t k = 0; k < roots; ++k) {
      tau[root_velocities_[k]] += commands[static_cast<size_t>(nv) + k];
    }
  }
  for (size_t b = 0; b < model_.bodies.size(); ++b) {
    const sdk::Joint& j = model_.bodies[b].joint;
    const int v0 = model_.v_index[b], q0 = model_.q_index[b];
    const int n = sdk::JointNv(j.type);
    for (int k = 0; k < n; ++k) {
      tau[v0 + k] -= damping_[static_cast<size_t>(v0 + k)] * state.v[static_cast<size_t>(v0 + k)];
    }
    if (contact_.joint_limits && !j.lower.empty()) {
      // revolute, prismatic and euler3 have q and v aligned one to one
      for (int k = 0; k < n; ++k) {
        const double x = state.q[static_cast<size_t>(q0 + k)];
        const double xd = state.v[static_cast<size_t>(v0 + k)];
        const double lo = j.lower[static_cast<size_t>(k)], hi = j.upper[static_cast<size_t>(k)];
        double t = 0.0;
        const double lk = limit_k_[static_cast<size_t>(v0 + k)], lc = limit_c_[static_cast<size_t>(v0 + k)];
        if (x < lo) t = lk * (lo - x) - lc * std::min(xd, 0.0);
        if (x > hi) t = lk * (hi - x) - lc * std::max(xd, 0.0);
        tau[v0 + k] += t;
      }
    }
  }
}

bool ArticulatedCharacter::ContactForce(size_t c, const double* anchor,
                                        const DynamicsWorkspace& ws, Eigen::Vector3d& out_force,
                                        Eigen::Vector3d& out_point) const {
  const sdk::ContactPoint& cp = model_.contacts[c];
  const int link = contact_link_[c];
  const Eigen::Vector3d x =
      ws.p[static_cast<size_t>(link)] + ws.R[static_cast<size_t>(link)] * cp.position;
  for (const Plane& plane : planes_) {
    const double depth = cp.radius - (x - plane.point).dot(plane.normal);
    if (depth <= 0.0) continue;
    const Eigen::Vector3d vel = dyn_.PointVelocity(ws, link, cp.position);
    const double vn = vel.dot(plane.normal);
    const double k = contact_k_[c], cd = contact_c_[c];
    const double fn = std::max(0.0, k * depth - cd * vn);
    const Eigen::Vector3d touch = x - cp.radius * plane.normal;  // lowest point of the sphere
    const Eigen::Vector3d vt = vel - vn * plane.normal;
    Eigen::Vector3d ft = -cd * vt;
    if (anchor && anchor[3] > 0.0) {
      Eigen::Vector3d d = touch - Eigen::Vector3d(anchor[0], anchor[1], anchor[2]);
      d -= d.dot(plane.normal) * plane.normal;
      ft -= k * d;
    }
    const double limit = plane.friction * contact_.friction_scale * fn;
    const double len = ft.norm();
    if (len > limit) ft *= limit / len;
    out_force = fn * plane.normal + ft;
    out_point = touch;
    return true;  // one plane per contact point: the first it touches
  }
  return false;
}

void ArticulatedCharacter::ContactForces(sdk::ConstStateView state, DynamicsWorkspace& ws) const {
  if (!contact_.ground || planes_.empty()) return;
  Eigen::Vector3d f, point;
  for (size_t c = 0; c < model_.contacts.size(); ++c) {
    const double* anchor = state.aux.data() + kAuxPerContact * c;
    if (ContactForce(c, anchor, ws, f, point)) dyn_.AddWorldForce(ws, contact_link_[c], point, f);
  }
}

void ArticulatedCharacter::GroundForces(const double* q, const double* v,
                                        std::span<const double> aux,
                                        std::vector<sdk::ExternalForce<double>>& out) const {
  const size_t nc = model_.contacts.size();
  out.assign(nc, sdk::ExternalForce<double>{});
  for (size_t c = 0; c < nc; ++c) out[c].body = model_.contacts[c].body;
  if (!contact_.ground || planes_.empty() || nc == 0) return;
  std::lock_guard<std::mutex> lock(query_mutex_);
  if (!v) {
    query_v_.assign(static_cast<size_t>(model_.nv), 0.0);
    v = query_v_.data();
  }
  dyn_.Kinematics(q, v, query_ws_, true);
  const bool anchors = aux.size() >= kAuxPerContact * nc;
  for (size_t c = 0; c < nc; ++c) {
    const double* anchor = anchors ? aux.data() + kAuxPerContact * c : nullptr;
    if (!ContactForce(c, anchor, query_ws_, out[c].force, out[c].point)) {
      // off the ground: no force, at the sphere's lowest point all the same
      const int link = contact_link_[c];
      out[c].point = query_ws_.p[static_cast<size_t>(link)] +
                     query_ws_.R[static_cast<size_t>(link)] * model_.contacts[c].position;
      out[c].point -= model_.contacts[c].radius * planes_.front().normal;
    }
  }
}

void ArticulatedCharacter::ForcesAt(const sdk::ForceQuery& query, sdk::ForceReport& out) const {
  std::vector<sdk::ExternalForce<double>> forces;
  GroundForces(query.q, query.v, query.own.aux, forces);
  for (const sdk::ExternalForce<double>& f : forces) {
    if (!f.force.isZero(0.0)) out.forces.push_back(f);
  }
}

void ArticulatedCharacter::Accelerations(const sdk::StepContext& ctx, sdk::ConstStateView state,
                                         std::span<const double> commands,
                                         std::span<double> out_a) {
  // world poses serve the contacts only
  const bool contacts = contact_.ground && !planes_.empty() && !model_.contacts.empty();
  dyn_.Kinematics(state.q.data(), state.v.data(), ws_, contacts);
  if (contacts) ContactForces(state, ws_);
  JointForces(state, commands, tau_.data());
  dyn_.ForwardDynamics(tau_.data(), Eigen::Vector3d(ctx.gravity.x, ctx.gravity.y, ctx.gravity.z),
                       ws_, out_a.data());
}

void ArticulatedCharacter::Integrate(std::span<double> q, std::span<const double> v,
                                     double dt) const {
  model_.Integrate(q.data(), v.data(), dt);
}

bool ArticulatedCharacter::Jacobian(const sdk::StepContext& ctx, sdk::ConstStateView state,
                                    std::span<const double> commands, sdk::SparseTriplets& out_dadq,
                                    sdk::SparseTriplets& out_dadv) {
  // central differences of the ABA: nv is small (≤ a few hundred), and q is perturbed along the
  // tangent space so quaternions stay on the manifold
  const int nv = model_.nv;
  out_dadq.Clear(nv, nv);
  out_dadv.Clear(nv, nv);
  std::vector<double> q(state.q.begin(), state.q.end()), v(state.v.begin(), state.v.end());
  std::vector<double> ap(static_cast<size_t>(nv)), am(static_cast<size_t>(nv)), e(static_cast<size_t>(nv), 0.0);
  const double h = 1e-6;
  auto eval = [&](const std::vector<double>& qq, const std::vector<double>& vv, std::vector<double>& out) {
    Accelerations(ctx, sdk::ConstStateView(qq, vv, state.aux), commands, out);
  };
  for (int j = 0; j < nv; ++j) {
    e.assign(static_cast<size_t>(nv), 0.0);
    e[static_cast<size_t>(j)] = 1.0;
    std::vector<double> qp = q, qm = q;
    model_.Integrate(qp.data(), e.data(), h);
    model_.Integrate(qm.data(), e.data(), -h);
    eval(qp, v, ap);
    eval(qm, v, am);
    for (int i = 0; i < nv; ++i) {
      const double d = (ap[static_cast<size_t>(i)] - am[static_cast<size_t>(i)]) / (2.0 * h);
      if (d != 0.0) out_dadq.Add(i, j, d);
    }
    std::vector<double> vp = v, vm = v;
    vp[static_cast<size_t>(j)] += h;
    vm[static_cast<size_t>(j)] -= h;
    eval(q, vp, ap);
    eval(q, vm, am);
    for (int i = 0; i < nv; ++i) {
      const double d = (ap[static_cast<size_t>(i)] - am[static_cast<size_t>(i)]) / (2.0 * h);
      if (d != 0.0) out_dadv.Add(i, j, d);
    }
  }
  return true;
}

void ArticulatedCharacter::Project(const sdk::StepContext& ctx, sdk::ConstStateView before,
                                   sdk::StateView after) {
  (void)ctx, (void)before;
  model_.NormalizeQuaternions(after.q.data());
  RefreshPlanes();
  if (!contact_.ground || model_.contacts.empty()) return;
  // move the friction anchors: set on touch-down, dragged along while sliding, cleared on lift-off
  dyn_.Kinematics(after.q.data(), after.v.data(), ws_);
  for (size_t c = 0; c < model_.contacts.size(); ++c) {
    const sdk::ContactPoint& cp = model_.contacts[c];
    const int link = contact_link_[c];
    const Eigen::Vector3d x = ws_.p[static_cast<size_t>(link)] + ws_.R[static_cast<size_t>(link)] * cp.position;
    double* anchor = after.aux.data() + kAuxPerContact * c;
    bool touching = false;
    for (const Plane& plane : planes_) {
      const double depth = cp.radius - (x - plane.point).dot(plane.normal);
      if (depth <= 0.0) continue;
      touching = true;
      const Eigen::Vector3d touch = x - cp.radius * plane.normal;
      if (anchor[3] <= 0.0) {
        anchor[0] = touch.x(), anchor[1] = touch.y(), anchor[2] = touch.z();
        anchor[3] = 1.0;
        break;
      }
      const Eigen::Vector3d vel = dyn_.PointVelocity(ws_, link, cp.position);
      const double fn = std::max(0.0, contact_k_[c] * depth - contact_c_[c] * vel.dot(plane.normal));
      Eigen::Vector3d d = touch - Eigen::Vector3d(anchor[0], anchor[1], anchor[2]);
      d -= d.dot(plane.normal) * plane.normal;
      const double limit = plane.friction * contact_.friction_scale * fn / contact_k_[c];
      const double len = d.norm();
      if (len > limit) {
        // sliding: the anchor follows so the spring holds exactly the Coulomb limit
        const Eigen::Vector3d a = touch - (len > 0.0 ? Eigen::Vector3d(d * (limit / len)) : Eigen::Vector3d::Zero());
        anchor[0] = a.x(), anchor[1] = a.y(), anchor[2] = a.z();
      }
      break;
    }
    if (!touching) std::fill(anchor, anchor + kAuxPerContact, 0.0);
  }
}

void ArticulatedCharacter::Positions(sdk::ConstStateView state, std::vector<glm::dvec3>& out) const {
  sdk::Kinematics<double> kin;
  sdk::ForwardKinematics(model_, state.q.data(), kin);
  out.clear();
  for (const sdk::Pose<double>& p : kin.body) out.emplace_back(p.p.x(), p.p.y(), p.p.z());
}

glm::dvec3 ArticulatedCharacter::CenterOfMass(sdk::ConstStateView state) const {
  sdk::Kinematics<double> kin;
  sdk::ForwardKinematics(model_, state.q.data(), kin);
  const Eigen::Vector3d c = sdk::CenterOfMass(model_, kin);
  return {c.x(), c.y(), c.z()};
}

double ArticulatedCharacter::Energy(sdk::ConstStateView state, const glm::dvec3& gravity) const {
  sdk::Kinematics<double> kin;
  sdk::ForwardKinematics(model_, state.q.data(), kin);
  std::vector<sdk::BodyVelocity<double>> vel;
  sdk::BodyVelocities(model_, kin, state.v.data(), vel);
  const Eigen::Vector3d g(gravity.x, gravity.y, gravity.z);
  double e = 0.0;
  for (size_t b = 0; b < model_.bodies.size(); ++b) {
    const sdk::Body& body = model_.bodies[b];
    if (body.mass <= 0.0) continue;
    const Eigen::Matrix3d& R = kin.body[b].R;
    const Eigen::Vector3d r = R * body.com;
    const Eigen::Vector3d cdot = vel[b].v + vel[b].omega.cross(r);
    const Eigen::Vector3d wl = R.transpose() * vel[b].omega;
    e += 0.5 * body.mass * cdot.squaredNorm() + 0.5 * wl.dot(body.inertia * wl);
    e -= body.mass * g.dot(kin.body[b].p + r);
  }
  // rotor inertia of the joints
  for (size_t b = 0; b < model_.bodies.size(); ++b) {
    const sdk::Joint& j = model_.bodies[b].joint;
    for (int k = 0; k < sdk::JointNv(j.type); ++k) {
      const double w = state.v[static_cast<size_t>(model_.v_index[b] + k)];
      e += 0.5 * j.armature * w * w;
    }
  }
  return e;
}

void ArticulatedCharacter::DescribeInterface(sdk::Interface& out) {
  sdk::AddCharacterInterface(model_, out);
  out.probes.push_back({"energy",
                        "Kinetic + gravitational energy (J); contact and limit springs excluded.",
                        [this](sdk::ConstStateView s, sdk::ProbeValue& v) {
                          v.data = {Energy(s, host_ ? host_->Gravity() : glm::dvec3(0.0, 0.0, -9.81))};
                          v.shape = {};
                        },
                        true});
  sdk::AddContactForceProbes(
      [this](sdk::ConstStateView s, std::vector<sdk::ExternalForce<double>>& f) {
        GroundForces(s.q.data(), s.v.data(), s.aux, f);
      },
      "by the penalty and friction law the step applies", out);
  out.probes.push_back({"contact_gains", "Stiffness (N/m) and damping (N·s/m) of each contact point in use (contacts × 2).",
                        [this](sdk::ConstStateView, sdk::ProbeValue& v) {
                          v.data.clear();
                          for (size_t c = 0; c < contact_k_.size(); ++c) v.data.insert(v.data.end(), {contact_k_[c], contact_c_[c]});
                          v.shape = {static_cast<int64_t>(contact_k_.size()), 2};
                        },
                        false});
  out.probes.push_back({"limit_gains", "Joint-limit stiffness and damping per velocity in use (nv × 2).",
                        [this](sdk::ConstStateView, sdk::ProbeValue& v) {
                          v.data.clear();
                          for (size_t i = 0; i < limit_k_.size(); ++i) v.data.insert(v.data.end(), {limit_k_[i], limit_c_[i]});
                          v.shape = {static_cast<int64_t>(limit_k_.size()), 2};
                        },
                        false});
  out.probes.push_back({"joint_damping", "Joint damping per velocity in use (nv), after the stability fit.",
                        [this](sdk::ConstStateView, sdk::ProbeValue& v) {
                          v.data = damping_;
                          v.shape = {static_cast<int64_t>(damping_.size())};
                        },
                        false});
  out.probes.push_back({"mass_matrix", "Joint-space mass matrix H(q) (nv × nv), composite rigid body.",
                        [this](sdk::ConstStateView s, sdk::ProbeValue& v) {
                          const Eigen::MatrixXd H = sdk::MassMatrix(model_, s.q.data());
                          v.data.resize(static_cast<size_t>(H.size()));
                          Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
                              v.data.data(), H.rows(), H.cols()) = H;
                          v.shape = {H.rows(), H.cols()};
                        },
                        false});
}

sdk::Status ArticulatedCharacter::SetLiveParam(std::string_view name, const sdk::Value& value) {
  if (name == "friction_scale") {
    contact_.friction_scale = std::get<double>(value);
    return sdk::Status::Ok();
  }
  return sdk::Status::Error("parameter '" + std::string(name) + "' cannot change while running");
}

void ArticulatedCharacter::Draw(sdk::ConstStateView state, sdk::DrawList& out) const {
  sdk::DrawCharacter(model_, state.q.data(), {0.85, 0.55, 0.35, 1.0}, out);
}

sdk::Ability* ArticulatedCharacter::FindAbility(std::string_view id) {
  if (id == sdk::CharacterAbility::kAbilityId) return static_cast<sdk::CharacterAbility*>(this);
  if (id == sdk::ForceSourceAbility::kAbilityId) {
    return static_cast<sdk::ForceSourceAbility*>(this);
  }
  return nullptr;
}

}  // namespace choreo::articulated
