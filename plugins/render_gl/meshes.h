// Unit meshes the viewer instances for the draw list's analytic primitives: a sphere, a closed
// cylinder and a cube, each with outward normals and counter-clockwise outer faces.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace choreo::render_gl {

/// An indexed triangle mesh; vertex k has position `positions[k]` and unit normal `normals[k]`.
struct MeshData {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<uint32_t> indices;  ///< three per triangle
};

/// The unit sphere about the origin: `slices` around the z axis, `stacks` from pole to pole.
MeshData UnitSphere(int slices = 32, int stacks = 16);
/// The closed cylinder of radius 1 around the z axis from z = 0 to z = 1, with flat end caps.
MeshData UnitCylinder(int sides = 32);
/// The cube [-1, 1]³ with one flat normal per face.
MeshData UnitCube();

}  // namespace choreo::render_gl
