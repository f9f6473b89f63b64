// The geometry service: Embree-backed candidate selection against the brute-force reference,
// same scene, same queries, same process. Both return identical answers (geometry_test.cc).
#include <random>

#include <benchmark/benchmark.h>
#include <glm/geometric.hpp>

#include "embree_geometry.h"
#include "geometry_service.h"

namespace choreo::core {
namespace {

// vertical cylinders on a plane, like an obstacle field
template <class Service>
Service& Field(int count) {
  static std::map<int, std::unique_ptr<Service>> cache;
  auto& slot = cache[count];
  if (!slot) {
    slot = std::make_unique<Service>();
    std::mt19937_64 rng(3);
    const double side = std::sqrt(static_cast<double>(count)) * 4.0;
    std::uniform_real_distribution<double> pos(-side / 2, side / 2), radius(0.5, 1.5);
    sdk::Shape ground;
    ground.type = sdk::ShapeType::kPlane;
    (void)slot->Add(ground);
    for (int i = 0; i < count; ++i) {
      sdk::Shape c;
      c.type = sdk::ShapeType::kCylinder;
      c.position = {pos(rng), pos(rng), 1.0};
      c.half_height = 1.0;
      c.radius = radius(rng);
      (void)slot->Add(c);
    }
  }
  return *slot;
}

template <class Service>
void BM_ClosestQuery(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  Service& g = Field<Service>(count);
  std::mt19937_64 rng(5);
  const double side = std::sqrt(static_cast<double>(count)) * 4.0;
  std::uniform_real_distribution<double> pos(-side / 2, side / 2);
  for (auto _ : state) {
    auto c = g.Closest({pos(rng), pos(rng), 0.5}, 2.0);
    benchmark::DoNotOptimize(c);
  }
  state.SetItemsProcessed(state.iterations());
}

template <class Service>
void BM_RayQuery(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  Service& g = Field<Service>(count);
  std::mt19937_64 rng(6);
  const double side = std::sqrt(static_cast<double>(count)) * 4.0;
  std::uniform_real_distribution<double> pos(-side / 2, side / 2), unit(-1, 1);
  for (auto _ : state) {
    auto h = g.RayCast({pos(rng), pos(rng), 0.5}, {unit(rng), unit(rng), 0.0}, 20.0);
    benchmark::DoNotOptimize(h);
  }
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK_TEMPLATE(BM_ClosestQuery, EmbreeGeometry)->Arg(100)->Arg(10000)->Arg(100000);
BENCHMARK_TEMPLATE(BM_ClosestQuery, BruteForceGeometry)->Arg(100)->Arg(10000)->Arg(100000);
BENCHMARK_TEMPLATE(BM_RayQuery, EmbreeGeometry)->Arg(100)->Arg(10000)->Arg(100000);
BENCHMARK_TEMPLATE(BM_RayQuery, BruteForceGeometry)->Arg(100)->Arg(10000)->Arg(100000);

}  // namespace
}  // namespace choreo::core

BENCHMARK_MAIN();
