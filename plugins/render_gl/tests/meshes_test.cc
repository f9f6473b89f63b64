// The unit meshes are closed, outward-facing and of the right size: their volumes (by the
// divergence theorem) match the shapes they stand for.
#include "meshes.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

namespace choreo::render_gl {
namespace {

// signed volume of a closed triangle mesh; positive when the faces wind counter-clockwise outwards
double Volume(const MeshData& m) {
  double v = 0.0;
  for (size_t k = 0; k + 2 < m.indices.size(); k += 3) {
    const glm::dvec3 a(m.positions[m.indices[k]]), b(m.positions[m.indices[k + 1]]),
        c(m.positions[m.indices[k + 2]]);
    v += glm::dot(a, glm::cross(b, c)) / 6.0;
  }
  return v;
}

void ExpectWellFormed(const MeshData& m) {
  ASSERT_EQ(m.positions.size(), m.normals.size());
  ASSERT_EQ(m.indices.size() % 3, 0u);
  for (uint32_t i : m.indices) ASSERT_LT(i, m.positions.size());
  for (const glm::vec3& n : m.normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
  // every face turns its front the way its vertices' normals point
  for (size_t k = 0; k + 2 < m.indices.size(); k += 3) {
    const glm::vec3 &a = m.positions[m.indices[k]], &b = m.positions[m.indices[k + 1]],
                    &c = m.positions[m.indices[k + 2]];
    const glm::vec3 n =
        m.normals[m.indices[k]] + m.normals[m.indices[k + 1]] + m.normals[m.indices[k + 2]];
    EXPECT_GT(glm::dot(glm::cross(b - a, c - a), n), 0.0f) << "triangle " << k / 3;
  }
}

TEST(Meshes, SphereIsAClosedUnitSphere) {
  const MeshData m = UnitSphere(32, 16);
  ExpectWellFormed(m);
  for (size_t k = 0; k < m.positions.size(); ++k) {
    EXPECT_NEAR(glm::length(m.positions[k]), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::distance(m.positions[k], m.normals[k]), 0.0f, 1e-5f);
  }
  // an inscribed polyhedron: a little under 4π/3
  const double v = Volume(m);
  EXPECT_LT(v, 4.0 * M_PI / 3.0);
  EXPECT_GT(v, 0.97 * 4.0 * M_PI / 3.0);
}

TEST(Meshes, CylinderIsClosedFromZeroToOne) {
  const MeshData m = UnitCylinder(32);
  ExpectWellFormed(m);
  for (const glm::vec3& p : m.positions) {
    EXPECT_GE(p.z, 0.0f);
    EXPECT_LE(p.z, 1.0f);
    EXPECT_LE(std::hypot(p.x, p.y), 1.0f + 1e-5f);
  }
  // the inscribed 32-gon's area times the unit height
  EXPECT_NEAR(Volume(m), 16.0 * std::sin(2.0 * M_PI / 32.0), 1e-5);
}

TEST(Meshes, CubeSpansMinusOneToOne) {
  const MeshData m = UnitCube();
  ExpectWellFormed(m);
  EXPECT_EQ(m.indices.size(), 36u);
  for (const glm::vec3& p : m.positions) {
    EXPECT_EQ(std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)}), 1.0f);
  }
  EXPECT_NEAR(Volume(m), 8.0, 1e-9);
}

}  // namespace
}  // namespace choreo::render_gl
