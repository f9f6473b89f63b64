// The geometry service: analytic answers for every shape type, and the Embree-backed service
// against the brute-force reference on random scenes (same shape, same distance, same point).
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "geometry_service.h"
#include "shape_queries.h"
#ifdef CHOREO_HAVE_EMBREE
#include "embree_geometry.h"
#endif

namespace choreo::core {
namespace {

sdk::Shape Sphere(glm::dvec3 c, double r) {
  sdk::Shape s;
  s.type = sdk::ShapeType::kSphere;
  s.position = c;
  s.radius = r;
  return s;
}

sdk::Shape Oriented(sdk::ShapeType type, glm::dvec3 c, glm::dvec3 axis, double h, double r) {
  sdk::Shape s;
  s.type = type;
  s.position = c;
  s.axis = axis;
  s.half_height = h;
  s.radius = r;
  return s;
}

sdk::Shape Box(glm::dvec3 c, glm::dvec3 half, glm::dquat rot) {
  sdk::Shape s;
  s.type = sdk::ShapeType::kBox;
  s.position = c;
  s.half_extents = half;
  s.rotation = rot;
  return s;
}

sdk::Shape Plane(double height) {
  sdk::Shape s;
  s.type = sdk::ShapeType::kPlane;
  s.position = {0, 0, height};
  s.axis = {0, 0, 1};
  return s;
}

TEST(ShapeQueries, SphereRayAndClosest) {
  sdk::Shape s = Sphere({0, 0, 0}, 2.0);
  auto hit = shapes::Ray(s, 0, {-5, 0, 0}, {1, 0, 0}, 100);
  ASSERT_TRUE(hit);
  EXPECT_DOUBLE_EQ(hit->t, 3.0);
  EXPECT_DOUBLE_EQ(hit->normal.x, -1.0);
  // from inside, the exit
  hit = shapes::Ray(s, 0, {0, 0, 0}, {0, 1, 0}, 100);
  ASSERT_TRUE(hit);
  EXPECT_DOUBLE_EQ(hit->t, 2.0);
  auto c = shapes::Closest(s, 0, {0, 0, 5});
  EXPECT_DOUBLE_EQ(c.distance, 3.0);
  EXPECT_DOUBLE_EQ(c.point.z, 2.0);
  EXPECT_DOUBLE_EQ(shapes::Closest(s, 0, {0.5, 0, 0}).distance, -1.5);
}

TEST(ShapeQueries, CapsuleSideAndCap) {
  sdk::Shape s = Oriented(sdk::ShapeType::kCapsule, {0, 0, 0}, {0, 0, 2}, 1.0, 0.5);
  ASSERT_TRUE(shapes::Normalize(s).ok());
  EXPECT_DOUBLE_EQ(s.axis.z, 1.0);
  auto side = shapes::Ray(s, 0, {-3, 0, 0.5}, {1, 0, 0}, 10);
  ASSERT_TRUE(side);
  EXPECT_NEAR(side->t, 2.5, 1e-15);
  auto cap = shapes::Ray(s, 0, {0, 0, 5}, {0, 0, -1}, 10);
  ASSERT_TRUE(cap);
  EXPECT_NEAR(cap->t, 5 - 1.5, 1e-15);
  EXPECT_NEAR(cap->normal.z, 1.0, 1e-15);
  // a point beside the end cap: distance to the cap sphere
  EXPECT_NEAR(shapes::Closest(s, 0, {3, 0, 5}).distance, std::hypot(3.0, 4.0) - 0.5, 1e-14);
}

TEST(ShapeQueries, CylinderCapsAreFlat) {
  sdk::Shape s = Oriented(sdk::ShapeType::kCylinder, {1, 1, 1}, {0, 0, 1}, 1.0, 0.5);
  auto top = shapes::Ray(s, 0, {1.2, 1, 5}, {0, 0, -1}, 10);
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->t, 3.0, 1e-15);
  EXPECT_NEAR(top->normal.z, 1.0, 1e-15);
  // the rim: beyond the radius the ray passes the cap
  EXPECT_FALSE(shapes::Ray(s, 0, {1.6, 1, 5}, {0, 0, -1}, 10));
  // corner region: distance to the rim circle
  EXPECT_NEAR(shapes::Closest(s, 0, {1 + 0.5 + 0.3, 1, 2 + 0.4}).distance, 0.5, 1e-14);
  // inside, nearer the side than the caps
  auto in = shapes::Closest(s, 0, {1.4, 1, 1});
  EXPECT_NEAR(in.distance, -0.1, 1e-14);
  EXPECT_NEAR(in.normal.x, 1.0, 1e-14);
}

TEST(ShapeQueries, RotatedBox) {
  const glm::dquat rot = glm::angleAxis(M_PI / 4, glm::dvec3(0, 0, 1));
  sdk::Shape s = Box({0, 0, 0}, {1, 1, 1}, rot);
  // along x the rotated box reaches √2
  auto hit = shapes::Ray(s, 0, {-5, 0, 0}, {1, 0, 0}, 10);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 5 - std::sqrt(2.0), 1e-14);
  auto c = shapes::Closest(s, 0, {0, 0, 3});
  EXPECT_NEAR(c.distance, 2.0, 1e-14);
  EXPECT_NEAR(shapes::Closest(s, 0, {0, 0, 0.25}).distance, -0.75, 1e-14);
  glm::dvec3 lo, hi;
  ASSERT_TRUE(shapes::Bounds(s, 0, lo, hi));
  EXPECT_NEAR(hi.x, std::sqrt(2.0), 1e-14);
}

TEST(ShapeQueries, TriangleBothFacesAndEdges) {
  sdk::Shape s;
  s.type = sdk::ShapeType::kMesh;
  s.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  auto from_below = shapes::Ray(s, 0, {0.2, 0.2, -1}, {0, 0, 1}, 10);
  ASSERT_TRUE(from_below);
  EXPECT_DOUBLE_EQ(from_below->t, 1.0);
  EXPECT_DOUBLE_EQ(from_below->normal.z, -1.0);  // the face the ray sees
  EXPECT_FALSE(shapes::Ray(s, 0, {0.8, 0.8, -1}, {0, 0, 1}, 10));
  auto edge = shapes::Closest(s, 0, {1, 1, 0});
  EXPECT_NEAR(edge.distance, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(edge.point.x, 0.5, 1e-15);
}

TEST(ShapeQueries, InvalidShapesAreRefusedWithTheReason) {
  sdk::Shape s = Sphere({0, 0, 0}, -1);
  EXPECT_NE(shapes::Normalize(s).message().find("radius must be positive"), std::string::npos);
  sdk::Shape m;
  m.type = sdk::ShapeType::kMesh;
  m.vertices = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_NE(shapes::Normalize(m).message().find("3 vertices per triangle"), std::string::npos);
  sdk::Shape c = Oriented(sdk::ShapeType::kCapsule, {0, 0, 0}, {0, 0, 0}, 1, 1);
  EXPECT_NE(shapes::Normalize(c).message().find("axis"), std::string::npos);
}

TEST(GeometryService, HandlesDetectStaleUseAndVersionsCountEdits) {
  auto g = MakeGeometryService();
  auto a = g->Add(Sphere({0, 0, 0}, 1));
  ASSERT_TRUE(a.ok());
  const uint64_t v = g->Version();
  ASSERT_TRUE(g->Move(a.value(), Sphere({5, 0, 0}, 1)).ok());
  EXPECT_GT(g->Version(), v);
  auto hit = g->RayCast({0, 0, 0}, {1, 0, 0}, 100);
  ASSERT_TRUE(hit);
  EXPECT_DOUBLE_EQ(hit->distance, 4.0);  // the moved sphere, not the old one
  ASSERT_TRUE(g->Remove(a.value()).ok());
  EXPECT_EQ(g->Get(a.value()), nullptr);
  EXPECT_FALSE(g->Remove(a.value()).ok());
  EXPECT_FALSE(g->RayCast({0, 0, 0}, {1, 0, 0}, 100));
}

// a random scene of every bounded shape type plus a ground plane
void FillRandom(ShapeStore& g, std::mt19937_64& rng, int count) {
  std::uniform_real_distribution<double> pos(-20, 20), size(0.1, 2.0), unit(-1, 1);
  ASSERT_TRUE(g.Add(Plane(-25)).ok());
  for (int i = 0; i < count; ++i) {
    const glm::dvec3 c(pos(rng), pos(rng), pos(rng));
    const glm::dvec3 axis(unit(rng), unit(rng), unit(rng) + 1.5);
    switch (i % 5) {
      case 0: ASSERT_TRUE(g.Add(Sphere(c, size(rng))).ok()); break;
      case 1: ASSERT_TRUE(g.Add(Oriented(sdk::ShapeType::kCapsule, c, axis, size(rng), size(rng) * 0.5)).ok()); break;
      case 2: ASSERT_TRUE(g.Add(Oriented(sdk::ShapeType::kCylinder, c, axis, size(rng), size(rng) * 0.5)).ok()); break;
      case 3:
        ASSERT_TRUE(g.Add(Box(c, {size(rng), size(rng), size(rng)},
                              glm::normalize(glm::dquat(unit(rng), unit(rng), unit(rng), unit(rng)))))
                        .ok());
        break;
      default: {
        sdk::Shape m;
        m.type = sdk::ShapeType::kMesh;
        for (int t = 0; t < 4; ++t) {
          for (int k = 0; k < 3; ++k) m.vertices.push_back(c + glm::dvec3(unit(rng), unit(rng), unit(rng)) * 2.0);
        }
        ASSERT_TRUE(g.Add(m).ok());
      }
    }
  }
}

#ifdef CHOREO_HAVE_EMBREE
TEST(EmbreeGeometry, AgreesWithBruteForceExactly) {
  std::mt19937_64 rng(7);
  BruteForceGeometry brute;
  EmbreeGeometry embree;
  {
    std::mt19937_64 a(11), b(11);
    FillRandom(brute, a, 400);
    FillRandom(embree, b, 400);
  }
  std::uniform_real_distribution<double> pos(-25, 25), unit(-1, 1), radius(0.5, 6);
  int ray_hits = 0, closest_hits = 0, overlaps = 0;
  for (int q = 0; q < 2000; ++q) {
    const glm::dvec3 o(pos(rng), pos(rng), pos(rng));
    const glm::dvec3 d = glm::normalize(glm::dvec3(unit(rng), unit(rng), unit(rng)));
    auto rb = brute.RayCast(o, d, 60);
    auto re = embree.RayCast(o, d, 60);
    ASSERT_EQ(rb.has_value(), re.has_value()) << "ray " << q;
    if (rb) {
      ++ray_hits;
      EXPECT_EQ(rb->shape, re->shape) << "ray " << q;
      EXPECT_EQ(rb->distance, re->distance) << "ray " << q;  // the same double arithmetic
      EXPECT_EQ(rb->triangle, re->triangle);
    }
    const double r = radius(rng);
    auto cb = brute.Closest(o, r);
    auto ce = embree.Closest(o, r);
    ASSERT_EQ(cb.has_value(), ce.has_value()) << "closest " << q;
    if (cb) {
      ++closest_hits;
      EXPECT_EQ(cb->distance, ce->distance) << "closest " << q;
      EXPECT_EQ(cb->point, ce->point);
    }
    std::vector<uint32_t> ob, oe;
    brute.OverlapSphere(o, r, [&](sdk::ShapeId id, const sdk::Shape&) { ob.push_back(id.index); });
    embree.OverlapSphere(o, r, [&](sdk::ShapeId id, const sdk::Shape&) { oe.push_back(id.index); });
    EXPECT_EQ(ob, oe) << "overlap " << q;
    overlaps += static_cast<int>(ob.size());
  }
  // the scene is dense enough that every query kind is exercised
  EXPECT_GT(ray_hits, 500);
  EXPECT_GT(closest_hits, 500);
  EXPECT_GT(overlaps, 500);
}

TEST(EmbreeGeometry, EditsBetweenQueriesAreSeen) {
  EmbreeGeometry g;
  auto id = g.Add(Sphere({10, 0, 0}, 1));
  ASSERT_TRUE(id.ok());
  EXPECT_DOUBLE_EQ(g.RayCast({0, 0, 0}, {1, 0, 0}, 100)->distance, 9.0);
  ASSERT_TRUE(g.Move(id.value(), Sphere({20, 0, 0}, 1)).ok());
  EXPECT_DOUBLE_EQ(g.RayCast({0, 0, 0}, {1, 0, 0}, 100)->distance, 19.0);
  ASSERT_TRUE(g.Add(Sphere({5, 0, 0}, 0.5)).ok());
  EXPECT_DOUBLE_EQ(g.RayCast({0, 0, 0}, {1, 0, 0}, 100)->distance, 4.5);
  ASSERT_TRUE(g.Remove(id.value()).ok());
  EXPECT_DOUBLE_EQ(g.Closest({19, 0, 0}, 100)->distance, 13.5);
}
#endif

}  // namespace
}  // namespace choreo::core
