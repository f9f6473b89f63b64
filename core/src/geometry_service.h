// The kernel's geometry service: exact double-precision queries over registered shapes.
#pragma once

#include <vector>

#include "choreo/sdk/geometry.h"

namespace choreo::core {

/// Brute-force implementation of sdk::GeometryService: every query visits every shape. Planes and
/// spheres are supported; other shape types are refused at Add with a message.
class GeometryServiceImpl final : public sdk::GeometryService {
 public:
  /// Registers a shape owned by the object at world index `owner`.
  sdk::Result<sdk::ShapeId> AddOwned(const sdk::Shape& shape, uint32_t owner);

  sdk::Result<sdk::ShapeId> Add(const sdk::Shape& shape) override { return AddOwned(shape, 0xffffffffu); }
  sdk::Status Move(sdk::ShapeId id, const sdk::Shape& shape) override;
  sdk::Status Remove(sdk::ShapeId id) override;
  const sdk::Shape* Get(sdk::ShapeId id) const override;
  uint64_t Version() const override { return version_; }
  void ForEach(const std::function<void(sdk::ShapeId, const sdk::Shape&)>& fn) const override;
  std::optional<sdk::RayHit> RayCast(const glm::dvec3& origin, const glm::dvec3& direction,
                                     double max_distance) const override;
  std::optional<sdk::ClosestPoint> Closest(const glm::dvec3& point, double radius) const override;
  void OverlapSphere(const glm::dvec3& centre, double radius,
                     const std::function<void(sdk::ShapeId, const sdk::Shape&)>& fn) const override;

 private:
  struct Slot {
    sdk::Shape shape;
    uint32_t generation = 0;
    bool used = false;
  };
  static sdk::Status Check(const sdk::Shape& shape);
  std::vector<Slot> slots_;
  uint64_t version_ = 0;
};

/// The view of the geometry service one object gets from its Host: shapes it adds carry its
/// world index as owner. Stateless apart from that index, so worker threads may share it.
class OwnedGeometry final : public sdk::GeometryService {
 public:
  OwnedGeometry(GeometryServiceImpl* impl, uint32_t owner) : impl_(impl), owner_(owner) {}
  sdk::Result<sdk::ShapeId> Add(const sdk::Shape& shape) override {
    return impl_->AddOwned(shape, owner_);
  }
  sdk::Status Move(sdk::ShapeId id, const sdk::Shape& shape) override { return impl_->Move(id, shape); }
  sdk::Status Remove(sdk::ShapeId id) override { return impl_->Remove(id); }
  const sdk::Shape* Get(sdk::ShapeId id) const override { return impl_->Get(id); }
  uint64_t Version() const override { return impl_->Version(); }
  void ForEach(const std::function<void(sdk::ShapeId, const sdk::Shape&)>& fn) const override {
    impl_->ForEach(fn);
  }
  std::optional<sdk::RayHit> RayCast(const glm::dvec3& origin, const glm::dvec3& direction,
                                     double max_distance) const override {
    return impl_->RayCast(origin, direction, max_distance);
  }
  std::optional<sdk::ClosestPoint> Closest(const glm::dvec3& point, double radius) const override {
    return impl_->Closest(point, radius);
  }
  void OverlapSphere(const glm::dvec3& centre, double radius,
                     const std::function<void(sdk::ShapeId, const sdk::Shape&)>& fn) const override {
    impl_->OverlapSphere(centre, radius, fn);
  }

 private:
  GeometryServiceImpl* impl_;
  uint32_t owner_;
};

}  // namespace choreo::core
