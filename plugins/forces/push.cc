// choreo.forces.push (see push.h).
#include "push.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace choreo::forces {

namespace {

Eigen::Vector3d ToEigen(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

std::string BodyNames(const sdk::CharacterModel& model) {
  std::string names;
  for (const sdk::Body& b : model.bodies) names += (names.empty() ? "" : ", ") + b.name;
  return names;
}

}  // namespace

sdk::FieldList<PushSettings> PushSettings::Fields() {
  using S = PushSettings;
  return sdk::Fields<S>(
      sdk::Field("target", &S::target, "simulator",
                 "The character simulator pushed (choreo.articulated.character or "
                 "choreo.mujoco.character, added earlier)."),
      sdk::Field("body", &S::body,
                 "Name of the body pushed (\"\" = the model's first body, its root)."),
      sdk::Field("point", &S::point, "m", sdk::kAnyReal,
                 "Where the force acts, in the body's frame (default its origin, at its joint)."),
      sdk::Field("force", &S::force, "N", sdk::kAnyReal,
                 "The force of the step and pulse profiles, in the 'frame' axes.",
                 CHOREO_PARAM_LIVE),
      sdk::EnumField("frame", &S::frame, "world|body",
                     "The axes 'force' and 'forces' are given in: the world's, or the body's "
                     "(turning with it)."),
      sdk::EnumField("profile", &S::profile, "step|pulse|profile",
                     "When the force is on: from 'start' on (step), for 'duration' from 'start' "
                     "(pulse), or piecewise linear through 'times' and 'forces' (profile)."),
      sdk::Field("start", &S::start, "s", {-1e9, 1e9},
                 "World time the step or pulse begins; the profile's times are counted from it.",
                 CHOREO_PARAM_LIVE),
      sdk::Field("duration", &S::duration, "s", {0.0, 1e9}, "Length of the pulse."),
      sdk::Field("times", &S::times, "s", {-1e9, 1e9},
                 "Profile knots after 'start', strictly increasing (at least 2)."),
      sdk::Field("forces", &S::forces, "N", sdk::kAnyReal,
                 "The profile's force at each knot, in the 'frame' axes (one per time)."),
      sdk::Field("applied", &S::applied,
                 "Push the character (true), or only tell estimators of the load, which then "
                 "misjudge it (false: a box the character believes heavier than it is)."));
}

Push::Push(const PushSettings& settings, sdk::Host& host) : settings_(settings) {
  const sdk::ObjectRef& target = settings_.target;
  model_ = &sdk::TargetCharacter(host, target, "this push");
  if (!settings_.body.empty()) {
    const auto& bodies = model_->bodies;
    auto it = std::find_if(bodies.begin(), bodies.end(),
                           [&](const sdk::Body& b) { return b.name == settings_.body; });
    if (it == bodies.end()) {
      throw sdk::Error("parameter 'body' = '" + settings_.body + "' is not a body of character '" +
                       target.name + "' (model '" + model_->name +
                       "'); its bodies: " + BodyNames(*model_));
    }
    body_ = static_cast<int>(it - bodies.begin());
  }
  if (settings_.profile == PushProfile::kProfile) {
    const std::vector<double>& t = settings_.times;
    if (t.size() < 2) {
      throw sdk::Error("parameter 'times' = " + sdk::FormatValue(sdk::Value{t}) + " has " +
                       std::to_string(t.size()) + " knots; profile = 'profile' needs at least 2");
    }
    for (size_t i = 1; i < t.size(); ++i) {
      if (!(t[i] > t[i - 1])) {
        throw sdk::Error("parameter 'times' = " + sdk::FormatValue(sdk::Value{t}) +
                         " is not strictly increasing: element " + std::to_string(i) + " (" +
                         sdk::FormatValue(sdk::Value{t[i]}) + ") follows " +
                         sdk::FormatValue(sdk::Value{t[i - 1]}));
      }
    }
    if (settings_.forces.size() != t.size()) {
      throw sdk::Error("parameter 'forces' has " + std::to_string(settings_.forces.size()) +
                       " values and 'times' has " + std::to_string(t.size()) +
                       "; give one force per time");
    }
  }
  const std::vector<bool> unactuated = model_->UnactuatedVelocities();
  for (size_t i = 0; i < unactuated.size(); ++i) {
    if (unactuated[i]) root_velocities_.push_back(static_cast<int>(i));
  }
  tau_.assign(static_cast<size_t>(model_->nv), 0.0);
}

void Push::InitState(sdk::StateView state) const {
  std::fill(state.aux.begin(), state.aux.end(), 0.0);
}

sdk::Status Push::Prepare(sdk::PrepareContext& scene) {
  auto index = scene.IndexOf(settings_.target);
  if (!index.ok()) return index.status();
  target_index_ = index.value();
  // a load only told to estimators binds nothing: the character cannot tell it is there
  if (!settings_.applied) return sdk::Status::Ok();
  // a kinematic character (choreo.motion.playback) has a model but nothing to push
  auto torque = scene.BindCommand(settings_.target, "torque");
  if (!torque.ok()) {
    return sdk::Status::Error("parameter 'target' = '" + settings_.target.name +
                              "' cannot be pushed: " + torque.status().message() +
                              " (allowed: choreo.articulated.character or "
                              "choreo.mujoco.character)");
  }
  torque_ = torque.value();
  if (!root_velocities_.empty()) {
    auto root = scene.BindCommand(settings_.target, "root_force");
    if (!root.ok()) return root.status();
    root_force_ = root.value();
    if (root_force_.size != static_cast<int32_t>(root_velocities_.size())) {
      return sdk::Status::Error("the 'root_force' slot of '" + settings_.target.name + "' has " +
                                std::to_string(root_force_.size) + " values; its model has " +
                                std::to_string(root_velocities_.size()) + " root velocities");
    }
  }
  return sdk::Status::Ok();
}

Eigen::Vector3d Push::ForceInFrame(double t) const {
  const double s = t - settings_.start;
  switch (settings_.profile) {
    case PushProfile::kStep:
      return s >= 0.0 ? ToEigen(settings_.force) : Eigen::Vector3d::Zero();
    case PushProfile::kPulse:
      return s >= 0.0 && s < settings_.duration ? ToEigen(settings_.force)
                                                : Eigen::Vector3d::Zero();
    case PushProfile::kProfile: {
      const std::vector<double>& k = settings_.times;
      if (s < k.front() || s > k.back()) return Eigen::Vector3d::Zero();
      // the segment [k[i-1], k[i]] holding s
      const size_t i = std::max<size_t>(
          1, static_cast<size_t>(std::upper_bound(k.begin(), k.end(), s) - k.begin()));
      const size_t hi = std::min(i, k.size() - 1);
      const double u = (s - k[hi - 1]) / (k[hi] - k[hi - 1]);
      return (1.0 - u) * ToEigen(settings_.forces[hi - 1]) + u * ToEigen(settings_.forces[hi]);
    }
  }
  return Eigen::Vector3d::Zero();
}

sdk::ExternalForce<double> Push::WorldForce(double t, const double* q,
                                            sdk::Kinematics<double>& kin) const {
  sdk::ForwardKinematics(*model_, q, kin);
  const sdk::Pose<double>& pose = kin.body[static_cast<size_t>(body_)];
  sdk::ExternalForce<double> f;
  f.body = body_;
  f.point = pose.p + pose.R * ToEigen(settings_.point);
  const Eigen::Vector3d local = ForceInFrame(t);
  f.force = settings_.frame == PushFrame::kBody ? Eigen::Vector3d(pose.R * local) : local;
  return f;
}

void Push::Compute(const sdk::StepContext& ctx, sdk::StateView state, sdk::CommandView commands) {
  const sdk::ConstStateView body = ctx.world->StateOf(target_index_);
  const sdk::ExternalForce<double> f = WorldForce(ctx.time, body.q.data(), kin_);
  std::copy(f.force.data(), f.force.data() + 3, state.aux.begin());
  std::copy(f.point.data(), f.point.data() + 3, state.aux.begin() + 3);
  if (!torque_.bound() || f.force.isZero(0.0)) return;
  // Jᵀf; the characters ignore the torque slot on root velocities, which root_force carries
  std::fill(tau_.begin(), tau_.end(), 0.0);
  sdk::AddGeneralizedForce(*model_, body.q.data(), std::span(&f, 1), ws_, tau_.data());
  std::span<double> torque = commands[torque_];
  for (size_t i = 0; i < tau_.size(); ++i) torque[i] += tau_[i];
  if (root_force_.bound()) {
    std::span<double> root = commands[root_force_];
    for (size_t k = 0; k < root_velocities_.size(); ++k) {
      root[k] += tau_[static_cast<size_t>(root_velocities_[k])];
    }
  }
}

void Push::ForcesAt(const sdk::ForceQuery& query, sdk::ForceReport& out) const {
  if (ForceInFrame(query.time).isZero(0.0)) return;
  std::lock_guard<std::mutex> lock(query_mutex_);
  out.forces.push_back(WorldForce(query.time, query.q, query_kin_));
}

void Push::DescribeInterface(sdk::Interface& out) {
  out.probes.push_back({"world_force",
                        "The world force (N, 3) of the last step, at the state it began with; "
                        "reported even when 'applied' is false.",
                        [](sdk::ConstStateView s, sdk::ProbeValue& v) {
                          v.data.assign(s.aux.begin(), s.aux.begin() + 3);
                          v.shape = {3};
                        },
                        true});
  out.probes.push_back({"world_point",
                        "The world point (m, 3) the force of the last step acted at.",
                        [](sdk::ConstStateView s, sdk::ProbeValue& v) {
                          v.data.assign(s.aux.begin() + 3, s.aux.begin() + 6);
                          v.shape = {3};
                        },
                        true});
}

sdk::Status Push::SetLiveParam(std::string_view name, const sdk::Value& value) {
  return sdk::SetLiveField(settings_, name, value);
}

void Push::Draw(sdk::ConstStateView state, sdk::DrawList& out) const {
  if (state.aux.size() < 6) return;
  const glm::dvec3 f(state.aux[0], state.aux[1], state.aux[2]);
  const glm::dvec3 p(state.aux[3], state.aux[4], state.aux[5]);
  if (f == glm::dvec3(0.0)) return;
  // the arrow pushes into the point: a shaft 1 cm per newton behind it and a ball at its tip;
  // red when it pushes, blue when it is only told to estimators
  const sdk::Color colour =
      settings_.applied ? sdk::Color(0.9, 0.15, 0.1, 1.0) : sdk::Color(0.2, 0.4, 0.9, 1.0);
  out.Cylinder(p - 0.01 * f, p, 0.008, colour);
  out.Sphere(p, 0.02, colour);
}

sdk::Ability* Push::FindAbility(std::string_view id) {
  if (id == sdk::ForceSourceAbility::kAbilityId) return static_cast<sdk::ForceSourceAbility*>(this);
  return nullptr;
}

}  // namespace choreo::forces
