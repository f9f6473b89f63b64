// Spring-mesh snakes at scale (figures in docs/performance.md):
//   BM_ManySnakes/threads    1,000 snakes in one world, one World::Step, on 1 and 2 threads; the
//                            state hashes of the two runs must be equal (checked before timing)
//   BM_PegField/pegs         one undulating snake in a peg field of 100 or 100,000 cylinders
#include <cstdio>
#include <map>

#include <benchmark/benchmark.h>

#include "choreo/core/world.h"

namespace choreo {
namespace {

std::unique_ptr<core::World> ManySnakes(int threads) {
  core::WorldSettings s;
  s.dt = 0.009;
  s.gravity = {0, 0, -0.3};
  s.threads = threads;
  auto world = core::World::Create(s).value();
  for (int k = 0; k < 1000; ++k) {
    const std::string name = "snake" + std::to_string(k);
    (void)world->Add("choreo.spring_mesh.snake", name,
                     {{"origin", glm::dvec3(20.0 * (k % 40), 4.0 * (k / 40), 0.0)}}, {});
    (void)world->Add("choreo.spring_mesh.muscle_wave", "wave" + std::to_string(k),
                     {{"target", sdk::ObjectRef{sdk::ObjectRef::kUnresolved, 0, name}}}, {});
  }
  sdk::Status ok = world->Prepare();
  if (!ok.ok()) std::fprintf(stderr, "%s\n", ok.message().c_str());
  return world;
}

std::map<int, double> g_step_seconds;

void BM_ManySnakes(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  // the same 50 steps on 1 and on `threads` threads must end bit-identical
  auto a = ManySnakes(1), b = ManySnakes(threads);
  (void)a->Step(50);
  (void)b->Step(50);
  if (a->StateHash() != b->StateHash()) {
    state.SkipWithError("1 and N threads differ");
    return;
  }
  for (auto _ : state) {
    sdk::Status ok = b->Step(1);
    if (!ok.ok()) state.SkipWithError(ok.message().c_str());
  }
  state.counters["shapes"] = 0;  // every row carries the same counters (CSV)
}

void BM_PegField(benchmark::State& state) {
  const int pegs = static_cast<int>(state.range(0));
  core::WorldSettings s;
  s.dt = 0.009;
  s.gravity = {0, 0, -0.3};
  auto world = core::World::Create(s).value();
  (void)world->Add("choreo.spring_mesh.snake", "snake", {}, {});
  // a grid of pegs with the same spacing (8 BW) whatever the count: the snake meets the same
  // local density; only the number of shapes in the service changes
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(pegs))));
  (void)world->Add("choreo.obstacles.field", "field",
                   {{"layout", std::string("grid")}, {"pitch", 8.0}, {"radius_min", 0.5},
                    {"region_min", glm::dvec2(-4.0 * side, -4.0 * side)},
                    {"region_max", glm::dvec2(4.0 * side, 4.0 * side)},
                    {"clear_of", sdk::ObjectRef{sdk::ObjectRef::kUnresolved, 0, "snake"}}, {"clearance", 0.3}},
                   {});
  (void)world->Add("choreo.spring_mesh.muscle_wave", "wave",
                   {{"target", sdk::ObjectRef{sdk::ObjectRef::kUnresolved, 0, "snake"}}}, {});
  sdk::Status ok = world->Prepare();
  if (!ok.ok()) {
    state.SkipWithError(ok.message().c_str());
    return;
  }
  (void)world->Step(10);  // the BVH is built by the first query
  for (auto _ : state) {
    ok = world->Step(1);
    if (!ok.ok()) state.SkipWithError(ok.message().c_str());
  }
  state.counters["shapes"] = pegs;
}

}  // namespace
}  // namespace choreo

BENCHMARK(choreo::BM_ManySnakes)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(choreo::BM_PegField)->Arg(100)->Arg(100000)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK_MAIN();
