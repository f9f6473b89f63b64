// Motion filters of choreo.motion: resampling and plant detection as filters, so a scene, the
// CLI (`choreo filter`) and a pipeline of filters reach them the same way.
#pragma once

#include "choreo/sdk/motion_filter.h"
#include "choreo/sdk/settings.h"

namespace choreo::motion {

/// The parameters of choreo.motion.resample.
struct ResampleSettings {
  double fps = 30.0;  ///< frames per second of the result

  static sdk::FieldList<ResampleSettings> Fields();
};

/// The motion at another frame rate (sdk::Resample: slerp for ball and free joints).
class ResampleFilter final : public sdk::MotionFilter {
 public:
  using Settings = ResampleSettings;
  ResampleFilter(const ResampleSettings& settings, sdk::Host& host);
  sdk::Result<sdk::Motion> Apply(const sdk::Motion& input, sdk::FilterContext& context) override;

 private:
  double fps_;
};

/// The parameters of choreo.motion.detect_plants (digest 003 §4.3's detector).
struct DetectPlantsSettings {
  std::string effectors;       ///< comma-separated effector names ("" = the feet)
  double height = 0.04;        ///< m
  double speed = 0.2;          ///< m/s
  double min_duration = 0.1;   ///< s
  int64_t hysteresis = 1;      ///< frames
  double ground_height = 0.0;  ///< m
  bool points = false;         ///< also annotate each point's own plants (heel, toe)

  static sdk::FieldList<DetectPlantsSettings> Fields();
};

/// The same frames with the detected plants as annotations (kind "plant", note "detected"),
/// replacing earlier detected plants and keeping every other annotation.
class DetectPlantsFilter final : public sdk::MotionFilter {
 public:
  using Settings = DetectPlantsSettings;
  DetectPlantsFilter(const DetectPlantsSettings& settings, sdk::Host& host);
  sdk::Result<sdk::Motion> Apply(const sdk::Motion& input, sdk::FilterContext& context) override;

 private:
  DetectPlantsSettings settings_;
};

}  // namespace choreo::motion
