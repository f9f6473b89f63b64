// choreo.path_warper.warp: motion path editing as a filter (digest 003, Gleicher 2001). The
// motion's path is fitted (sdk::PathWarper), replaced by the `path` parameter, the motion is put
// onto it (Eq. 1), and the foot plants are restored by the cleanup (cleanup.h).
#pragma once

#include <string>

#include "choreo/sdk/motion_filter.h"
#include "choreo/sdk/path.h"
#include "choreo/sdk/settings.h"
#include "cleanup.h"

namespace choreo::path_warper {

/// What the warp filter and the editor share: the fitted path, how the new one is followed, and
/// how the plants are restored.
struct RepathSettings {
  int64_t control_points = 6;  ///< of the fitted path (digest §2.3, ≥ 4)
  sdk::PathWarpOptions::Timing mode = sdk::PathWarpOptions::Timing::kTime;
  CleanupMethod cleanup = CleanupMethod::kPfikFilter;
  sdk::PlantInstant plant_target = sdk::PlantInstant::kMid;

  static sdk::FieldList<RepathSettings> Fields();
};

/// The parameters of choreo.path_warper.warp.
struct WarpSettings {
  /// The new path: "auto" (the fitted path, unchanged), a list of control points (a cubic
  /// B-spline), or a tagged curve (line, circle, arc, arc_at, polyline, bspline).
  sdk::Tagged path{"auto", {sdk::Value{std::string("fitted")}}};
  RepathSettings repath;
  sdk::PathWarpOptions::ArcLengthMethod arclength_method =
      sdk::PathWarpOptions::ArcLengthMethod::kExact;
  bool rotate = true;
  double s_off = 0.0;

  static sdk::FieldList<WarpSettings> Fields();
};

/// Builds the new path a `path` value names, for a motion whose fitted path is `fitted` (the
/// circle and arc start where it starts, along its start direction). Errors name the parameter,
/// the curve and what is wrong.
sdk::Result<sdk::PathCurve> CurveFromParameter(const sdk::Tagged& path,
                                               const sdk::PathWarper& fitted);

/// The filter.
class WarpFilter final : public sdk::MotionFilter {
 public:
  using Settings = WarpSettings;
  WarpFilter(const WarpSettings& settings, sdk::Host& host);
  sdk::Result<sdk::Motion> Apply(const sdk::Motion& input, sdk::FilterContext& context) override;

 private:
  WarpSettings settings_;
  sdk::Host& host_;
};

}  // namespace choreo::path_warper
