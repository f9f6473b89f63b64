// Draws a DrawList with OpenGL 3.3 core: instanced unit meshes for spheres, capsules (a cylinder
// and two spheres), cylinders and boxes; world-space triangles for meshes and for planes (with a
// grid drawn in the fragment shader); GL lines for lines. One sun and a sky-coloured ambient term,
// the same model as the ray tracer, so both renderers give similar pictures. Labels are left to
// the window's overlay. Every call needs the context the scene was created in to be current.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "choreo/sdk/draw_list.h"
#include "choreo/sdk/renderer.h"
#include "choreo/sdk/status.h"

namespace choreo::render_gl {

/// How frames look.
struct SceneStyle {
  glm::dvec3 background{0.62, 0.74, 0.92};  ///< linear RGB; also the ambient light's colour
  glm::dvec3 sun{0.45, -0.35, 0.82};        ///< direction towards the sun (normalised on use)
  bool grid = true;                         ///< grid lines on planes
  double grid_spacing = 1.0;                ///< m
};

/// What the last Draw sent to the GPU, for tests and the stats line.
struct DrawCounts {
  int spheres = 0;    ///< sphere instances (capsule ends included)
  int cylinders = 0;  ///< cylinder instances (capsule bodies included)
  int boxes = 0;
  int triangles = 0;  ///< mesh and plane triangles
  int lines = 0;
  int planes = 0;
  int skipped = 0;  ///< primitives with non-finite or degenerate data
  /// Sphere and cylinder instances per level of detail, finest first (by size on screen).
  int detail[3] = {0, 0, 0};
};

class GlScene {
 public:
  /// Compiles the shaders and uploads the unit meshes into the current context. Fails with the
  /// compiler's log (a driver without OpenGL 3.3 core shows up here).
  static sdk::Result<std::unique_ptr<GlScene>> Create(const SceneStyle& style);
  /// Frees the GL objects; the context must still be current.
  ~GlScene();
  GlScene(const GlScene&) = delete;
  GlScene& operator=(const GlScene&) = delete;

  /// Clears the bound framebuffer and draws `draw` through `camera` into a `width` × `height`
  /// viewport.
  void Draw(const sdk::DrawList& draw, const sdk::Camera& camera, int width, int height);

  const DrawCounts& last_counts() const { return counts_; }
  const SceneStyle& style() const { return style_; }
  void set_style(const SceneStyle& style) { style_ = style; }

 private:
  struct Gpu;
  explicit GlScene(const SceneStyle& style);
  SceneStyle style_;
  std::unique_ptr<Gpu> gpu_;
  DrawCounts counts_;
};

/// The linear-to-sRGB transfer function the shaders apply, for clear colours.
double LinearToSrgb(double linear);

}  // namespace choreo::render_gl
