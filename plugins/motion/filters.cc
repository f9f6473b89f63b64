// choreo.motion.resample and choreo.motion.detect_plants (see filters.h).
#include "filters.h"

#include <algorithm>

#include "choreo/sdk/plants.h"

namespace choreo::motion {

namespace {

std::vector<std::string> SplitNames(const std::string& list) {
  std::vector<std::string> out;
  size_t at = 0;
  while (at <= list.size()) {
    size_t comma = list.find(',', at);
    if (comma == std::string::npos) comma = list.size();
    std::string name = list.substr(at, comma - at);
    name.erase(0, name.find_first_not_of(" \t"));
    name.erase(name.find_last_not_of(" \t") + 1);
    if (!name.empty()) out.push_back(name);
    at = comma + 1;
  }
  return out;
}

}  // namespace

sdk::FieldList<ResampleSettings> ResampleSettings::Fields() {
  return sdk::Fields<ResampleSettings>(sdk::Field("fps", &ResampleSettings::fps, "1/s", {1e-3, 1e5},
                                                  "Frames per second of the result."));
}

ResampleFilter::ResampleFilter(const ResampleSettings& settings, sdk::Host&) : fps_(settings.fps) {}

sdk::Result<sdk::Motion> ResampleFilter::Apply(const sdk::Motion& input,
                                               sdk::FilterContext& context) {
  auto out = sdk::Resample(input, fps_);
  if (!out.ok()) return out;
  context.Progress(1.0, 1, 0.0);
  context.report.iterations = 1;
  context.report.summary =
      std::to_string(input.frame_count()) + " frames at " + std::to_string(input.fps) + " fps → " +
      std::to_string(out.value().frame_count()) + " at " + std::to_string(fps_) + " fps";
  return out;
}

sdk::FieldList<DetectPlantsSettings> DetectPlantsSettings::Fields() {
  using S = DetectPlantsSettings;
  return sdk::Fields<S>(
      sdk::Field(
          "effectors", &S::effectors,
          "Comma-separated effectors (heel_l, toe_l, a body, <body>_end, contact<i>); \"\" = "
          "the feet, heel and toe merged."),
      sdk::Field("height", &S::height, "m", {0.0, 10.0},
                 "A point is low while less than this above the ground."),
      sdk::Field("speed", &S::speed, "m/s", {0.0, 100.0}, "... and slow while slower than this."),
      sdk::Field("min_duration", &S::min_duration, "s", {0.0, 100.0}, "The shortest plant kept."),
      sdk::Field("hysteresis", &S::hysteresis, {0, 100},
                 "Gaps of up to this many frames inside a plant are closed."),
      sdk::Field("ground_height", &S::ground_height, "m", sdk::kAnyReal, "World z of the ground."),
      sdk::Field("points", &S::points, "Also annotate each point's own plants (heel, toe)."));
}

DetectPlantsFilter::DetectPlantsFilter(const DetectPlantsSettings& settings, sdk::Host&)
    : settings_(settings) {}

sdk::Result<sdk::Motion> DetectPlantsFilter::Apply(const sdk::Motion& input,
                                                   sdk::FilterContext& context) {
  sdk::PlantOptions options;
  options.height = settings_.height;
  options.speed = settings_.speed;
  options.min_duration = settings_.min_duration;
  options.hysteresis = static_cast<int>(settings_.hysteresis);
  options.ground_height = settings_.ground_height;
  auto plants = sdk::DetectPlants(input, SplitNames(settings_.effectors), options);
  if (!plants.ok()) return plants.status();
  sdk::Motion out = input;
  // detected plants are replaced; ground truth, constraints and the user's marks are kept
  std::erase_if(out.annotations, [](const sdk::MotionAnnotation& a) {
    return a.kind == "plant" && a.note == "detected";
  });
  const std::vector<sdk::MotionAnnotation> found =
      sdk::PlantAnnotations(plants.value(), settings_.points, "detected");
  out.annotations.insert(out.annotations.end(), found.begin(), found.end());
  context.Progress(1.0, 1, 0.0);
  context.report.iterations = 1;
  size_t total = 0;
  std::string summary;
  for (const auto& [name, list] : plants.value().effectors) {
    context.report.values.emplace_back("plants_" + name, static_cast<double>(list.size()));
    summary += (summary.empty() ? "" : ", ") + std::to_string(list.size()) + " plants of " + name;
    total += list.size();
  }
  context.report.summary = summary.empty() ? "no effectors" : summary;
  context.report.values.emplace_back("plants", static_cast<double>(total));
  return out;
}

}  // namespace choreo::motion
