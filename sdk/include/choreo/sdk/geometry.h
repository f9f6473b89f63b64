// The geometry service: shapes registered by environments and simulators, queried in double
// precision (DESIGN.md §3 "Geometry"). No backend types appear here.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "choreo/sdk/export.h"
#include "choreo/sdk/status.h"

namespace choreo::sdk {

/// Analytic shapes the service knows.
enum class ShapeType : int {
  kPlane,     ///< point `position`, unit normal `axis`; the solid half space lies below it
  kSphere,    ///< centre `position`, `radius`
  kCapsule,   ///< centre `position`, unit `axis`, `half_height` of the core segment, `radius`
  kCylinder,  ///< centre `position`, unit `axis`, `half_height`, `radius` (capped)
  kBox,       ///< centre `position`, `half_extents` along the axes of `rotation`
  kMesh,      ///< triangles `vertices` (3 per triangle, world frame); a surface with no inside
};

/// A shape as registered. Units: metres. `friction` and `restitution` are dimensionless and read
/// by simulators that implement a response; the service itself only answers queries.
struct Shape {
  ShapeType type = ShapeType::kSphere;
  glm::dvec3 position{0.0};
  glm::dvec3 axis{0.0, 0.0, 1.0};
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
  glm::dvec3 half_extents{0.5};
  double radius = 0.5;
  double half_height = 0.5;
  std::vector<glm::dvec3> vertices;  ///< kMesh only
  double friction = 0.8;
  double restitution = 0.0;
  uint32_t owner = 0xffffffffu;  ///< world index of the registering object (set by the service)
};

/// A handle to a registered shape; stale handles are detected by generation.
struct ShapeId {
  uint32_t index = 0xffffffffu;
  uint32_t generation = 0;
  bool valid() const { return index != 0xffffffffu; }
  bool operator==(const ShapeId& o) const { return index == o.index && generation == o.generation; }
};

/// The closest hit of a ray.
struct RayHit {
  ShapeId shape;
  int32_t triangle = -1;  ///< index of the triangle hit, for meshes
  double distance = 0.0;  ///< along the unit direction, metres
  glm::dvec3 point{0.0};
  glm::dvec3 normal{0.0};  ///< outward unit normal at the hit
};

/// The closest surface point to a query point.
struct ClosestPoint {
  ShapeId shape;
  int32_t triangle = -1;  ///< index of the closest triangle, for meshes
  double distance = 0.0;  ///< signed: negative inside the shape
  glm::dvec3 point{0.0};
  glm::dvec3 normal{0.0};  ///< outward unit normal at `point`
};

/// Shapes of the world, queried exactly in double precision (a float broad phase, padded, only
/// selects candidates). Edits (Add, Move, Remove) happen between steps, from Prepare, an
/// environment's ApplyEdits or an action; queries may come from worker threads during a step
/// (const methods are thread-safe while no edit is under way).
class CHOREO_SDK_API GeometryService {
 public:
  virtual ~GeometryService();
  /// Registers a shape; an invalid shape (non-positive radius, zero axis) is an error.
  virtual Result<ShapeId> Add(const Shape& shape) = 0;
  /// Replaces a registered shape's description (moves it).
  virtual Status Move(ShapeId id, const Shape& shape) = 0;
  /// Unregisters a shape.
  virtual Status Remove(ShapeId id) = 0;
  /// The shape behind a handle, or nullptr when stale.
  virtual const Shape* Get(ShapeId id) const = 0;
  /// Increases on every edit: simulators that cache shapes refresh when it changes.
  virtual uint64_t Version() const = 0;
  /// Calls `fn` for each registered shape, in registration order.
  virtual void ForEach(const std::function<void(ShapeId, const Shape&)>& fn) const = 0;
  /// The closest hit along `origin + t·direction` for t in (0, max_distance]; direction need not
  /// be unit.
  virtual std::optional<RayHit> RayCast(const glm::dvec3& origin, const glm::dvec3& direction,
                                        double max_distance) const = 0;
  /// The closest surface point among shapes whose surface lies within `radius` of `point`.
  virtual std::optional<ClosestPoint> Closest(const glm::dvec3& point, double radius) const = 0;
  /// Calls `fn` for every shape whose solid overlaps the sphere (`centre`, `radius`).
  virtual void OverlapSphere(const glm::dvec3& centre, double radius,
                             const std::function<void(ShapeId, const Shape&)>& fn) const = 0;
};

}  // namespace choreo::sdk
