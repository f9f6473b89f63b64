// sdk::Renderer: turns a frame's DrawList into pixels.
#pragma once

#include <cstdint>
#include <vector>

#include "choreo/sdk/draw_list.h"
#include "choreo/sdk/object.h"

namespace choreo::sdk {

/// A pinhole camera in world coordinates (metres, radians).
struct Camera {
  glm::dvec3 eye{4.0, -6.0, 3.0};
  glm::dvec3 target{0.0, 0.0, 0.0};
  glm::dvec3 up{0.0, 0.0, 1.0};
  double vertical_fov = 0.8;
};

/// An 8-bit RGBA image, row 0 at the top.
struct Image {
  int32_t width = 0;
  int32_t height = 0;
  std::vector<uint8_t> rgba;
};

/// Draws frames. Offline renderers fill `out`; interactive ones may present to a window as well.
class CHOREO_SDK_API Renderer : public Object {
 public:
  ~Renderer() override;
  /// Renders `draw` seen through `camera` into `out` (resized by the renderer to out.width ×
  /// out.height as given).
  virtual Status Render(const DrawList& draw, const Camera& camera, Image& out) = 0;
};

}  // namespace choreo::sdk
