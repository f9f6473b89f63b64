// choreo.motion.playback (see playback.h).
#include "playback.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "choreo/sdk/bvh.h"

namespace choreo::motion {

namespace {

// aux: the source of the pose shown (0 motion, 1 set_pose, 2 q_target), the motion time shown,
// whether set_pose holds a pose (1) or not (0), then that pose (nq)
constexpr int kAuxSource = 0, kAuxMotionTime = 1, kAuxHeld = 2, kAuxPose = 3;

std::string Trim(std::string_view s) {
  const size_t b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return "";
  const size_t e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

// the motion's file, or what it is when it was made in memory
std::string MotionName(const sdk::Motion& m) {
  return m.source.empty() ? "a motion of " + std::to_string(m.frame_count()) + " frames" : m.source;
}

sdk::Motion LoadOrThrow(const PlaybackSettings& settings, sdk::Host& host) {
  auto motion = LoadPlaybackMotion(settings, host);
  if (!motion.ok()) throw sdk::Error(motion.status().message());
  return std::move(motion).value();
}

std::string Names(const sdk::CharacterModel& model) {
  std::string names;
  const std::vector<std::string> list = model.CoordinateNames();
  for (size_t i = 0; i < list.size() && i < 8; ++i) names += (i ? ", " : "") + list[i];
  if (list.size() > 8) names += ", ...";
  return names;
}

}  // namespace

sdk::FieldList<PlaybackSettings> PlaybackSettings::Fields() {
  using S = PlaybackSettings;
  return sdk::Fields<S>(
      sdk::MotionField("motion", &S::motion,
                       "The motion played: a choreo.Motion (choreo.read_bvh(path, scale=...)) or "
                       "the path of a BVH file in centimetres, Y up (\"\" = none: the model's "
                       "neutral pose, or what 'q_target' and set_pose give)."),
      sdk::Field("model", &S::model,
                 "The character shown: \"\" = the motion's own skeleton (the built-in human "
                 "without a motion), or a built-in name, .bvh or MJCF .xml file whose "
                 "bodies match the motion's."),
      sdk::EnumField("end", &S::end, "loop|hold",
                     "Past the last frame: start again at the first one, or hold the last."),
      sdk::Field("speed", &S::speed, "1", {-100.0, 100.0},
                 "Motion seconds per world second (0 freezes the start frame; negative plays "
                 "backwards)."),
      sdk::Field("start", &S::start, "s", {-1e6, 1e6}, "The motion time shown at world time 0."),
      sdk::Field("offset", &S::offset, "m", sdk::kAnyReal,
                 "World translation of everything shown (two characters side by side)."),
      sdk::Field("bodies", &S::bodies,
                 "Comma-separated body names whose positions the probe 'selected_positions' "
                 "reports (\"\" = none)."),
      sdk::Field("contact_height", &S::contact_height, "m", {0.0, 10.0},
                 "A contact point is in contact while its sphere's lowest point is less than "
                 "this above z = 0."),
      sdk::Field("contact_speed", &S::contact_speed, "m/s", {0.0, 1e3},
                 "... and it moves slower than this."),
      sdk::Field("color", &S::color, "1", {0.0, 1.0}, "Drawing colour, RGB in [0, 1]."));
}

sdk::Result<sdk::Motion> LoadPlaybackMotion(const PlaybackSettings& settings, sdk::Host& host) {
  std::optional<sdk::CharacterModel> named;
  if (!settings.model.empty()) {
    auto model = sdk::LoadCharacter(host, settings.model);
    if (!model.ok()) return sdk::Status::Error("parameter 'model': " + model.status().message());
    named = std::move(model).value();
  }
  if (!settings.motion) {
    if (!named) {
      auto human = sdk::BuiltinCharacter("human");
      if (!human.ok()) return human.status();
      named = std::move(human).value();
    }
    return sdk::Motion(std::make_shared<const sdk::CharacterModel>(std::move(*named)), 30.0, 0);
  }
  if (!named) return *settings.motion;
  auto on = sdk::MotionOnModel(*settings.motion,
                               std::make_shared<const sdk::CharacterModel>(std::move(*named)));
  if (!on.ok()) {
    return sdk::Status::Error("parameter 'model' = '" + settings.model +
                              "' does not fit parameter 'motion' = '" +
                              MotionName(*settings.motion) + "': " + on.status().message() +
                              "\nhint: leave 'model' empty to show the motion's own skeleton");
  }
  return on;
}

Playback::Playback(const PlaybackSettings& settings, sdk::Host& host)
    : Playback(LoadOrThrow(settings, host), settings, host.TimeStep()) {
  description_ = "playback character '" + host.Name() + "'" +
                 (settings.motion ? " (motion '" + MotionName(*settings.motion) + "')" : "");
}

Playback::Playback(sdk::Motion motion, const PlaybackSettings& settings, double dt)
    : motion_(std::move(motion)), settings_(settings), description_("playback character") {
  if (!motion_.model) throw sdk::Error("the motion played has no character model");
  if (motion_.frame_count() > 0) {
    sdk::Status ok = motion_.Check();
    if (!ok.ok()) throw sdk::Error("parameter 'motion': " + ok.message());
  }
  dt_ = dt > 0.0 ? dt : 1.0 / motion_.fps;
  // the offset: free roots take it in q, the others (welded or hinged to the world) in the model
  const Eigen::Vector3d offset(settings.offset.x, settings.offset.y, settings.offset.z);
  sdk::CharacterModel moved = *motion_.model;
  bool fixed_moved = false;
  for (size_t b = 0; b < moved.bodies.size(); ++b) {
    sdk::Body& body = moved.bodies[b];
    if (body.parent != -1) continue;
    if (body.joint.type == sdk::JointType::kFree) {
      root_shifts_.push_back({moved.q_index[b], offset});
    } else if (body.joint.type == sdk::JointType::kFreeEuler) {
      // its translations run along the joint frame's axes
      root_shifts_.push_back({moved.q_index[b], body.orientation.conjugate() * offset});
    } else if (offset != Eigen::Vector3d::Zero()) {
      body.offset += offset;
      fixed_moved = true;
    }
  }
  model_ =
      fixed_moved ? std::make_shared<const sdk::CharacterModel>(std::move(moved)) : motion_.model;
  // the bodies of 'selected_positions'
  std::string_view list(settings.bodies);
  while (!list.empty()) {
    const size_t comma = list.find(',');
    const std::string name = Trim(list.substr(0, comma));
    list = comma == std::string_view::npos ? std::string_view() : list.substr(comma + 1);
    if (name.empty()) continue;
    const int b = model_->FindBody(name);
    if (b < 0) {
      std::string bodies;
      for (size_t i = 0; i < model_->bodies.size(); ++i) {
        bodies += (i ? ", " : "") + model_->bodies[i].name;
      }
      throw sdk::Error("parameter 'bodies': character '" + model_->name + "' has no body '" + name +
                       "' (its bodies: " + bodies + ")");
    }
    selected_.push_back(b);
  }
  pose_.assign(static_cast<size_t>(model_->nq), 0.0);
}

double Playback::FramePosition(double t, double* out_cycle) const {
  // in frames, snapped to a whole frame within 1e-9 of one: world time is a multiple of dt, and
  // k·dt·fps lands a rounding error beside frame k, on either side of a loop's seam
  double f = (settings_.start + settings_.speed * t) * motion_.fps;
  const double whole = std::round(f);
  if (std::abs(f - whole) <= 1e-9 * std::max(1.0, std::abs(f))) f = whole;
  const double last =
      motion_.frame_count() > 1 ? static_cast<double>(motion_.frame_count() - 1) : 0.0;
  double cycle = 0.0;
  if (settings_.end == PlaybackEnd::kLoop && last > 0.0) {
    cycle = std::floor(f / last);
    f -= cycle * last;
    if (f >= last) f -= last, cycle += 1.0;  // the seam itself, after rounding
    if (f < 0.0) f = 0.0;
  } else {
    f = std::clamp(f, 0.0, last);
  }
  if (out_cycle) *out_cycle = cycle;
  return f;
}

double Playback::MotionTime(double t) const { return FramePosition(t, nullptr) / motion_.fps; }

void Playback::ApplyOffset(double* q) const {
  for (const RootShift& r : root_shifts_) {
    for (int k = 0; k < 3; ++k) q[r.q + k] += r.shift[k];
  }
}

void Playback::MotionPose(double t, double* out_q) const {
  if (motion_.frame_count() == 0) {
    const Eigen::VectorXd n = model_->NeutralQ();
    std::copy(n.data(), n.data() + n.size(), out_q);
  } else {
    motion_.Sample(MotionTime(t), out_q);
  }
  ApplyOffset(out_q);
}

sdk::StateLayout Playback::Layout() const {
  return {model_->nq, model_->nv, kAuxPose + model_->nq};
}

void Playback::InitState(sdk::StateView state) const {
  MotionPose(0.0, state.q.data());
  // the velocity the first step would give
  MotionPose(dt_, pose_.data());
  model_->Difference(state.q.data(), pose_.data(), dt_, state.v.data());
  std::fill(state.aux.begin(), state.aux.end(), 0.0);
  state.aux[kAuxMotionTime] = MotionTime(0.0);
}

std::vector<sdk::CommandSlot> Playback::CommandSlots() const {
  return {{"q_target", model_->nq, false, std::numeric_limits<double>::quiet_NaN(),
           "The pose to show instead of the motion (nq coordinates, in the motion's frame: the "
           "offset is added). NaN (the initial value) plays the motion; a written pose stays "
           "until its writer writes another or NaN."}};
}

void Playback::Step(const sdk::StepContext& ctx, sdk::StateView state,
                    std::span<const double> commands) {
  // world time is a multiple of dt, so the pose at a frame time is that frame
  const double t0 = static_cast<double>(ctx.step) * ctx.dt;
  const double t1 = static_cast<double>(ctx.step + 1) * ctx.dt;
  const size_t nq = static_cast<size_t>(model_->nq);
  double source = 0.0;
  if (nq > 0 && commands.size() >= nq && std::isfinite(commands[0])) {
    std::copy(commands.begin(), commands.begin() + static_cast<long>(nq), pose_.begin());
    model_->NormalizeQuaternions(pose_.data());
    ApplyOffset(pose_.data());
    source = 2.0;
  } else if (state.aux[kAuxHeld] != 0.0) {
    std::copy(state.aux.begin() + kAuxPose, state.aux.begin() + kAuxPose + static_cast<long>(nq),
              pose_.begin());
    ApplyOffset(pose_.data());
    source = 1.0;
  } else {
    MotionPose(t1, pose_.data());
  }
  // the step across a loop's seam keeps the previous velocity: the jump back is no motion
  bool seam = false;
  if (source == 0.0 && state.aux[kAuxSource] == 0.0 && settings_.end == PlaybackEnd::kLoop) {
    double c0 = 0.0, c1 = 0.0;
    FramePosition(t0, &c0);
    FramePosition(t1, &c1);
    seam = c0 != c1;
  }
  if (!seam && ctx.dt > 0.0) {
    model_->Difference(state.q.data(), pose_.data(), ctx.dt, state.v.data());
  }
  std::copy(pose_.begin(), pose_.end(), state.q.begin());
  state.aux[kAuxSource] = source;
  state.aux[kAuxMotionTime] = MotionTime(t1);
}

void Playback::Accelerations(const sdk::StepContext& ctx, sdk::ConstStateView state,
                             std::span<const double> commands, std::span<double> out_a) {
  (void)ctx, (void)state, (void)commands;
  std::fill(out_a.begin(), out_a.end(), 0.0);
}

void Playback::Integrate(std::span<double> q, std::span<const double> v, double dt) const {
  model_->Integrate(q.data(), v.data(), dt);
}

void Playback::Positions(sdk::ConstStateView state, std::vector<glm::dvec3>& out) const {
  sdk::Kinematics<double> kin;
  sdk::ForwardKinematics(*model_, state.q.data(), kin);
  out.clear();
  for (const sdk::Pose<double>& p : kin.body) out.emplace_back(p.p.x(), p.p.y(), p.p.z());
}

glm::dvec3 Playback::CenterOfMass(sdk::ConstStateView state) const {
  sdk::Kinematics<double> kin;
  sdk::ForwardKinematics(*model_, state.q.data(), kin);
  const Eigen::Vector3d c = sdk::CenterOfMass(*model_, kin);
  return {c.x(), c.y(), c.z()};
}

void Playback::Contacts(sdk::ConstStateView state, std::vector<double>& out) const {
  sdk::Kinematics<double> kin;
  sdk::ForwardKinematics(*model_, state.q.data(), kin);
  std::vector<sdk::BodyVelocity<double>> vel;
  sdk::BodyVelocities(*model_, kin, state.v.data(), vel);
  out.clear();
  for (const sdk::ContactPoint& c : model_->contacts) {
    const size_t b = static_cast<size_t>(c.body);
    const Eigen::Vector3d r = kin.body[b].R * c.position;
    const Eigen::Vector3d p = kin.body[b].p + r;
    const double speed = (vel[b].v + vel[b].omega.cross(r)).norm();
    const bool touching = p.z() - c.radius < settings_.contact_height;
    out.push_back(touching && speed < settings_.contact_speed ? 1.0 : 0.0);
  }
}

void Playback::DescribeInterface(sdk::Interface& out) {
  sdk::AddCharacterInterface(*model_, out);
  out.probes.push_back({"contacts",
                        "Per contact point of the model: 1 while its sphere is within "
                        "contact_height of z = 0 and slower than contact_speed, else 0.",
                        [this](sdk::ConstStateView s, sdk::ProbeValue& v) {
                          Contacts(s, v.data);
                          v.shape = {static_cast<int64_t>(v.data.size())};
                        },
                        true});
  out.probes.push_back({"motion_time", "The motion time shown (s), after speed, start and end.",
                        [](sdk::ConstStateView s, sdk::ProbeValue& v) {
                          v.data = {s.aux[kAuxMotionTime]};
                          v.shape = {};
                        },
                        true});
  out.probes.push_back({"source",
                        "Where the pose shown came from: 0 the motion, 1 set_pose, 2 the "
                        "'q_target' slot.",
                        [](sdk::ConstStateView s, sdk::ProbeValue& v) {
                          v.data = {s.aux[kAuxSource]};
                          v.shape = {};
                        },
                        false});
  if (!selected_.empty()) {
    out.probes.push_back({"selected_positions",
                          "World positions of the bodies the parameter 'bodies' names "
                          "(bodies × 3, m).",
                          [this](sdk::ConstStateView s, sdk::ProbeValue& v) {
                            sdk::Kinematics<double> kin;
                            sdk::ForwardKinematics(*model_, s.q.data(), kin);
                            v.data.clear();
                            for (int b : selected_) {
                              const Eigen::Vector3d& p = kin.body[static_cast<size_t>(b)].p;
                              v.data.insert(v.data.end(), {p.x(), p.y(), p.z()});
                            }
                            v.shape = {static_cast<int64_t>(selected_.size()), 3};
                          },
                          true});
  }
  out.actions.push_back(
      {"set_pose",
       "Shows this pose (nq coordinates in the motion's frame) from the next step on, instead of "
       "the motion, until release_pose.",
       [this](sdk::StateView s, std::span<const double> a) {
         if (a.size() != static_cast<size_t>(model_->nq)) {
           return sdk::Status::Error("set_pose of " + description_ + " needs " +
                                     std::to_string(model_->nq) + " values, the coordinates of '" +
                                     model_->name + "' (" + Names(*model_) + "), got " +
                                     std::to_string(a.size()));
         }
         for (double x : a) {
           if (!std::isfinite(x)) return sdk::Status::Error("set_pose: a value is not finite");
         }
         std::copy(a.begin(), a.end(), s.aux.begin() + kAuxPose);
         model_->NormalizeQuaternions(s.aux.data() + kAuxPose);
         s.aux[kAuxHeld] = 1.0;
         return sdk::Status::Ok();
       }});
  out.actions.push_back({"release_pose", "Plays the motion again from the next step on.",
                         [](sdk::StateView s, std::span<const double>) {
                           s.aux[kAuxHeld] = 0.0;
                           return sdk::Status::Ok();
                         }});
}

void Playback::Draw(sdk::ConstStateView state, sdk::DrawList& out) const {
  const glm::dvec3 c = settings_.color;
  sdk::DrawCharacter(*model_, state.q.data(), sdk::Color(c.x, c.y, c.z, 1.0), out);
}

sdk::Ability* Playback::FindAbility(std::string_view id) {
  if (id == sdk::CharacterAbility::kAbilityId) return static_cast<sdk::CharacterAbility*>(this);
  return nullptr;
}

}  // namespace choreo::motion
