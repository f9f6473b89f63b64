// choreo.path_warper.editor: interactive motion path editing (digest 003 §3.1 and §4.5, Gleicher
// 2001 "Motion Path Editing"). The editor holds a motion, fits its path, draws the path with its
// control points and takes drags from the viewer: a press near a control point picks it, each
// move puts it under the pointer and re-warps the motion (recipe steps 3–4), and the release
// restores the foot plants (step 5, the warp filter's cleanup). It drives a playback character
// through its 'q_target' slot, and optionally a second one that shows the original beside it.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "choreo/sdk/controller.h"
#include "choreo/sdk/motion.h"
#include "choreo/sdk/path.h"
#include "choreo/sdk/settings.h"
#include "choreo/sdk/viewer.h"
#include "cleanup.h"
#include "warp.h"

namespace choreo::path_warper {

/// The parameters of choreo.path_warper.editor (Fields() names, bounds and docs).
struct EditorSettings {
  sdk::MotionPtr motion;        ///< the motion edited (null: the generated forward walk)
  sdk::ObjectRef target;        ///< optional: the playback character that shows the edited motion
  sdk::ObjectRef original;      ///< optional: the playback character that shows the original
  glm::dvec2 offset{1.5, 0.0};  ///< m, where the original (its character, path, traces) is shown
  double pick_radius = 0.25;    ///< m on the ground: how near a press must come to a point
  RepathSettings repath;        ///< the fit, the timing and the cleanup run at each release
  bool live_cleanup = false;    ///< clean up at every move too, not only at the release

  static sdk::FieldList<EditorSettings> Fields();
};

class Editor final : public sdk::Controller, public sdk::PickTarget {
 public:
  using Settings = EditorSettings;
  Editor(const EditorSettings& settings, sdk::Host& host);
  /// For tests: a motion made in code and no characters to drive.
  Editor(sdk::Motion motion, const EditorSettings& settings);

  sdk::Status Prepare(sdk::PrepareContext& scene) override;
  void Compute(const sdk::StepContext& ctx, sdk::StateView state,
               sdk::CommandView commands) override;
  void DescribeInterface(sdk::Interface& out) override;
  void Draw(sdk::ConstStateView state, sdk::DrawList& out) const override;
  bool OnPickEvent(const sdk::PickEvent& event) override;

  /// The control point a press along `ray` picks: the nearest to where the ray meets the ground
  /// (z = 0) within pick_radius, or none (a ray that never meets the ground picks nothing).
  std::optional<int> PickControlPoint(const sdk::PickRay& ray) const;
  /// Moves control point `index` to `point` (ground plane) and re-warps; with `clean`, restores
  /// the plants as well. An edit the warp refuses (the message says why) leaves everything as it
  /// was.
  sdk::Status MoveControlPoint(int index, const Eigen::Vector2d& point, bool clean);

  const sdk::PathWarper& warper() const { return warper_; }
  /// The edited path and motion (after the last cleanup, or the live warp during a drag).
  const sdk::PathCurve& path() const { return path_; }
  const sdk::Motion& edited() const { return edited_; }
  /// Completed drags (releases).
  int edits() const { return edits_; }
  /// What the last cleanup measured.
  const CleanupReport& cleanup_report() const { return report_; }
  /// Milliseconds the last re-warp (path, Eq. 1) and the last cleanup took.
  double warp_ms() const { return warp_ms_; }
  double cleanup_ms() const { return cleanup_ms_; }

 protected:
  sdk::Ability* FindAbility(std::string_view id) override;

 private:
  sdk::Status Rewarp(const sdk::PathCurve& path, bool clean);
  void Traces(const sdk::Motion& motion, const Eigen::Vector2d& shift,
              std::vector<std::vector<glm::dvec3>>& out) const;
  std::optional<Eigen::Vector2d> Ground(const sdk::PickRay& ray) const;

  EditorSettings settings_;
  std::string name_;
  sdk::Host* host_ = nullptr;
  sdk::PathWarper warper_;
  sdk::PathWarpOptions warp_options_;
  CleanupOptions cleanup_options_;
  sdk::PlantInstant instant_ = sdk::PlantInstant::kMid;
  std::vector<sdk::PlantConstraint> constraints_;
  std::vector<sdk::PlantPoint> foot_points_;  // the distinct constrained points, for the traces
  sdk::PathCurve path_;
  sdk::Motion edited_, original_shown_;
  CleanupReport report_;
  int edits_ = 0;
  double warp_ms_ = 0.0, cleanup_ms_ = 0.0;
  // the drag: the control point held and where it sat relative to the pointer's ground point
  int held_ = -1;
  Eigen::Vector2d grab_offset_ = Eigen::Vector2d::Zero();
  // drawn: per foot point its trace over the frames, edited and original
  std::vector<std::vector<glm::dvec3>> traces_, original_traces_;
  sdk::CommandBinding target_binding_, original_binding_;
  bool drives_target_ = false, drives_original_ = false;
};

}  // namespace choreo::path_warper
