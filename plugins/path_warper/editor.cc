// The interactive path editor (see editor.h): the path drawn with its control points, drags from
// the viewer's pick events, a live re-warp at each move and the cleanup at each release.
#include "editor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include "choreo/sdk/character_interface.h"
#include "choreo/sdk/kinematics.h"
#include "choreo/sdk/walk_generator.h"

namespace choreo::path_warper {
namespace {

// segments of the drawn path, evenly spaced in its parameter
constexpr int kCurveSamples = 160;
constexpr double kPointRadius = 0.07;  // m, drawn control points
constexpr double kLift = 0.005;        // m above the ground, so curves are not hidden by it

using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

sdk::Motion MotionOrWalk(const EditorSettings& settings) {
  if (settings.motion) return *settings.motion;
  // no motion given: the generated forward walk (digest 003 §8), so the defaults make an editor
  auto walk = sdk::GenerateWalk(sdk::WalkVariant::kForward);
  if (!walk.ok()) throw sdk::Error(walk.status().message());
  return std::move(walk).value().motion;
}

sdk::PathWarper FitOrThrow(sdk::Motion motion, int control_points) {
  sdk::PathFitOptions options;
  options.control_points = control_points;
  auto warper = sdk::PathWarper::Fit(std::move(motion), options);
  if (!warper.ok()) throw sdk::Error("parameter 'motion': " + warper.status().message());
  return std::move(warper).value();
}

glm::dvec3 Lifted(const Eigen::Vector2d& p, const Eigen::Vector2d& shift) {
  return {p.x() + shift.x(), p.y() + shift.y(), kLift};
}

}  // namespace

sdk::FieldList<EditorSettings> EditorSettings::Fields() {
  using S = EditorSettings;
  return sdk::Fields<S>(
      sdk::MotionField("motion", &S::motion,
                       "The motion edited: a choreo.Motion (choreo.walk(), choreo.read_bvh()) or "
                       "the path of a BVH file (\"\" = the generated forward walk)."),
      sdk::Field("target", &S::target, "simulator",
                 "The playback character (choreo.motion.playback with the same motion, added "
                 "before the editor) that shows the edited motion through its 'q_target' slot "
                 "(none: the editor only draws the path and foot traces).",
                 true),
      sdk::Field("original", &S::original, "simulator",
                 "Optional: a playback character that shows the original motion, moved by "
                 "'offset', beside the edited one.",
                 true),
      sdk::Field("offset", &S::offset, "m", sdk::kAnyReal,
                 "Where the original (its character, path and foot traces) is shown, on the "
                 "ground."),
      sdk::Field("pick_radius", &S::pick_radius, "m", {1e-3, 100.0},
                 "How near to a control point, on the ground, a press must come to pick it."),
      sdk::Embed(&S::repath),
      sdk::Field("live_cleanup", &S::live_cleanup,
                 "Restore the plants at every move of a drag too (the paper's interactive "
                 "solver), not only when it ends."));
}

Editor::Editor(const EditorSettings& settings, sdk::Host& host)
    : Editor(MotionOrWalk(settings), settings) {
  host_ = &host;
  name_ = host.Name();
  // the characters driven must show this motion's skeleton: same coordinates
  const auto check = [&](const sdk::ObjectRef& ref, const char* param) {
    const sdk::CharacterModel& m = sdk::TargetCharacter(host, ref, "this editor");
    if (m.nq != edited_.nq()) {
      throw sdk::Error("parameter '" + std::string(param) + "' = '" + ref.name + "': character '" +
                       m.name + "' has " + std::to_string(m.nq) + " coordinates, the motion '" +
                       edited_.Describe() + "' has " + std::to_string(edited_.nq()) +
                       "\nhint: give the playback character the same motion and no 'model'");
    }
  };
  if (!settings_.target.name.empty()) {
    check(settings_.target, "target");
    drives_target_ = true;
  }
  if (!settings_.original.name.empty()) {
    check(settings_.original, "original");
    drives_original_ = true;
  }
}

Editor::Editor(sdk::Motion motion, const EditorSettings& settings)
    : settings_(settings),
      name_("path editor"),
      warper_(FitOrThrow(std::move(motion), static_cast<int>(settings.repath.control_points))) {
  warp_options_.timing = settings_.repath.mode;
  cleanup_options_.method = settings_.repath.cleanup;
  instant_ = settings_.repath.plant_target;
  auto constraints = sdk::PlantConstraints(warper_.motion());
  if (!constraints.ok()) throw sdk::Error("parameter 'motion': " + constraints.status().message());
  constraints_ = std::move(constraints).value();
  for (const sdk::PlantConstraint& c : constraints_) {
    const bool seen = std::any_of(foot_points_.begin(), foot_points_.end(),
                                  [&](const sdk::PlantPoint& p) { return p.name == c.point.name; });
    if (!seen) foot_points_.push_back(c.point);
  }
  // the original, shown beside: its own path moved rigidly, which moves the motion rigidly (Eq. 1)
  const Eigen::Vector2d shift(settings_.offset.x, settings_.offset.y);
  auto moved = warper_.initial_path().Transformed(Eigen::Matrix2d::Identity(), shift);
  auto shown =
      moved.ok() ? warper_.Apply(moved.value()) : sdk::Result<sdk::PathWarpResult>(moved.status());
  if (!shown.ok()) throw sdk::Error("the original, moved by 'offset': " + shown.status().message());
  original_shown_ = std::move(shown).value().motion;
  Traces(warper_.motion(), shift, original_traces_);
  // the unedited path: the identity edit, cleaned like any other
  sdk::Status ok = Rewarp(warper_.initial_path(), true);
  if (!ok.ok()) throw sdk::Error(ok.message());
}

sdk::Status Editor::Prepare(sdk::PrepareContext& scene) {
  if (drives_target_) {
    auto b = scene.BindCommand(settings_.target, "q_target");
    if (!b.ok()) return b.status();
    target_binding_ = b.value();
  }
  if (drives_original_) {
    auto b = scene.BindCommand(settings_.original, "q_target");
    if (!b.ok()) return b.status();
    original_binding_ = b.value();
  }
  return sdk::Status::Ok();
}

void Editor::Compute(const sdk::StepContext& ctx, sdk::StateView, sdk::CommandView commands) {
  // the pose the characters show at the end of this step, the motion looped
  const double duration = edited_.duration();
  double t = static_cast<double>(ctx.step + 1) * ctx.dt;
  if (duration > 0.0) t = std::fmod(t, duration + 1.0 / edited_.fps);
  if (drives_target_) edited_.Sample(t, commands[target_binding_].data());
  if (drives_original_) original_shown_.Sample(t, commands[original_binding_].data());
}

sdk::Ability* Editor::FindAbility(std::string_view id) {
  if (id == sdk::PickTarget::kAbilityId) return static_cast<sdk::PickTarget*>(this);
  return nullptr;
}

std::optional<Eigen::Vector2d> Editor::Ground(const sdk::PickRay& ray) const {
  // the ray meets z = 0 ahead of its origin, or never
  if (!(ray.direction.z < 0.0) || !(ray.origin.z > 0.0)) return std::nullopt;
  const double t = -ray.origin.z / ray.direction.z;
  return Eigen::Vector2d(ray.origin.x + t * ray.direction.x, ray.origin.y + t * ray.direction.y);
}

std::optional<int> Editor::PickControlPoint(const sdk::PickRay& ray) const {
  const auto ground = Ground(ray);
  if (!ground) return std::nullopt;
  const std::vector<Eigen::Vector2d>& points = path_.control_points();
  std::optional<int> best;
  double best_distance = settings_.pick_radius;
  for (size_t i = 0; i < points.size(); ++i) {
    const double d = (points[i] - *ground).norm();
    if (d <= best_distance) {
      best_distance = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

bool Editor::OnPickEvent(const sdk::PickEvent& event) {
  switch (event.kind) {
    case sdk::PickKind::kPress: {
      const auto picked = PickControlPoint(event.ray);
      if (!picked) return false;
      held_ = *picked;
      // the point keeps its place relative to the pointer: no jump at the first move
      grab_offset_ = path_.control_points()[static_cast<size_t>(held_)] - *Ground(event.ray);
      return true;
    }
    case sdk::PickKind::kMove:
    case sdk::PickKind::kRelease: {
      if (held_ < 0) return false;
      const int index = held_;
      const bool release = event.kind == sdk::PickKind::kRelease;
      if (release) held_ = -1;
      const auto ground = Ground(event.ray);
      // a pointer above the horizon leaves the point where it was
      const Eigen::Vector2d to = ground ? Eigen::Vector2d(*ground + grab_offset_)
                                        : path_.control_points()[static_cast<size_t>(index)];
      sdk::Status ok = MoveControlPoint(index, to, release || settings_.live_cleanup);
      if (!ok.ok() && host_) host_->Log(sdk::LogLevel::kWarning, name_ + ": " + ok.message());
      if (release) ++edits_;
      return true;
    }
    case sdk::PickKind::kClick:
      return false;
  }
  return false;
}

sdk::Status Editor::MoveControlPoint(int index, const Eigen::Vector2d& point, bool clean) {
  std::vector<Eigen::Vector2d> points = path_.control_points();
  if (index < 0 || static_cast<size_t>(index) >= points.size()) {
    return sdk::Status::Error("control point " + std::to_string(index) +
                              " does not exist (the "
                              "path has " +
                              std::to_string(points.size()) + ")");
  }
  points[static_cast<size_t>(index)] = point;
  auto moved = path_.WithControlPoints(std::move(points));
  if (!moved.ok()) return moved.status();
  return Rewarp(moved.value(), clean);
}

sdk::Status Editor::Rewarp(const sdk::PathCurve& path, bool clean) {
  // recipe steps 3–4: the new path's frames and Eq. 1
  const auto start = Clock::now();
  auto warped = warper_.Apply(path, warp_options_);
  if (!warped.ok()) return warped.status();
  warp_ms_ = Ms(start);
  sdk::PathWarpResult result = std::move(warped).value();
  // step 5 at a release: the plants moved with the path, then restored
  if (clean && cleanup_options_.method != CleanupMethod::kNone) {
    const auto clean_start = Clock::now();
    auto targets = sdk::PlantTargets(warper_.motion(), result.transforms, constraints_, instant_);
    if (!targets.ok()) return targets.status();
    CleanupReport report;
    auto cleaned = Cleanup(result.motion, targets.value(), cleanup_options_, report);
    if (!cleaned.ok()) return cleaned.status();
    result.motion = std::move(cleaned).value();
    report_ = std::move(report);
    cleanup_ms_ = Ms(clean_start);
  }
  path_ = path;
  edited_ = std::move(result.motion);
  Traces(edited_, Eigen::Vector2d::Zero(), traces_);
  return sdk::Status::Ok();
}

void Editor::Traces(const sdk::Motion& motion, const Eigen::Vector2d& shift,
                    std::vector<std::vector<glm::dvec3>>& out) const {
  // each foot point's world position at every frame, by forward kinematics
  out.assign(foot_points_.size(), {});
  sdk::Kinematics<double> kin;
  for (size_t f = 0; f < motion.frame_count(); ++f) {
    sdk::ForwardKinematics(*motion.model, motion.frame(f), kin);
    for (size_t k = 0; k < foot_points_.size(); ++k) {
      const sdk::Pose<double>& body = kin.body[static_cast<size_t>(foot_points_[k].body)];
      const Eigen::Vector3d w = body.p + body.R * foot_points_[k].local;
      out[k].emplace_back(w.x() + shift.x(), w.y() + shift.y(), w.z());
    }
  }
}

void Editor::DescribeInterface(sdk::Interface& out) {
  out.probes.push_back({"control_points", "The edited path's control points (n × 2, m).",
                        [this](sdk::ConstStateView, sdk::ProbeValue& v) {
                          v.data.clear();
                          for (const Eigen::Vector2d& p : path_.control_points()) {
                            v.data.insert(v.data.end(), {p.x(), p.y()});
                          }
                          v.shape = {static_cast<int64_t>(path_.control_points().size()), 2};
                        }});
  out.probes.push_back({"root_path",
                        "The edited motion's root position on the ground at every frame "
                        "(frames × 2, m).",
                        [this](sdk::ConstStateView, sdk::ProbeValue& v) {
                          v.data.clear();
                          sdk::Kinematics<double> kin;
                          for (size_t f = 0; f < edited_.frame_count(); ++f) {
                            sdk::ForwardKinematics(*edited_.model, edited_.frame(f), kin);
                            v.data.insert(v.data.end(), {kin.body[0].p.x(), kin.body[0].p.y()});
                          }
                          v.shape = {static_cast<int64_t>(edited_.frame_count()), 2};
                        }});
  out.probes.push_back({"edits", "Drags completed (each ends with a cleanup).",
                        [this](sdk::ConstStateView, sdk::ProbeValue& v) {
                          v.data = {static_cast<double>(edits_)};
                          v.shape = {};
                        }});
  out.probes.push_back({"held", "The control point being dragged, or -1.",
                        [this](sdk::ConstStateView, sdk::ProbeValue& v) {
                          v.data = {static_cast<double>(held_)};
                          v.shape = {};
                        }});
  out.probes.push_back({"max_target_error",
                        "After the last cleanup: the largest distance of a constrained foot "
                        "point from its target (m).",
                        [this](sdk::ConstStateView, sdk::ProbeValue& v) {
                          v.data = {report_.max_target_error};
                          v.shape = {};
                        }});
  out.actions.push_back(
      {"move_control_point",
       "Moves control point args[0] to (args[1], args[2]) on the ground (m), re-warps and "
       "cleans up: what a drag that ends there does.",
       [this](sdk::StateView, std::span<const double> args) {
         if (args.size() != 3 || args[0] != std::floor(args[0])) {
           return sdk::Status::Error(name_ +
                                     ": move_control_point takes (index, x, y), a whole "
                                     "index and a point on the ground");
         }
         sdk::Status ok =
             MoveControlPoint(static_cast<int>(args[0]), Eigen::Vector2d(args[1], args[2]), true);
         if (ok.ok()) ++edits_;
         return ok;
       }});
  out.probes.push_back({"timings",
                        "Milliseconds the last re-warp (path and Eq. 1) and the last cleanup "
                        "took (2).",
                        [this](sdk::ConstStateView, sdk::ProbeValue& v) {
                          v.data = {warp_ms_, cleanup_ms_};
                          v.shape = {2};
                        }});
}

void Editor::Draw(sdk::ConstStateView, sdk::DrawList& out) const {
  const sdk::Color curve{0.95, 0.75, 0.15, 1.0}, polygon{0.55, 0.55, 0.55, 1.0};
  const sdk::Color point{0.9, 0.3, 0.1, 1.0}, held{1.0, 0.95, 0.2, 1.0};
  const sdk::Color original_curve{0.6, 0.6, 0.6, 1.0};
  const sdk::Color trace_left{0.2, 0.45, 0.95, 1.0}, trace_right{0.85, 0.25, 0.35, 1.0};
  const Eigen::Vector2d none = Eigen::Vector2d::Zero();
  const Eigen::Vector2d shift(settings_.offset.x, settings_.offset.y);
  // a curve, sampled evenly in its parameter
  const auto draw_curve = [&](const sdk::PathCurve& path, const Eigen::Vector2d& at,
                              const sdk::Color& color, double width) {
    const double domain = path.Domain();
    glm::dvec3 previous = Lifted(path.Point(0.0), at);
    for (int i = 1; i <= kCurveSamples; ++i) {
      const glm::dvec3 next = Lifted(path.Point(domain * i / kCurveSamples), at);
      out.Line(previous, next, width, color);
      previous = next;
    }
  };
  draw_curve(path_, none, curve, 3.0);
  draw_curve(warper_.initial_path(), shift, original_curve, 2.0);
  // the control polygon and its points, the one held brighter
  const std::vector<Eigen::Vector2d>& points = path_.control_points();
  for (size_t i = 0; i < points.size(); ++i) {
    if (i > 0) out.Line(Lifted(points[i - 1], none), Lifted(points[i], none), 1.0, polygon);
    out.Sphere(Lifted(points[i], none), kPointRadius, static_cast<int>(i) == held_ ? held : point);
  }
  // the foot traces, every second frame; the left foot's points blue, the right's red
  const auto draw_traces = [&](const std::vector<std::vector<glm::dvec3>>& traces) {
    for (size_t k = 0; k < traces.size(); ++k) {
      const std::string& name = foot_points_[k].name;
      const bool left = !name.empty() && (name.back() == 'l' || name.find("Left") == 0);
      for (size_t f = 2; f < traces[k].size(); f += 2) {
        out.Line(traces[k][f - 2], traces[k][f], 1.5, left ? trace_left : trace_right);
      }
    }
  };
  draw_traces(traces_);
  draw_traces(original_traces_);
}

}  // namespace choreo::path_warper
