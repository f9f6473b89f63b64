// Exact double-precision queries against one primitive of one shape: the narrow phase of the
// geometry service, shared by the brute-force and the Embree-backed implementations.
#pragma once

#include <optional>

#include "choreo/sdk/geometry.h"

namespace choreo::core::shapes {

/// Checks a shape and normalises its axis and rotation in place; the error says what is wrong.
sdk::Status Normalize(sdk::Shape& shape);

/// Primitives of a shape: 1 for analytic shapes, one per triangle for meshes.
int PrimitiveCount(const sdk::Shape& shape);

/// True when the shape is bounded (everything but planes); then lo/hi hold its exact bounds.
bool Bounds(const sdk::Shape& shape, int primitive, glm::dvec3& lo, glm::dvec3& hi);

/// A ray hit: distance along the unit direction, and the outward normal there.
struct Hit {
  double t = 0.0;
  glm::dvec3 normal{0.0};
};

/// The first crossing of the surface by origin + t·dir, t in (0, t_max]; `dir` must be unit.
/// From inside a solid, that is the exit point.
std::optional<Hit> Ray(const sdk::Shape& shape, int primitive, const glm::dvec3& origin,
                       const glm::dvec3& dir, double t_max);

/// The closest surface point, its outward normal and the signed distance (negative inside a
/// solid; meshes and triangles have no inside).
sdk::ClosestPoint Closest(const sdk::Shape& shape, int primitive, const glm::dvec3& p);

}  // namespace choreo::core::shapes
