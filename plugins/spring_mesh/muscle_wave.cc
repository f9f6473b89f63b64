// Travelling muscle wave and goal steering (see muscle_wave.h).
#include "muscle_wave.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>

namespace choreo::spring_mesh {

namespace {

glm::dvec3 FlatUnit(const glm::dvec3& d) {
  const double len = std::sqrt(d.x * d.x + d.y * d.y);
  return len > 0.0 ? glm::dvec3(d.x / len, d.y / len, 0.0) : glm::dvec3(0.0);
}

}  // namespace

SteerDecision DecideSteer(const glm::dvec3& s_fw, const glm::dvec3& t, double epsilon) {
  // n = s_fw × up points to the snake's right seen from above
  const glm::dvec3 n(s_fw.y, -s_fw.x, 0.0);
  const double cos_alpha = glm::dot(n, t);
  SteerDecision d;
  d.side = cos_alpha > epsilon ? 1 : cos_alpha < -epsilon ? -1 : 0;
  const double cos_theta = glm::dot(s_fw, t);
  d.a = cos_theta > 0.0 ? cos_theta : 0.0;
  return d;
}

void SteeredLengths(double l_nat, double d_right, const SteerDecision& steer, double& out_left,
                    double& out_right) {
  const double d_left = -d_right;
  const double d_target = steer.side > 0 ? d_right : d_left;
  // a lengthening target-side muscle bends the joint away from the target: scale that half wave
  const double scale = steer.side != 0 && d_target > 0.0 ? steer.a : 1.0;
  out_left = l_nat + scale * d_left;
  out_right = l_nat + scale * d_right;
}

sdk::FieldList<MuscleWaveSettings> MuscleWaveSettings::Fields() {
  using S = MuscleWaveSettings;
  return sdk::Fields<S>(
      sdk::Field("target", &S::target, "simulator", "The snake or worm whose muscles this drives."),
      sdk::EnumField("gait", &S::gait, "auto|undulation|rectilinear",
                     "Gait; auto = undulation for the snake, rectilinear for the worm."),
      sdk::CustomField<S>(
          sdk::Enum("direction", "head_to_tail", "head_to_tail|tail_to_head",
                    "Direction the wave travels along the body."),
          [](S& s, const sdk::Value& v) {
            s.head_to_tail = std::get<std::string>(v) == "head_to_tail";
          },
          [](const S& s) {
            return sdk::Value{std::string(s.head_to_tail ? "head_to_tail" : "tail_to_head")};
          }),
      sdk::Field("amplitude", &S::amplitude, "1", {-0.9, 0.9},
                 "Wave amplitude c as a fraction of L_nat; 0 takes the target's preset, negative "
                 "mirrors the wave."),
      sdk::Field("wavelength", &S::wavelength, "1", {0.0, 1000.0},
                 "Wavelength lambda in segments; 0 takes the target's preset."),
      sdk::Field("period", &S::period, "1", {1e-3, 1e6}, "Wave period T (model time per cycle).",
                 CHOREO_PARAM_LIVE),
      sdk::Field("steer", &S::steer, "Steer the undulation toward target_point (thesis eq. 33-38).",
                 CHOREO_PARAM_LIVE),
      sdk::Field("target_point", &S::target_point, "1", sdk::kAnyReal, "Goal point for steering.",
                 CHOREO_PARAM_LIVE),
      sdk::Field("epsilon", &S::epsilon, "1", {0.0, 1.0},
                 "Steering dead band on cos(alpha) = n.t (no turn while |n.t| <= epsilon).",
                 CHOREO_PARAM_LIVE),
      sdk::Field("window", &S::window, {0, 256},
                 "Segments averaged for the forward vector s_fw; 0 = the wavelength."));
}

MuscleWave::MuscleWave(const MuscleWaveSettings& settings, sdk::Host& host)
    : s_(settings), target_(settings.target) {
  (void)host;
}

sdk::Status MuscleWave::Prepare(sdk::PrepareContext& scene) {
  auto sim = scene.SimulatorOf(target_);
  if (!sim.ok()) return sim.status();
  mesh_ = dynamic_cast<const SpringMesh*>(sim.value());
  if (!mesh_) {
    return sdk::Status::Error("parameter 'target' = '" + target_.name +
                              "' is not a choreo.spring_mesh snake or worm");
  }
  const bool cube = mesh_->settings().topology == Topology::kCube;
  const Gait gait =
      s_.gait == Gait::kAuto ? (cube ? Gait::kRectilinear : Gait::kUndulation) : s_.gait;
  if (s_.steer && gait == Gait::kRectilinear) {
    return sdk::Status::Error(
        "parameter 'steer' = True is not supported with the rectilinear gait (the thesis gives "
        "no steering formula for it); hint: use gait='undulation' to steer, or steer=False");
  }
  auto binding = scene.BindCommand(target_, "rest_length");
  if (!binding.ok()) return binding.status();
  binding_ = binding.value();
  auto index = scene.IndexOf(target_);
  if (!index.ok()) return index.status();
  target_index_ = index.value();
  spines_.resize(mesh_->settings().segments);
  return sdk::Status::Ok();
}

void MuscleWave::RestLengths(const SpringMesh& mesh, double t, std::span<const double> q,
                             std::span<double> out) {
  const SpringMeshSettings& ms = mesh.settings();
  const bool cube = ms.topology == Topology::kCube;
  const Gait gait =
      s_.gait == Gait::kAuto ? (cube ? Gait::kRectilinear : Gait::kUndulation) : s_.gait;
  const double c = s_.amplitude != 0.0 ? s_.amplitude : ms.amplitude;
  const double lambda = s_.wavelength > 0.0 ? s_.wavelength : ms.wavelength;
  const auto& springs = mesh.springs();
  for (size_t k = 0; k < springs.size(); ++k) out[k] = springs[k].natural;

  // goal steering: decide the side and the away-bending amplitude factor from the current pose
  SteerDecision steer;
  if (s_.steer && gait == Gait::kUndulation) {
    mesh.SegmentSpines(q, spines_);
    const int w = std::clamp(s_.window > 0 ? s_.window : static_cast<int>(std::lround(lambda)),
                             1, ms.segments);
    glm::dvec3 sum(0.0);
    for (int i = 0; i < w; ++i) sum += spines_[i];
    const glm::dvec3 s_fw = FlatUnit(sum);
    const glm::dvec3 dir = FlatUnit(s_.target_point - mesh.Head(q));
    steer = DecideSteer(s_fw, dir, s_.epsilon);
  }
  last_steer_ = steer;

  // phase_i = 2π (i/λ ∓ t/T): head→tail travels down the body as t grows
  const double sign = s_.head_to_tail ? -1.0 : 1.0;
  const auto& muscles = mesh.muscles();
  for (size_t i = 0; i < muscles.size(); ++i) {
    const double phase = 2.0 * std::numbers::pi * (i / lambda + sign * t / s_.period);
    const double wave = std::sin(phase);
    const auto& m = muscles[i];
    const double l_nat = springs[m.left.front()].natural;
    double left, right;
    if (gait == Gait::kRectilinear) {
      left = right = l_nat * (1.0 + c * wave);
    } else {
      SteeredLengths(l_nat, c * l_nat * wave, steer, left, right);
    }
    for (int k : m.left) out[k] = left;
    for (int k : m.right) out[k] = right;
    for (int k : m.dorsal) out[k] = l_nat;
    if (cube) {
      // keep the faces rectangles (side faces) or isosceles trapezoids (eq. 16, Ptolemy)
      const double hh = ms.width, vh = ms.height;
      for (int k : m.left_diag) out[k] = std::sqrt(left * left + vh * vh);
      for (int k : m.right_diag) out[k] = std::sqrt(right * right + vh * vh);
      const double face = std::sqrt(left * right + hh * hh);
      for (int k : m.ventral_diag) out[k] = face;
      for (int k : m.dorsal_diag) out[k] = face;
    }
  }
}

void MuscleWave::Compute(const sdk::StepContext& ctx, sdk::StateView state,
                         sdk::CommandView commands) {
  (void)state;
  const sdk::ConstStateView body = ctx.world->StateOf(target_index_);
  RestLengths(*mesh_, ctx.time, body.q, commands[binding_]);
}

sdk::Status MuscleWave::SetLiveParam(std::string_view name, const sdk::Value& value) {
  if (name == "period") {
    s_.period = std::get<double>(value);
  } else if (name == "steer") {
    const bool cube = mesh_ && mesh_->settings().topology == Topology::kCube;
    const bool rectilinear =
        s_.gait == Gait::kRectilinear || (s_.gait == Gait::kAuto && cube);
    if (std::get<bool>(value) && rectilinear) {
      return sdk::Status::Error("parameter 'steer' = True is not supported with gait "
                                "'rectilinear'");
    }
    s_.steer = std::get<bool>(value);
  } else if (name == "target_point") {
    s_.target_point = std::get<glm::dvec3>(value);
  } else if (name == "epsilon") {
    s_.epsilon = std::get<double>(value);
  } else {
    return sdk::Controller::SetLiveParam(name, value);
  }
  return sdk::Status::Ok();
}

void MuscleWave::DescribeInterface(sdk::Interface& out) {
  out.probes.push_back({"steer_side",
                        "Turn chosen at the last step: +1 right, -1 left, 0 none.",
                        [this](sdk::ConstStateView, sdk::ProbeValue& v) {
                          v.data = {static_cast<double>(last_steer_.side)};
                          v.shape = {};
                        },
                        false});
}

}  // namespace choreo::spring_mesh
