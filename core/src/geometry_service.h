// The kernel's geometry service: shapes registered by objects, queried exactly in double
// precision. ShapeStore keeps the shapes; the brute-force backend visits every shape per query
// (the reference, and the fallback without Embree); the Embree backend (embree_geometry.h) uses a
// padded float BVH to pick candidates and finishes each in double (shape_queries.h).
#pragma once

#include <memory>
#include <vector>

#include "choreo/sdk/geometry.h"

namespace choreo::core {

/// Shape storage with handles and edit versioning; subclasses answer the queries.
class ShapeStore : public sdk::GeometryService {
 public:
  /// Registers a shape owned by the object at world index `owner`.
  sdk::Result<sdk::ShapeId> AddOwned(const sdk::Shape& shape, uint32_t owner);

  sdk::Result<sdk::ShapeId> Add(const sdk::Shape& shape) override { return AddOwned(shape, 0xffffffffu); }
  sdk::Status Move(sdk::ShapeId id, const sdk::Shape& shape) override;
  sdk::Status Remove(sdk::ShapeId id) override;
  const sdk::Shape* Get(sdk::ShapeId id) const override;
  uint64_t Version() const override { return version_; }
  void ForEach(const std::function<void(sdk::ShapeId, const sdk::Shape&)>& fn) const override;
  /// The shape in a slot (used or not); slots move when the store grows, so hold indices.
  const sdk::Shape& shape_at(uint32_t index) const { return slots_[index].shape; }

 protected:
  struct Slot {
    sdk::Shape shape;
    uint32_t generation = 0;
    bool used = false;
  };
  /// Called after a slot was filled, changed or emptied.
  virtual void OnChanged(uint32_t index) { (void)index; }
  std::vector<Slot> slots_;
  uint64_t version_ = 0;
};

/// Every query visits every shape.
class BruteForceGeometry final : public ShapeStore {
 public:
  std::optional<sdk::RayHit> RayCast(const glm::dvec3& origin, const glm::dvec3& direction,
                                     double max_distance) const override;
  std::optional<sdk::ClosestPoint> Closest(const glm::dvec3& point, double radius) const override;
  void OverlapSphere(const glm::dvec3& centre, double radius,
                     const std::function<void(sdk::ShapeId, const sdk::Shape&)>& fn) const override;
};

/// The backend a world uses: Embree when built with it (CHOREO_GEOMETRY=brute forces the
/// reference implementation), else brute force.
std::unique_ptr<ShapeStore> MakeGeometryService();

/// The view of the geometry service one object gets from its Host: shapes it adds carry its
/// world index as owner. Stateless apart from that index, so worker threads may share it.
class OwnedGeometry final : public sdk::GeometryService {
 public:
  OwnedGeometry(ShapeStore* impl, uint32_t owner) : impl_(impl), owner_(owner) {}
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
  ShapeStore* impl_;
  uint32_t owner_;
};

}  // namespace choreo::core
