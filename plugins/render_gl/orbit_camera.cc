// Orbit camera and pixel maths (see orbit_camera.h).
#include "orbit_camera.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace choreo::render_gl {

namespace {

constexpr double kRadiansPerPixel = 0.006;
constexpr double kZoomPerStep = 0.85;
constexpr double kPoleMargin = 1e-3;  // rad kept between the eye and the up axis

// a unit vector perpendicular to unit `n`
glm::dvec3 AnyPerpendicular(const glm::dvec3& n) {
  const glm::dvec3 other = std::fabs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  return glm::normalize(glm::cross(n, other));
}

// the camera's orthonormal basis, built exactly as the ray tracer builds it
struct Basis {
  glm::dvec3 forward, right, up;
};

Basis BasisOf(const sdk::Camera& camera) {
  Basis b;
  b.forward = glm::normalize(camera.target - camera.eye);
  b.right = glm::normalize(glm::cross(b.forward, camera.up));
  b.up = glm::cross(b.right, b.forward);
  return b;
}

}  // namespace

OrbitCamera::OrbitCamera(const sdk::Camera& start)
    : target_(start.target), vertical_fov_(start.vertical_fov) {
  // a usable up axis even from a careless scene
  up_ = glm::length(start.up) > 0.0 ? glm::normalize(start.up) : glm::dvec3(0, 0, 1);
  glm::dvec3 offset = start.eye - start.target;
  distance_ = glm::length(offset);
  if (!(distance_ > 0.0)) {
    distance_ = 1.0;
    offset = AnyPerpendicular(up_);
  }
  // azimuth 0 is where the eye starts, so camera() gives the start back
  const glm::dvec3 dir = offset / glm::length(offset);
  const glm::dvec3 flat = dir - glm::dot(dir, up_) * up_;
  east_ = glm::length(flat) > 1e-12 ? glm::normalize(flat) : AnyPerpendicular(up_);
  north_ = glm::cross(up_, east_);
  azimuth_ = 0.0;
  const double limit = 0.5 * M_PI - kPoleMargin;
  elevation_ = std::clamp(std::asin(std::clamp(glm::dot(dir, up_), -1.0, 1.0)), -limit, limit);
}

sdk::Camera OrbitCamera::camera() const {
  sdk::Camera c;
  const glm::dvec3 dir =
      std::cos(elevation_) * (std::cos(azimuth_) * east_ + std::sin(azimuth_) * north_) +
      std::sin(elevation_) * up_;
  c.target = target_;
  c.eye = target_ + distance_ * dir;
  c.up = up_;
  c.vertical_fov = vertical_fov_;
  return c;
}

void OrbitCamera::Orbit(double dx, double dy) {
  // the scene follows the cursor: the eye moves against it
  azimuth_ -= kRadiansPerPixel * dx;
  const double limit = 0.5 * M_PI - kPoleMargin;
  elevation_ = std::clamp(elevation_ + kRadiansPerPixel * dy, -limit, limit);
}

void OrbitCamera::Pan(double dx, double dy, int viewport_height) {
  // metres per pixel in the plane through the target
  const double scale =
      2.0 * distance_ * std::tan(0.5 * vertical_fov_) / std::max(1, viewport_height);
  const Basis b = BasisOf(camera());
  target_ += scale * (-dx * b.right + dy * b.up);
}

void OrbitCamera::Zoom(double steps) {
  distance_ = std::clamp(distance_ * std::pow(kZoomPerStep, steps), 1e-4, 1e7);
}

glm::dmat4 ViewMatrix(const sdk::Camera& camera, const glm::dvec3& origin) {
  return glm::lookAt(camera.eye - origin, camera.target - origin, camera.up);
}

glm::dmat4 ProjectionMatrix(const sdk::Camera& camera, double aspect, double z_near, double z_far) {
  return glm::perspective(camera.vertical_fov, aspect, z_near, z_far);
}

sdk::PickRay RayThroughPixel(const sdk::Camera& camera, double x, double y, int width, int height) {
  // the same pinhole model as the ray tracer: pixel edges at the image borders
  const Basis b = BasisOf(camera);
  const double half_h = std::tan(0.5 * camera.vertical_fov);
  const double half_w = half_h * width / std::max(1, height);
  const double u = (2.0 * x / std::max(1, width) - 1.0) * half_w;
  const double v = (1.0 - 2.0 * y / std::max(1, height)) * half_h;
  sdk::PickRay ray;
  ray.origin = camera.eye;
  ray.direction = glm::normalize(b.forward + u * b.right + v * b.up);
  return ray;
}

std::optional<glm::dvec2> ProjectToPixel(const sdk::Camera& camera, const glm::dvec3& point,
                                         int width, int height) {
  const Basis b = BasisOf(camera);
  const glm::dvec3 d = point - camera.eye;
  const double depth = glm::dot(d, b.forward);
  if (!(depth > 1e-9)) return std::nullopt;
  const double half_h = std::tan(0.5 * camera.vertical_fov);
  const double half_w = half_h * width / std::max(1, height);
  const double u = glm::dot(d, b.right) / depth / half_w;
  const double v = glm::dot(d, b.up) / depth / half_h;
  return glm::dvec2(0.5 * (u + 1.0) * width, 0.5 * (1.0 - v) * height);
}

}  // namespace choreo::render_gl
