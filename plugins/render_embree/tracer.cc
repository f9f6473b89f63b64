// Offline ray tracer (see tracer.h).
#include "tracer.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>

#include <glm/geometric.hpp>

namespace choreo::render_embree {

namespace {

constexpr int kTile = 32;
constexpr int kCylinderSides = 32;

// what a hit looks like: base colour per primitive, and whether it is a plane (for the grid)
struct Material {
  glm::vec3 color;
  bool plane = false;
};

// one Embree scene per frame, built from the draw list
struct FrameScene {
  RTCScene scene = nullptr;
  std::vector<std::vector<Material>> materials;  // per geometry id, per primitive
  ~FrameScene() {
    if (scene) rtcReleaseScene(scene);
  }
};

glm::vec3 ToColor(const sdk::Color& c) { return {float(c.r), float(c.g), float(c.b)}; }

class Builder {
 public:
  Builder(RTCDevice device, FrameScene& out) : device_(device), out_(out) {
    out_.scene = rtcNewScene(device);
    rtcSetSceneBuildQuality(out_.scene, RTC_BUILD_QUALITY_MEDIUM);
  }

  void Sphere(const glm::dvec3& c, double r, const glm::vec3& col) {
    spheres_.push_back({float(c.x), float(c.y), float(c.z), float(r)});
    sphere_mat_.push_back({col});
  }
  void Capsule(const glm::dvec3& a, const glm::dvec3& b, double r, const glm::vec3& col) {
    if (glm::length(b - a) > 0.0) {
      curve_vertices_.push_back({float(a.x), float(a.y), float(a.z), float(r)});
      curve_vertices_.push_back({float(b.x), float(b.y), float(b.z), float(r)});
      curve_index_.push_back(static_cast<uint32_t>(curve_vertices_.size() - 2));
      curve_mat_.push_back({col});
    }
    // the round curve's ends are open: spheres close them
    Sphere(a, r, col);
    Sphere(b, r, col);
  }
  void Triangle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const Material& m) {
    const uint32_t base = static_cast<uint32_t>(tri_vertices_.size());
    for (const glm::dvec3& p : {a, b, c}) tri_vertices_.push_back({float(p.x), float(p.y), float(p.z)});
    tri_index_.push_back({base, base + 1, base + 2});
    tri_mat_.push_back(m);
  }
  void Quad(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& d,
            const Material& m) {
    Triangle(a, b, c, m);
    Triangle(a, c, d, m);
  }
  void Cylinder(const glm::dvec3& a, const glm::dvec3& b, double r, const glm::vec3& col) {
    const glm::dvec3 axis = b - a;
    if (!(glm::length(axis) > 0.0)) return;
    const glm::dvec3 u = glm::normalize(axis);
    const glm::dvec3 e1 = glm::normalize(glm::cross(u, std::fabs(u.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
    const glm::dvec3 e2 = glm::cross(u, e1);
    for (int k = 0; k < kCylinderSides; ++k) {
      const double t0 = 2 * M_PI * k / kCylinderSides, t1 = 2 * M_PI * (k + 1) / kCylinderSides;
      const glm::dvec3 r0 = r * (std::cos(t0) * e1 + std::sin(t0) * e2);
      const glm::dvec3 r1 = r * (std::cos(t1) * e1 + std::sin(t1) * e2);
      Quad(a + r0, a + r1, b + r1, b + r0, {col});
      Triangle(a, a + r1, a + r0, {col});
      Triangle(b, b + r0, b + r1, {col});
    }
  }
  void Box(const glm::dvec3& c, const glm::dvec3& h, const glm::dquat& rot, const glm::vec3& col) {
    auto corner = [&](int i) {
      return c + rot * glm::dvec3((i & 1) ? h.x : -h.x, (i & 2) ? h.y : -h.y, (i & 4) ? h.z : -h.z);
    };
    const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : faces) Quad(corner(f[0]), corner(f[1]), corner(f[2]), corner(f[3]), {col});
  }
  void Plane(const glm::dvec3& p, const glm::dvec3& n_in, double side, const glm::vec3& col) {
    const glm::dvec3 n = glm::normalize(n_in);
    const glm::dvec3 e1 = glm::normalize(glm::cross(n, std::fabs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
    const glm::dvec3 e2 = glm::cross(n, e1);
    const double h = 0.5 * side;
    Quad(p - h * e1 - h * e2, p + h * e1 - h * e2, p + h * e1 + h * e2, p - h * e1 + h * e2, {col, true});
  }

  void Finish() {
    if (!spheres_.empty()) {
      RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_SPHERE_POINT);
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                                            4 * sizeof(float), spheres_.size()));
      std::copy(&spheres_[0][0], &spheres_[0][0] + 4 * spheres_.size(), v);
      Attach(g, std::move(sphere_mat_));
    }
    if (!curve_index_.empty()) {
      RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE);
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                                            4 * sizeof(float), curve_vertices_.size()));
      std::copy(&curve_vertices_[0][0], &curve_vertices_[0][0] + 4 * curve_vertices_.size(), v);
      auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT,
                                                                 sizeof(uint32_t), curve_index_.size()));
      std::copy(curve_index_.begin(), curve_index_.end(), idx);
      Attach(g, std::move(curve_mat_));
    }
    if (!tri_index_.empty()) {
      RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            3 * sizeof(float), tri_vertices_.size()));
      std::copy(&tri_vertices_[0][0], &tri_vertices_[0][0] + 3 * tri_vertices_.size(), v);
      auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(uint32_t), tri_index_.size()));
      std::copy(&tri_index_[0][0], &tri_index_[0][0] + 3 * tri_index_.size(), idx);
      Attach(g, std::move(tri_mat_));
    }
    rtcCommitScene(out_.scene);
  }

 private:
  void Attach(RTCGeometry g, std::vector<Material> mats) {
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(out_.scene, g);
    rtcReleaseGeometry(g);
    if (out_.materials.size() <= id) out_.materials.resize(id + 1);
    out_.materials[id] = std::move(mats);
  }

  RTCDevice device_;
  FrameScene& out_;
  std::vector<std::array<float, 4>> spheres_, curve_vertices_;
  std::vector<Material> sphere_mat_, curve_mat_, tri_mat_;
  std::vector<uint32_t> curve_index_;
  std::vector<std::array<float, 3>> tri_vertices_;
  std::vector<std::array<uint32_t, 3>> tri_index_;
};

// a stateless hash: the jitter of a sample depends only on pixel and sample index
float Hash01(uint32_t x, uint32_t y, uint32_t s, uint32_t k) {
  uint64_t h = (uint64_t(x) * 0x9E3779B97F4A7C15ull) ^ (uint64_t(y) * 0xC2B2AE3D27D4EB4Full) ^
               (uint64_t(s) * 0x165667B19E3779F9ull) ^ (uint64_t(k) * 0x27D4EB2F165667C5ull);
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  return static_cast<float>((h >> 40) * (1.0 / 16777216.0));
}

float ToSrgb(float linear) {
  linear = std::clamp(linear, 0.0f, 1.0f);
  return linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

}  // namespace

sdk::FieldList<TracerSettings> TracerSettings::Fields() {
  using S = TracerSettings;
  return sdk::Fields<S>(
      sdk::Field("samples", &S::samples, {1, 1024},
                 "Samples per pixel (rounded to a square: 1, 4, 9, 16, ...)."),
      sdk::Field("shadows", &S::shadows, "Cast hard shadows from the sun."),
      sdk::Field("sun", &S::sun, "1", {-1, 1}, "Direction towards the sun (normalised)."),
      sdk::Field("sun_intensity", &S::sun_intensity, "1", {0.0, 100.0},
                 "Brightness of the sun relative to white."),
      sdk::Field("sky", &S::sky, "1", {0, 1},
                 "Sky colour, linear RGB: background and ambient light."),
      sdk::Field("grid", &S::grid, "Draw grid lines on planes."),
      sdk::Field("grid_spacing", &S::grid_spacing, "m", {1e-3, 1e6},
                 "Distance between grid lines."),
      sdk::Field("threads", &S::threads, {0, 256},
                 "Render threads; 0 uses every core (the image does not depend on it)."));
}

Tracer::Tracer(const TracerSettings& settings) : s_(settings) {
  if (!(glm::length(s_.sun) > 0.0)) {
    throw sdk::Error("parameter 'sun' = " + sdk::FormatValue(s_.sun) + " must be a non-zero direction");
  }
  s_.sun = glm::normalize(s_.sun);
  device_ = rtcNewDevice(nullptr);
  if (!device_) throw sdk::Error("Embree could not create a device (rtcNewDevice failed)");
}

Tracer::~Tracer() { rtcReleaseDevice(static_cast<RTCDevice>(device_)); }

sdk::Status Tracer::Render(const sdk::DrawList& draw, const sdk::Camera& camera, sdk::Image& out) {
  if (out.width < 1 || out.height < 1 || out.width > 16384 || out.height > 16384) {
    return sdk::Status::Error("image size " + std::to_string(out.width) + "x" + std::to_string(out.height) +
                              " is out of range [1, 16384] per side");
  }
  // the frame's scene
  FrameScene frame;
  Builder b(static_cast<RTCDevice>(device_), frame);
  for (const sdk::Primitive& p : draw.primitives) {
    const glm::vec3 col = ToColor(p.color);
    switch (p.type) {
      case sdk::PrimitiveType::kSphere: b.Sphere(p.a, p.radius, col); break;
      case sdk::PrimitiveType::kCapsule: b.Capsule(p.a, p.b, p.radius, col); break;
      case sdk::PrimitiveType::kLine: b.Capsule(p.a, p.b, 0.5 * p.radius, col); break;
      case sdk::PrimitiveType::kCylinder: b.Cylinder(p.a, p.b, p.radius, col); break;
      case sdk::PrimitiveType::kBox: b.Box(p.a, p.size, p.rotation, col); break;
      case sdk::PrimitiveType::kPlane: b.Plane(p.a, p.b, p.size.x, col); break;
      case sdk::PrimitiveType::kMesh:
        for (size_t k = 0; k + 2 < p.vertices.size(); k += 3) {
          b.Triangle(p.vertices[k], p.vertices[k + 1], p.vertices[k + 2], {col});
        }
        break;
      case sdk::PrimitiveType::kLabel: break;  // text is for the viewer's overlay
    }
  }
  b.Finish();

  // camera basis
  const glm::dvec3 forward = glm::normalize(camera.target - camera.eye);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, camera.up));
  const glm::dvec3 up = glm::cross(right, forward);
  const double half_h = std::tan(0.5 * camera.vertical_fov);
  const double half_w = half_h * out.width / out.height;
  const int grid_n = std::max(1, static_cast<int>(std::lround(std::sqrt(static_cast<double>(s_.samples)))));
  const glm::vec3 sky(s_.sky);
  const glm::vec3 sun(s_.sun);

  auto shade = [&](const glm::dvec3& dir_d, uint64_t& shadow_rays) -> glm::vec3 {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh{};
    rh.ray.org_x = float(camera.eye.x);
    rh.ray.org_y = float(camera.eye.y);
    rh.ray.org_z = float(camera.eye.z);
    rh.ray.dir_x = float(dir_d.x);
    rh.ray.dir_y = float(dir_d.y);
    rh.ray.dir_z = float(dir_d.z);
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = INFINITY;
    rh.ray.mask = 0xffffffffu;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(frame.scene, &ctx, &rh);
    const glm::vec3 dir(dir_d);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
      // sky: brighter towards the horizon, a hint of the sun
      const float up_amount = std::clamp(dir.z, 0.0f, 1.0f);
      const float glow = std::pow(std::max(0.0f, glm::dot(dir, sun)), 64.0f);
      return sky * (1.0f - 0.35f * up_amount) + glm::vec3(glow);
    }
    const Material& m = frame.materials[rh.hit.geomID][rh.hit.primID];
    glm::vec3 n = glm::normalize(glm::vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z));
    if (glm::dot(n, dir) > 0.0f) n = -n;
    const glm::vec3 pos = glm::vec3(camera.eye) + rh.ray.tfar * dir;
    glm::vec3 base = m.color;
    if (m.plane && s_.grid) {
      // grid lines every grid_spacing metres, about 2 % of a cell wide
      const float gx = float(pos.x / s_.grid_spacing), gy = float(pos.y / s_.grid_spacing);
      const float fx = std::fabs(gx - std::round(gx)), fy = std::fabs(gy - std::round(gy));
      if (std::min(fx, fy) < 0.02f) base *= 0.6f;
    }
    float light = 0.0f;
    const float ndl = glm::dot(n, sun);
    if (ndl > 0.0f) {
      float visible = 1.0f;
      if (s_.shadows) {
        RTCRay shadow{};
        const glm::vec3 o = pos + n * (1e-4f * (1.0f + rh.ray.tfar));
        shadow.org_x = o.x;
        shadow.org_y = o.y;
        shadow.org_z = o.z;
        shadow.dir_x = sun.x;
        shadow.dir_y = sun.y;
        shadow.dir_z = sun.z;
        shadow.tnear = 0.0f;
        shadow.tfar = INFINITY;
        shadow.mask = 0xffffffffu;
        RTCIntersectContext sctx;
        rtcInitIntersectContext(&sctx);
        rtcOccluded1(frame.scene, &sctx, &shadow);
        ++shadow_rays;
        if (shadow.tfar < 0.0f) visible = 0.0f;  // Embree marks an occluded ray with tfar = -inf
      }
      light = float(s_.sun_intensity) * ndl * visible;
    }
    const float ambient = 0.25f + 0.15f * n.z;
    return base * (light * glm::vec3(1.0f, 0.97f, 0.9f) + ambient * sky);
  };

  // tiles over all cores; every pixel depends only on its coordinates
  const int tiles_x = (out.width + kTile - 1) / kTile, tiles_y = (out.height + kTile - 1) / kTile;
  const int tiles = tiles_x * tiles_y;
  out.rgba.assign(static_cast<size_t>(out.width) * out.height * 4, 255);
  std::atomic<int> next{0};
  std::atomic<uint64_t> shadow_total{0};
  auto worker = [&] {
    uint64_t shadow_rays = 0;
    for (int t = next++; t < tiles; t = next++) {
      const int x0 = (t % tiles_x) * kTile, y0 = (t / tiles_x) * kTile;
      for (int y = y0; y < std::min(y0 + kTile, out.height); ++y) {
        for (int x = x0; x < std::min(x0 + kTile, out.width); ++x) {
          glm::vec3 sum(0.0f);
          for (int sy = 0; sy < grid_n; ++sy) {
            for (int sx = 0; sx < grid_n; ++sx) {
              // one jittered sample per stratum; a single sample looks through the pixel centre
              const int s = sy * grid_n + sx;
              const double jx = grid_n == 1 ? 0.5 : (sx + Hash01(x, y, s, 0)) / grid_n;
              const double jy = grid_n == 1 ? 0.5 : (sy + Hash01(x, y, s, 1)) / grid_n;
              const double u = (2.0 * (x + jx) / out.width - 1.0) * half_w;
              const double v = (1.0 - 2.0 * (y + jy) / out.height) * half_h;
              sum += shade(glm::normalize(forward + u * right + v * up), shadow_rays);
            }
          }
          sum /= float(grid_n * grid_n);
          uint8_t* px = &out.rgba[(static_cast<size_t>(y) * out.width + x) * 4];
          for (int c = 0; c < 3; ++c) px[c] = static_cast<uint8_t>(std::lround(255.0f * ToSrgb(sum[c])));
          px[3] = 255;
        }
      }
    }
    shadow_total += shadow_rays;
  };
  const int threads = s_.threads > 0 ? s_.threads : std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (int k = 1; k < std::min(threads, tiles); ++k) pool.emplace_back(worker);
  worker();
  for (std::thread& th : pool) th.join();
  last_rays_ = static_cast<uint64_t>(out.width) * out.height * grid_n * grid_n;
  last_shadow_rays_ = shadow_total;
  return sdk::Status::Ok();
}

}  // namespace choreo::render_embree
