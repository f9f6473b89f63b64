// An offline ray tracer for the DrawList on Embree 3: spheres, capsules and lines as Embree's
// native spheres and round curves, everything else as triangles; a sun with hard shadows and a
// sky; a grid on planes; n stratified samples per pixel; tiles on all cores. Each pixel depends
// only on its coordinates and the scene, so the image is the same for any thread count.
#pragma once

#include <cstdint>
#include <vector>

#include "choreo/sdk/renderer.h"
#include "choreo/sdk/settings.h"

namespace choreo::render_embree {

/// The factory's parameters (Fields() names, bounds and docs; defaults are the initialisers).
struct TracerSettings {
  int samples = 4;                           ///< samples per pixel (a square number is best)
  bool shadows = true;                       ///< cast shadow rays to the sun
  glm::dvec3 sun{0.45, -0.35, 0.82};         ///< direction towards the sun (normalised)
  double sun_intensity = 1.0;
  glm::dvec3 sky{0.62, 0.74, 0.92};          ///< sky colour (background and ambient)
  bool grid = true;                          ///< draw a grid on planes
  double grid_spacing = 1.0;                 ///< m
  int threads = 0;                           ///< 0: every core

  /// The field table of the `tracer` factory.
  static sdk::FieldList<TracerSettings> Fields();
};

class Tracer final : public sdk::Renderer {
 public:
  using Settings = TracerSettings;
  Tracer(const TracerSettings& settings, sdk::Host&) : Tracer(settings) {}
  /// Throws sdk::Error for a zero sun direction (bounds cannot say "non-zero").
  explicit Tracer(const TracerSettings& settings);
  ~Tracer() override;

  sdk::Status Render(const sdk::DrawList& draw, const sdk::Camera& camera, sdk::Image& out) override;

  /// Primary rays traced by the last Render (samples × pixels), for throughput figures.
  uint64_t last_ray_count() const { return last_rays_; }
  /// Shadow rays traced by the last Render.
  uint64_t last_shadow_ray_count() const { return last_shadow_rays_; }

 private:
  struct Scene;
  TracerSettings s_;
  void* device_ = nullptr;  // RTCDevice, kept out of this header
  uint64_t last_rays_ = 0;
  uint64_t last_shadow_rays_ = 0;
};

}  // namespace choreo::render_embree
