// Renderer benchmarks (issue figures in docs/performance.md):
//   BM_TracerShowcase/threads   a full frame of the showcase at 1280x720 with shadows, 1 sample
//   BM_BareEmbreePrimary        a bare Embree primary-ray loop over the same scene, same rays,
//                               no shading or shadows, one thread: the baseline for rays/s
//   BM_TracerRays               the tracer on one thread, for the rays/s ratio against it
// The scene is the showcase's state after its 2 s run, built with the kernel.
#include <embree3/rtcore.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include <benchmark/benchmark.h>
#include <glm/geometric.hpp>

#include "choreo/core/plugin_registry.h"
#include "choreo/core/world.h"
#include "tracer.h"

namespace choreo {
namespace {

constexpr int kWidth = 1280, kHeight = 720;
std::map<std::string, double> g_rays_per_second;

sdk::DrawList& ShowcaseDrawList() {
  static sdk::DrawList draw = [] {
    core::WorldSettings s;
    s.dt = 0.001;
    auto world = core::World::Create(s).value();
    (void)world->Add("choreo.particles.spring_chain", "bridge",
                     {{"masses", int64_t{21}}, {"spacing", 0.1}, {"stiffness", 400.0}, {"damping", 0.5},
                      {"start", glm::dvec3(-1, 0, 1.5)}, {"pinned", std::vector<double>{0, 20}}},
                     {});
    (void)world->Add("choreo.particles.spring_chain", "rope",
                     {{"masses", int64_t{15}}, {"spacing", 0.08}, {"stiffness", 300.0}, {"damping", 0.3},
                      {"start", glm::dvec3(-0.5, 1, 0.8)}, {"direction", glm::dvec3(1, 0.2, 0.3)}},
                     {});
    sdk::Status ok = world->RunUntil(2.0);
    if (!ok.ok()) std::fprintf(stderr, "showcase failed: %s\n", ok.message().c_str());
    sdk::DrawList d;
    world->BuildDrawList(d);
    return d;
  }();
  return draw;
}

const sdk::Camera kCamera{{1.6, -3.4, 2.3}, {0.0, 0.5, 0.6}, {0, 0, 1}, 0.8};

// the CSV reporter needs the same counters on every row
void SetCounters(benchmark::State& state, double frame, double rays, double primary) {
  state.counters["frame_s"] = frame;
  state.counters["rays_per_s"] = rays;
  state.counters["primary_rays_per_s"] = primary;
}

void BM_TracerShowcase(benchmark::State& state) {
  render_embree::TracerSettings s;
  s.samples = 1;
  s.threads = static_cast<int>(state.range(0));
  render_embree::Tracer tracer(s);
  sdk::Image image;
  image.width = kWidth;
  image.height = kHeight;
  for (auto _ : state) {
    sdk::Status ok = tracer.Render(ShowcaseDrawList(), kCamera, image);
    if (!ok.ok()) state.SkipWithError(ok.message().c_str());
  }
  SetCounters(state, 0, 0, 0);
  state.counters["frame_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate |
                                                          benchmark::Counter::kInvert);
}

// the baseline: the same primitives as Embree native geometry, one primary ray per pixel centre
void BM_BareEmbreePrimary(benchmark::State& state) {
  RTCDevice device = rtcNewDevice("threads=1");
  RTCScene scene = rtcNewScene(device);
  std::vector<std::array<float, 4>> spheres, curve_vertices;
  std::vector<uint32_t> curve_index;
  for (const sdk::Primitive& p : ShowcaseDrawList().primitives) {
    if (p.type == sdk::PrimitiveType::kSphere) spheres.push_back({float(p.a.x), float(p.a.y), float(p.a.z), float(p.radius)});
    if (p.type == sdk::PrimitiveType::kCapsule) {
      curve_vertices.push_back({float(p.a.x), float(p.a.y), float(p.a.z), float(p.radius)});
      curve_vertices.push_back({float(p.b.x), float(p.b.y), float(p.b.z), float(p.radius)});
      curve_index.push_back(static_cast<uint32_t>(curve_vertices.size() - 2));
      spheres.push_back({float(p.a.x), float(p.a.y), float(p.a.z), float(p.radius)});
      spheres.push_back({float(p.b.x), float(p.b.y), float(p.b.z), float(p.radius)});
    }
  }
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 16, spheres.size()));
  std::copy(&spheres[0][0], &spheres[0][0] + 4 * spheres.size(), v);
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE);
  v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 16, curve_vertices.size()));
  std::copy(&curve_vertices[0][0], &curve_vertices[0][0] + 4 * curve_vertices.size(), v);
  auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, 4, curve_index.size()));
  std::copy(curve_index.begin(), curve_index.end(), idx);
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  // the ground: two triangles, as the tracer draws it
  g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  const float e = 10.0f;
  const float verts[12] = {-e, -e, 0, e, -e, 0, e, e, 0, -e, e, 0};
  v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, 4));
  std::copy(verts, verts + 12, v);
  auto* tri = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, 2));
  const uint32_t ids[6] = {0, 1, 2, 0, 2, 3};
  std::copy(ids, ids + 6, tri);
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(scene);

  const glm::dvec3 forward = glm::normalize(kCamera.target - kCamera.eye);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, kCamera.up));
  const glm::dvec3 up = glm::cross(right, forward);
  const double half_h = std::tan(0.5 * kCamera.vertical_fov), half_w = half_h * kWidth / kHeight;
  uint64_t hits = 0;
  for (auto _ : state) {
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        const glm::dvec3 d = glm::normalize(forward + (2.0 * (x + 0.5) / kWidth - 1.0) * half_w * right +
                                            (1.0 - 2.0 * (y + 0.5) / kHeight) * half_h * up);
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh{};
        rh.ray.org_x = float(kCamera.eye.x);
        rh.ray.org_y = float(kCamera.eye.y);
        rh.ray.org_z = float(kCamera.eye.z);
        rh.ray.dir_x = float(d.x);
        rh.ray.dir_y = float(d.y);
        rh.ray.dir_z = float(d.z);
        rh.ray.tfar = INFINITY;
        rh.ray.mask = 0xffffffffu;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene, &ctx, &rh);
        hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
      }
    }
  }
  benchmark::DoNotOptimize(hits);
  const double rays = double(state.iterations()) * kWidth * kHeight;
  SetCounters(state, 0, 0, 0);
  state.counters["rays_per_s"] = benchmark::Counter(rays, benchmark::Counter::kIsRate);
  rtcReleaseScene(scene);
  rtcReleaseDevice(device);
}

void BM_TracerRays(benchmark::State& state) {
  render_embree::TracerSettings s;
  s.samples = 1;
  s.threads = 1;
  s.shadows = state.range(0) != 0;
  render_embree::Tracer tracer(s);
  sdk::Image image;
  image.width = kWidth;
  image.height = kHeight;
  for (auto _ : state) (void)tracer.Render(ShowcaseDrawList(), kCamera, image);
  const double primary = double(state.iterations()) * tracer.last_ray_count();
  const double all = primary + double(state.iterations()) * tracer.last_shadow_ray_count();
  SetCounters(state, 0, 0, 0);
  state.counters["primary_rays_per_s"] = benchmark::Counter(primary, benchmark::Counter::kIsRate);
  state.counters["rays_per_s"] = benchmark::Counter(all, benchmark::Counter::kIsRate);
}

// keeps each benchmark's rate to print the ratios at the end
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration) continue;
      for (const char* key : {"rays_per_s", "primary_rays_per_s"}) {
        auto it = r.counters.find(key);
        if (it != r.counters.end() && it->second.value > 0) {
          g_rays_per_second[r.benchmark_name() + (std::string(key) == "rays_per_s" ? "" : ":primary")] = it->second.value;
        }
      }
      if (r.benchmark_name().rfind("BM_TracerShowcase", 0) == 0) {
        frame_seconds_[r.benchmark_name()] = r.GetAdjustedRealTime() / 1e3;  // ms → s
      }
    }
  }
  std::map<std::string, double> frame_seconds_;
};

}  // namespace
}  // namespace choreo

int main(int argc, char** argv) {
  using namespace choreo;
  benchmark::RegisterBenchmark("BM_TracerShowcase", BM_TracerShowcase)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("BM_BareEmbreePrimary", BM_BareEmbreePrimary)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_TracerRays", BM_TracerRays)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const double bare = g_rays_per_second["BM_BareEmbreePrimary"];
  std::printf("\nrays per second, one thread, same process (target: tracer >= 0.5 x bare Embree primary rays):\n");
  for (const char* name : {"BM_TracerRays/0", "BM_TracerRays/1"}) {
    const double all = g_rays_per_second[name], primary = g_rays_per_second[std::string(name) + ":primary"];
    std::printf("  %-16s all rays %.3g/s = %.2f x bare; primary rays %.3g/s = %.2f x bare (bare Embree: %.3g/s)%s\n",
                name, all, bare > 0 ? all / bare : 0.0, primary, bare > 0 ? primary / bare : 0.0, bare,
                std::string(name).back() == '1' ? "  [shadows on]" : "  [shadows off]");
  }
  for (const auto& [name, seconds] : reporter.frame_seconds_) {
    std::printf("  %s: %.3f s per 1280x720 frame with shadows (target <= 0.25 s on two cores)\n", name.c_str(), seconds);
  }
  benchmark::Shutdown();
  return 0;
}
