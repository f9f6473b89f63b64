// Unit meshes (see meshes.h).
#include "meshes.h"

#include <cmath>

namespace choreo::render_gl {

namespace {

uint32_t AddVertex(MeshData& m, const glm::vec3& p, const glm::vec3& n) {
  m.positions.push_back(p);
  m.normals.push_back(n);
  return static_cast<uint32_t>(m.positions.size() - 1);
}

void AddTriangle(MeshData& m, uint32_t a, uint32_t b, uint32_t c) {
  m.indices.insert(m.indices.end(), {a, b, c});
}

}  // namespace

MeshData UnitSphere(int slices, int stacks) {
  MeshData m;
  // a latitude-longitude grid; the seam repeats its column so each vertex has one normal
  for (int i = 0; i <= stacks; ++i) {
    const double theta = M_PI * i / stacks;  // from the north pole
    for (int j = 0; j <= slices; ++j) {
      const double phi = 2.0 * M_PI * j / slices;
      const glm::vec3 p(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                        std::cos(theta));
      AddVertex(m, p, p);
    }
  }
  // two triangles per cell, none at the poles' collapsed edges
  const uint32_t row = static_cast<uint32_t>(slices + 1);
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const uint32_t a = i * row + j, b = a + 1, c = a + row, d = c + 1;
      if (i != 0) AddTriangle(m, a, c, b);
      if (i != stacks - 1) AddTriangle(m, b, c, d);
    }
  }
  return m;
}

MeshData UnitCylinder(int sides) {
  MeshData m;
  // the side: two rings sharing radial normals
  for (int j = 0; j <= sides; ++j) {
    const double phi = 2.0 * M_PI * j / sides;
    const glm::vec3 n(std::cos(phi), std::sin(phi), 0.0f);
    AddVertex(m, n, n);
    AddVertex(m, n + glm::vec3(0, 0, 1), n);
  }
  for (int j = 0; j < sides; ++j) {
    const uint32_t a = 2 * j, b = a + 1, c = a + 2, d = a + 3;
    AddTriangle(m, a, c, b);
    AddTriangle(m, b, c, d);
  }
  // the caps: fans with flat normals
  for (const float z : {0.0f, 1.0f}) {
    const glm::vec3 n(0, 0, z > 0.5f ? 1.0f : -1.0f);
    const uint32_t centre = AddVertex(m, glm::vec3(0, 0, z), n);
    for (int j = 0; j <= sides; ++j) {
      const double phi = 2.0 * M_PI * j / sides;
      AddVertex(m, glm::vec3(std::cos(phi), std::sin(phi), z), n);
    }
    for (int j = 0; j < sides; ++j) {
      const uint32_t a = centre + 1 + j, b = a + 1;
      if (z > 0.5f) {
        AddTriangle(m, centre, a, b);
      } else {
        AddTriangle(m, centre, b, a);
      }
    }
  }
  return m;
}

MeshData UnitCube() {
  MeshData m;
  // each face: its normal axis, the sign, and two in-plane axes ordered so u × v = normal
  for (int axis = 0; axis < 3; ++axis) {
    for (const float sign : {-1.0f, 1.0f}) {
      glm::vec3 n(0.0f);
      n[axis] = sign;
      glm::vec3 u(0.0f), v(0.0f);
      u[(axis + 1) % 3] = 1.0f;
      v[(axis + 2) % 3] = sign;
      const uint32_t base = static_cast<uint32_t>(m.positions.size());
      for (const auto& [su, sv] :
           {std::pair{-1.0f, -1.0f}, {1.0f, -1.0f}, {1.0f, 1.0f}, {-1.0f, 1.0f}}) {
        AddVertex(m, n + su * u + sv * v, n);
      }
      AddTriangle(m, base, base + 1, base + 2);
      AddTriangle(m, base, base + 2, base + 3);
    }
  }
  return m;
}

}  // namespace choreo::render_gl
