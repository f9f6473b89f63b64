// The Embree 3 backend of the geometry service: a float BVH over padded bounds of every bounded
// shape (one user geometry per shape, one primitive per triangle of a mesh) selects candidates;
// each candidate is finished exactly in double (shape_queries.h). Planes, being unbounded, are
// tested directly. No Embree type leaves this file pair.
#pragma once

#include <mutex>

#include "geometry_service.h"

namespace choreo::core {

class EmbreeGeometry final : public ShapeStore {
 public:
  EmbreeGeometry();
  ~EmbreeGeometry() override;

  std::optional<sdk::RayHit> RayCast(const glm::dvec3& origin, const glm::dvec3& direction,
                                     double max_distance) const override;
  std::optional<sdk::ClosestPoint> Closest(const glm::dvec3& point, double radius) const override;
  void OverlapSphere(const glm::dvec3& centre, double radius,
                     const std::function<void(sdk::ShapeId, const sdk::Shape&)>& fn) const override;

  /// Float bounds are widened by this fraction of their magnitude (plus 1e-7 m) so that rounding
  /// never drops a true candidate; rays farther than about 1e4 m from their origin may need more.
  static constexpr double kPadRelative = 1e-5;

 private:
  void OnChanged(uint32_t index) override;
  void CommitIfDirty() const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
  mutable std::mutex commit_mutex_;
};

}  // namespace choreo::core
