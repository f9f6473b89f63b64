// DrawList drawing with OpenGL 3.3 core (see gl_scene.h).
#include "gl_scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "gl_api.h"
#include "meshes.h"
#include "orbit_camera.h"

namespace choreo::render_gl {

namespace {

// ---- shaders ----

// lit geometry: unit meshes placed per instance, or world-space triangles
constexpr const char* kLitVertex = R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_color;
#ifdef INSTANCED
layout(location = 3) in mat4 a_model;
#endif
uniform mat4 u_view_proj;
out vec3 v_rel;
out vec3 v_normal;
out vec4 v_color;
void main() {
#ifdef INSTANCED
  vec4 world = a_model * vec4(a_pos, 1.0);
  // the cofactor matrix carries normals through any scale, even a flat one
  mat3 m = mat3(a_model);
  mat3 cof = mat3(cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1]));
  v_normal = cof * a_normal;
#else
  vec4 world = vec4(a_pos, 1.0);
  v_normal = a_normal;
#endif
  v_rel = world.xyz;
  v_color = a_color;
  gl_Position = u_view_proj * world;
}
)";

constexpr const char* kSrgb = R"(
vec3 ToSrgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
)";

constexpr const char* kLitFragment = R"(
in vec3 v_rel;
in vec3 v_normal;
in vec4 v_color;
uniform vec3 u_eye;
uniform vec3 u_sun;
uniform vec3 u_sky;
uniform int u_grid;
uniform vec3 u_grid_e1;
uniform vec3 u_grid_e2;
uniform vec2 u_grid_offset;
uniform float u_grid_spacing;
out vec4 o_color;
void main() {
  // two-sided: the normal faces the eye, so meshes of either winding light alike
  vec3 n = normalize(v_normal);
  if (dot(n, v_rel - u_eye) > 0.0) n = -n;
  vec3 base = v_color.rgb;
  if (u_grid != 0) {
    // lines about 2 % of a cell wide, faded out where cells shrink to a few pixels
    vec2 g = (vec2(dot(v_rel, u_grid_e1), dot(v_rel, u_grid_e2)) + u_grid_offset) / u_grid_spacing;
    vec2 f = abs(g - round(g));
    vec2 w = fwidth(g);
    vec2 on = 1.0 - smoothstep(vec2(0.02) - 0.5 * w, vec2(0.02) + 0.5 * w, f);
    float fade = clamp(2.0 - 4.0 * max(w.x, w.y), 0.0, 1.0);
    base *= mix(1.0, 0.6, max(on.x, on.y) * fade);
  }
  float ndl = max(dot(n, u_sun), 0.0);
  float ambient = 0.25 + 0.15 * n.z;
  vec3 lit = base * (ndl * vec3(1.0, 0.97, 0.9) + ambient * u_sky);
  o_color = vec4(ToSrgb(lit), v_color.a);
}
)";

constexpr const char* kLineVertex = R"(
layout(location = 0) in vec3 a_pos;
layout(location = 2) in vec4 a_color;
uniform mat4 u_view_proj;
out vec4 v_color;
void main() {
  v_color = a_color;
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
}
)";

constexpr const char* kLineFragment = R"(
in vec4 v_color;
out vec4 o_color;
void main() { o_color = vec4(ToSrgb(v_color.rgb), v_color.a); }
)";

// ---- GL helpers ----

sdk::Status CompileShader(GLenum type, const std::string& source, GLuint& out) {
  out = glCreateShader(type);
  const char* text = source.c_str();
  glShaderSource(out, 1, &text, nullptr);
  glCompileShader(out);
  GLint ok = 0;
  glGetShaderiv(out, GL_COMPILE_STATUS, &ok);
  if (ok) return sdk::Status::Ok();
  char log[2048] = "";
  glGetShaderInfoLog(out, sizeof(log), nullptr, log);
  glDeleteShader(out);
  out = 0;
  return sdk::Status::Error(std::string("render_gl: a shader does not compile: ") + log);
}

sdk::Result<GLuint> LinkProgram(const std::string& defines, const char* vertex,
                                const char* fragment) {
  const std::string head = "#version 330 core\n" + defines;
  GLuint vs = 0, fs = 0;
  sdk::Status ok = CompileShader(GL_VERTEX_SHADER, head + vertex, vs);
  if (!ok.ok()) return ok;
  ok = CompileShader(GL_FRAGMENT_SHADER, head + kSrgb + fragment, fs);
  if (!ok.ok()) {
    glDeleteShader(vs);
    return ok;
  }
  GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint linked = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &linked);
  if (!linked) {
    char log[2048] = "";
    glGetProgramInfoLog(program, sizeof(log), nullptr, log);
    glDeleteProgram(program);
    return sdk::Status::Error(std::string("render_gl: a shader program does not link: ") + log);
  }
  return program;
}

// per-instance data: colour, then the model matrix by columns
struct Instance {
  std::array<float, 4> color;
  std::array<float, 16> model;
};

// per-vertex data of world-space triangles and lines
struct Vertex {
  std::array<float, 3> pos;
  std::array<float, 3> normal;
  std::array<float, 4> color;
};

// a unit mesh with its instance buffer
struct InstancedMesh {
  GLuint vao = 0, vbo = 0, ebo = 0, instances = 0;
  GLsizei index_count = 0;

  void Upload(const MeshData& m) {
    glGenVertexArrays(1, &vao);
    glGenBuffers(1, &vbo);
    glGenBuffers(1, &ebo);
    glGenBuffers(1, &instances);
    glBindVertexArray(vao);
    // positions then normals, one block each
    const size_t n = m.positions.size();
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(2 * n * sizeof(glm::vec3)), nullptr,
                 GL_STATIC_DRAW);
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(n * sizeof(glm::vec3)),
                    m.positions.data());
    glBufferSubData(GL_ARRAY_BUFFER, static_cast<GLintptr>(n * sizeof(glm::vec3)),
                    static_cast<GLsizeiptr>(n * sizeof(glm::vec3)), m.normals.data());
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0,
                          reinterpret_cast<const void*>(n * sizeof(glm::vec3)));
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(m.indices.size() * sizeof(uint32_t)), m.indices.data(),
                 GL_STATIC_DRAW);
    index_count = static_cast<GLsizei>(m.indices.size());
    // colour and the four model columns advance once per instance
    glBindBuffer(GL_ARRAY_BUFFER, instances);
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, sizeof(Instance),
                          reinterpret_cast<const void*>(offsetof(Instance, color)));
    glVertexAttribDivisor(2, 1);
    for (int c = 0; c < 4; ++c) {
      glEnableVertexAttribArray(3 + c);
      glVertexAttribPointer(
          3 + c, 4, GL_FLOAT, GL_FALSE, sizeof(Instance),
          reinterpret_cast<const void*>(offsetof(Instance, model) + 4 * c * sizeof(float)));
      glVertexAttribDivisor(3 + c, 1);
    }
    glBindVertexArray(0);
  }

  void Draw(const std::vector<Instance>& list) const {
    if (list.empty()) return;
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, instances);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(list.size() * sizeof(Instance)),
                 list.data(), GL_STREAM_DRAW);
    glDrawElementsInstanced(GL_TRIANGLES, index_count, GL_UNSIGNED_INT, nullptr,
                            static_cast<GLsizei>(list.size()));
  }

  void Free() {
    glDeleteBuffers(1, &vbo);
    glDeleteBuffers(1, &ebo);
    glDeleteBuffers(1, &instances);
    glDeleteVertexArrays(1, &vao);
  }
};

// a streamed buffer of Vertex records
struct VertexStream {
  GLuint vao = 0, vbo = 0;

  void Create() {
    glGenVertexArrays(1, &vao);
    glGenBuffers(1, &vbo);
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<const void*>(offsetof(Vertex, pos)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<const void*>(offsetof(Vertex, normal)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<const void*>(offsetof(Vertex, color)));
    glBindVertexArray(0);
  }

  void Upload(const std::vector<Vertex>& v) const {
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(Vertex)), v.data(),
                 GL_STREAM_DRAW);
  }

  void Free() {
    glDeleteBuffers(1, &vbo);
    glDeleteVertexArrays(1, &vao);
  }
};

std::array<float, 3> ToFloat3(const glm::dvec3& v) { return {float(v.x), float(v.y), float(v.z)}; }

std::array<float, 4> ToFloat4(const sdk::Color& c) {
  return {float(c.r), float(c.g), float(c.b), float(c.a)};
}

std::array<float, 16> ToFloat16(const glm::dmat4& m) {
  std::array<float, 16> out;
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) out[4 * c + r] = float(m[c][r]);
  }
  return out;
}

bool Finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

glm::dvec3 AnyPerpendicular(const glm::dvec3& n) {
  const glm::dvec3 other = std::fabs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  return glm::normalize(glm::cross(n, other));
}

// a plane's grid: its tangent axes and where the lattice sits, both relative to the origin
struct PlaneBatch {
  GLint first = 0;
  glm::dvec3 e1{1, 0, 0}, e2{0, 1, 0};
  glm::dvec2 offset{0.0};
  bool translucent = false;
};

// levels of detail of the round meshes: finest first, chosen by the size on screen
constexpr int kLevels = 3;
constexpr double kLevelPixels[kLevels - 1] = {24.0, 6.0};  // radius in px that keeps a level
constexpr int kSphereSlices[kLevels] = {32, 16, 8};
constexpr int kSphereStacks[kLevels] = {16, 10, 6};
constexpr int kCylinderSides[kLevels] = {32, 16, 8};

// what one frame sends, sorted into opaque and translucent work
struct FrameBatches {
  // [level][0] opaque, [level][1] translucent
  std::vector<Instance> spheres[kLevels][2], cylinders[kLevels][2];
  std::vector<Instance> boxes[2];
  std::vector<Vertex> triangles;  // meshes, then planes
  GLint mesh_count[2] = {0, 0};   // vertices: opaque, translucent
  std::vector<PlaneBatch> planes;
  std::map<float, std::vector<Vertex>> lines;  // by width in pixels
  double farthest = 0.0;                       // from the eye, m
};

}  // namespace

// ---- GL objects of one context ----

struct GlScene::Gpu {
  GLuint lit_instanced = 0, lit_triangles = 0, lines = 0;
  InstancedMesh sphere[kLevels], cylinder[kLevels], cube;
  VertexStream triangles, line_stream;
  float max_line_width = 1.0f;

  ~Gpu() {
    for (int k = 0; k < kLevels; ++k) {
      sphere[k].Free();
      cylinder[k].Free();
    }
    cube.Free();
    triangles.Free();
    line_stream.Free();
    glDeleteProgram(lit_instanced);
    glDeleteProgram(lit_triangles);
    glDeleteProgram(lines);
  }
};

GlScene::GlScene(const SceneStyle& style) : style_(style) {}

GlScene::~GlScene() = default;

sdk::Result<std::unique_ptr<GlScene>> GlScene::Create(const SceneStyle& style) {
  std::unique_ptr<GlScene> scene(new GlScene(style));
  auto gpu = std::make_unique<Gpu>();
  // programs first: a driver that cannot run them says so here
  auto instanced = LinkProgram("#define INSTANCED 1\n", kLitVertex, kLitFragment);
  if (!instanced.ok()) return instanced.status();
  gpu->lit_instanced = instanced.value();
  auto triangles = LinkProgram("", kLitVertex, kLitFragment);
  if (!triangles.ok()) return triangles.status();
  gpu->lit_triangles = triangles.value();
  auto lines = LinkProgram("", kLineVertex, kLineFragment);
  if (!lines.ok()) return lines.status();
  gpu->lines = lines.value();
  // unit meshes and streams
  for (int k = 0; k < kLevels; ++k) {
    gpu->sphere[k].Upload(UnitSphere(kSphereSlices[k], kSphereStacks[k]));
    gpu->cylinder[k].Upload(UnitCylinder(kCylinderSides[k]));
  }
  gpu->cube.Upload(UnitCube());
  gpu->triangles.Create();
  gpu->line_stream.Create();
  GLfloat range[2] = {1.0f, 1.0f};
  glGetFloatv(GL_ALIASED_LINE_WIDTH_RANGE, range);
  gpu->max_line_width = std::max(1.0f, range[1]);
  if (GLenum err = glGetError(); err != GL_NO_ERROR) {
    return sdk::Status::Error("render_gl: OpenGL error " + std::to_string(err) +
                              " while creating the scene's buffers");
  }
  scene->gpu_ = std::move(gpu);
  return scene;
}

void GlScene::Draw(const sdk::DrawList& draw, const sdk::Camera& camera, int width, int height) {
  counts_ = DrawCounts{};
  // float precision is spent around the target, not around the world origin
  const glm::dvec3 origin = camera.target;
  const glm::dvec3 eye = camera.eye;
  FrameBatches batch;
  // pixels per metre at unit depth, for the level of detail
  const glm::dvec3 forward = glm::normalize(camera.target - eye);
  const double focal = 0.5 * std::max(1, height) / std::tan(0.5 * camera.vertical_fov);
  auto level = [&](const glm::dvec3& nearest, double r) {
    const double depth = glm::dot(nearest - eye, forward);
    if (!(depth > r)) return 0;
    const double pixels = r * focal / depth;
    int k = 0;
    while (k < kLevels - 1 && pixels < kLevelPixels[k]) ++k;
    return k;
  };
  static_assert(kLevels == sizeof(DrawCounts::detail) / sizeof(int));
  auto reach = [&](const glm::dvec3& p, double extent) {
    batch.farthest = std::max(batch.farthest, glm::length(p - eye) + extent);
  };
  auto push = [&](std::vector<Instance>* lists, const sdk::Color& color, const glm::dmat4& model) {
    lists[color.a < 1.0 ? 1 : 0].push_back({ToFloat4(color), ToFloat16(model)});
  };
  auto sphere = [&](const glm::dvec3& c, double r, const sdk::Color& color) {
    glm::dmat4 m(r);
    m[3] = glm::dvec4(c - origin, 1.0);
    const int k = level(c, r);
    push(batch.spheres[k], color, m);
    ++counts_.detail[k];
    reach(c, r);
    ++counts_.spheres;
  };
  auto cylinder = [&](const glm::dvec3& a, const glm::dvec3& b, double r, const sdk::Color& color) {
    const glm::dvec3 axis = b - a;
    const double length = glm::length(axis);
    if (!(length > 0.0)) return;
    const glm::dvec3 z = axis / length;
    const glm::dvec3 x = AnyPerpendicular(z);
    const glm::dvec3 y = glm::cross(z, x);
    glm::dmat4 m(1.0);
    m[0] = glm::dvec4(r * x, 0.0);
    m[1] = glm::dvec4(r * y, 0.0);
    m[2] = glm::dvec4(axis, 0.0);
    m[3] = glm::dvec4(a - origin, 1.0);
    // the nearer end decides how round it must look
    const bool a_nearer = glm::dot(a - eye, forward) < glm::dot(b - eye, forward);
    const int k = level(a_nearer ? a : b, r);
    push(batch.cylinders[k], color, m);
    ++counts_.detail[k];
    reach(a, r);
    reach(b, r);
    ++counts_.cylinders;
  };

  // ---- sort the primitives into batches ----
  std::vector<Vertex> translucent_mesh;
  for (const sdk::Primitive& p : draw.primitives) {
    const bool translucent = p.color.a < 1.0;
    switch (p.type) {
      case sdk::PrimitiveType::kSphere:
        if (!Finite(p.a) || !(p.radius > 0.0) || !std::isfinite(p.radius)) {
          ++counts_.skipped;
          break;
        }
        sphere(p.a, p.radius, p.color);
        break;
      case sdk::PrimitiveType::kCapsule:
      case sdk::PrimitiveType::kCylinder:
        if (!Finite(p.a) || !Finite(p.b) || !(p.radius > 0.0) || !std::isfinite(p.radius)) {
          ++counts_.skipped;
          break;
        }
        cylinder(p.a, p.b, p.radius, p.color);
        if (p.type == sdk::PrimitiveType::kCapsule) {
          sphere(p.a, p.radius, p.color);
          sphere(p.b, p.radius, p.color);
        }
        break;
      case sdk::PrimitiveType::kBox: {
        if (!Finite(p.a) || !Finite(p.size)) {
          ++counts_.skipped;
          break;
        }
        const glm::dquat q =
            glm::length(p.rotation) > 0.0 ? glm::normalize(p.rotation) : glm::dquat(1, 0, 0, 0);
        glm::dmat4 m = glm::mat4_cast(q) * glm::scale(glm::dmat4(1.0), p.size);
        m[3] = glm::dvec4(p.a - origin, 1.0);
        push(batch.boxes, p.color, m);
        reach(p.a, glm::length(p.size));
        ++counts_.boxes;
        break;
      }
      case sdk::PrimitiveType::kLine: {
        if (!Finite(p.a) || !Finite(p.b)) {
          ++counts_.skipped;
          break;
        }
        const float w =
            std::clamp(float(p.radius > 0.0 ? p.radius : 1.0), 1.0f, gpu_->max_line_width);
        auto& list = batch.lines[w];
        list.push_back({ToFloat3(p.a - origin), {0, 0, 1}, ToFloat4(p.color)});
        list.push_back({ToFloat3(p.b - origin), {0, 0, 1}, ToFloat4(p.color)});
        reach(p.a, 0.0);
        reach(p.b, 0.0);
        ++counts_.lines;
        break;
      }
      case sdk::PrimitiveType::kMesh: {
        std::vector<Vertex>& out = translucent ? translucent_mesh : batch.triangles;
        for (size_t k = 0; k + 2 < p.vertices.size(); k += 3) {
          const glm::dvec3 &a = p.vertices[k], &b = p.vertices[k + 1], &c = p.vertices[k + 2];
          if (!Finite(a) || !Finite(b) || !Finite(c)) {
            ++counts_.skipped;
            continue;
          }
          // flat shading: the face normal (a degenerate face keeps an arbitrary one)
          glm::dvec3 n = glm::cross(b - a, c - a);
          n = glm::length(n) > 0.0 ? glm::normalize(n) : glm::dvec3(0, 0, 1);
          for (const glm::dvec3* v : {&a, &b, &c}) {
            out.push_back({ToFloat3(*v - origin), ToFloat3(n), ToFloat4(p.color)});
            reach(*v, 0.0);
          }
          ++counts_.triangles;
        }
        break;
      }
      case sdk::PrimitiveType::kPlane:
      case sdk::PrimitiveType::kLabel:
        break;  // planes go last in the triangle stream; labels belong to the overlay
    }
  }
  batch.mesh_count[0] = static_cast<GLint>(batch.triangles.size());
  batch.triangles.insert(batch.triangles.end(), translucent_mesh.begin(), translucent_mesh.end());
  batch.mesh_count[1] = static_cast<GLint>(translucent_mesh.size());
  for (const sdk::Primitive& p : draw.primitives) {
    if (p.type != sdk::PrimitiveType::kPlane) continue;
    if (!Finite(p.a) || !Finite(p.b) || !(glm::length(p.b) > 0.0) || !(p.size.x > 0.0) ||
        !std::isfinite(p.size.x)) {
      ++counts_.skipped;
      continue;
    }
    const glm::dvec3 n = glm::normalize(p.b);
    PlaneBatch plane;
    plane.first = static_cast<GLint>(batch.triangles.size());
    plane.e1 = AnyPerpendicular(n);
    plane.e2 = glm::cross(n, plane.e1);
    // the lattice passes through the plane's point: reduce its phase in double precision
    const double s = style_.grid_spacing;
    plane.offset = glm::dvec2(std::fmod(glm::dot(origin - p.a, plane.e1), s),
                              std::fmod(glm::dot(origin - p.a, plane.e2), s));
    plane.translucent = p.color.a < 1.0;
    const double h = 0.5 * p.size.x;
    const glm::dvec3 corners[4] = {
        p.a - h * plane.e1 - h * plane.e2, p.a + h * plane.e1 - h * plane.e2,
        p.a + h * plane.e1 + h * plane.e2, p.a - h * plane.e1 + h * plane.e2};
    for (int k : {0, 1, 2, 0, 2, 3}) {
      batch.triangles.push_back({ToFloat3(corners[k] - origin), ToFloat3(n), ToFloat4(p.color)});
      reach(corners[k], 0.0);
    }
    batch.planes.push_back(plane);
    counts_.triangles += 2;
    ++counts_.planes;
  }

  // ---- the projection: depth range fitted to what is drawn ----
  const double to_target = std::max(1e-6, glm::length(camera.target - eye));
  const double z_far = std::max(10.0 * to_target, 1.05 * batch.farthest + 1e-3);
  const double z_near = std::max(z_far * 1e-6, 0.01 * to_target);
  const double aspect = static_cast<double>(std::max(1, width)) / std::max(1, height);
  const glm::mat4 view_proj(ProjectionMatrix(camera, aspect, z_near, z_far) *
                            ViewMatrix(camera, origin));
  const glm::vec3 eye_rel(eye - origin);
  const glm::dvec3 sun =
      glm::length(style_.sun) > 0.0 ? glm::normalize(style_.sun) : glm::dvec3(0, 0, 1);

  // ---- clear ----
  glViewport(0, 0, width, height);
  glClearColor(float(LinearToSrgb(style_.background.r)), float(LinearToSrgb(style_.background.g)),
               float(LinearToSrgb(style_.background.b)), 1.0f);
  glClearDepth(1.0);
  glDepthMask(GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_BLEND);

  auto set_lit_uniforms = [&](GLuint program) {
    glUseProgram(program);
    glUniformMatrix4fv(glGetUniformLocation(program, "u_view_proj"), 1, GL_FALSE,
                       glm::value_ptr(view_proj));
    glUniform3fv(glGetUniformLocation(program, "u_eye"), 1, glm::value_ptr(eye_rel));
    glUniform3f(glGetUniformLocation(program, "u_sun"), float(sun.x), float(sun.y), float(sun.z));
    glUniform3f(glGetUniformLocation(program, "u_sky"), float(style_.background.r),
                float(style_.background.g), float(style_.background.b));
    glUniform1i(glGetUniformLocation(program, "u_grid"), 0);
  };
  if (!batch.triangles.empty()) gpu_->triangles.Upload(batch.triangles);

  // ---- opaque, then lines, then translucent with blending and no depth writes ----
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
      glDepthMask(GL_FALSE);
    }
    set_lit_uniforms(gpu_->lit_instanced);
    for (int k = 0; k < kLevels; ++k) {
      gpu_->sphere[k].Draw(batch.spheres[k][pass]);
      gpu_->cylinder[k].Draw(batch.cylinders[k][pass]);
    }
    gpu_->cube.Draw(batch.boxes[pass]);
    const GLuint tri = gpu_->lit_triangles;
    set_lit_uniforms(tri);
    glBindVertexArray(gpu_->triangles.vao);
    const GLint first = pass == 0 ? 0 : batch.mesh_count[0];
    if (batch.mesh_count[pass] > 0) glDrawArrays(GL_TRIANGLES, first, batch.mesh_count[pass]);
    glUniform1i(glGetUniformLocation(tri, "u_grid"), style_.grid ? 1 : 0);
    glUniform1f(glGetUniformLocation(tri, "u_grid_spacing"), float(style_.grid_spacing));
    for (const PlaneBatch& plane : batch.planes) {
      if (plane.translucent != (pass == 1)) continue;
      glUniform3f(glGetUniformLocation(tri, "u_grid_e1"), float(plane.e1.x), float(plane.e1.y),
                  float(plane.e1.z));
      glUniform3f(glGetUniformLocation(tri, "u_grid_e2"), float(plane.e2.x), float(plane.e2.y),
                  float(plane.e2.z));
      glUniform2f(glGetUniformLocation(tri, "u_grid_offset"), float(plane.offset.x),
                  float(plane.offset.y));
      glDrawArrays(GL_TRIANGLES, plane.first, 6);
    }
    if (pass == 0 && !batch.lines.empty()) {
      glUseProgram(gpu_->lines);
      glUniformMatrix4fv(glGetUniformLocation(gpu_->lines, "u_view_proj"), 1, GL_FALSE,
                         glm::value_ptr(view_proj));
      for (const auto& [w, list] : batch.lines) {
        glLineWidth(w);
        gpu_->line_stream.Upload(list);
        glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(list.size()));
      }
      glLineWidth(1.0f);
    }
  }
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glBindVertexArray(0);
  glUseProgram(0);
}

double LinearToSrgb(double linear) {
  linear = std::clamp(linear, 0.0, 1.0);
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

}  // namespace choreo::render_gl
