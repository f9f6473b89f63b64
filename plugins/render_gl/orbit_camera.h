// The viewer's camera: an orbit around a target point, driven by mouse drags and the wheel, and
// the pixel maths shared by picking and label overlays. Pure double-precision maths, no OpenGL, so
// it is tested on its own.
#pragma once

#include <optional>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "choreo/sdk/renderer.h"
#include "choreo/sdk/viewer.h"

namespace choreo::render_gl {

/// An orbit camera: the eye sits at `distance` from `target`, at an azimuth and an elevation
/// measured about the up axis of the camera it started from.
class OrbitCamera {
 public:
  /// Starts at `start` exactly (its eye, target, up and field of view).
  explicit OrbitCamera(const sdk::Camera& start);

  /// The current camera.
  sdk::Camera camera() const;
  double distance() const { return distance_; }
  const glm::dvec3& target() const { return target_; }

  /// Turns the eye about the target by a drag of (dx, dy) pixels (window y grows downwards): the
  /// scene turns with the cursor, so a right drag turns it left to right and a down drag raises
  /// the eye. The elevation stops short of the poles.
  void Orbit(double dx, double dy);
  /// Moves the target (and the eye with it) in the view plane so the point under the cursor
  /// follows a drag of (dx, dy) pixels in a viewport `viewport_height` pixels tall.
  void Pan(double dx, double dy, int viewport_height);
  /// Moves the eye towards the target by `steps` wheel steps (negative steps move away).
  void Zoom(double steps);

 private:
  glm::dvec3 target_;
  glm::dvec3 up_;     // unit
  glm::dvec3 east_;   // unit, perpendicular to up_: azimuth 0
  glm::dvec3 north_;  // up_ × east_: azimuth π/2
  double distance_;
  double azimuth_;    // rad
  double elevation_;  // rad, in (-π/2, π/2)
  double vertical_fov_;
};

/// The view matrix of `camera` with `origin` moved to (0, 0, 0), so float precision is spent near
/// the scene rather than near the world origin.
glm::dmat4 ViewMatrix(const sdk::Camera& camera, const glm::dvec3& origin);
/// The OpenGL projection matrix of `camera` for a viewport of aspect `width / height`.
glm::dmat4 ProjectionMatrix(const sdk::Camera& camera, double aspect, double z_near, double z_far);

/// The ray from the eye through window pixel (x, y) (top-left origin, may be fractional) of a
/// `width` × `height` window, as the renderer draws it.
sdk::PickRay RayThroughPixel(const sdk::Camera& camera, double x, double y, int width, int height);
/// The window pixel (top-left origin) where `point` appears, or nothing when it lies behind the
/// eye.
std::optional<glm::dvec2> ProjectToPixel(const sdk::Camera& camera, const glm::dvec3& point,
                                         int width, int height);

}  // namespace choreo::render_gl
