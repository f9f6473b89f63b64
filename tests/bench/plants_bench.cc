// Motion input and plant detection on the shared CMU capture (1,247 frames at 120 Hz, 31 joints):
// reading the BVH into a Motion (ReadMotion: parse, build the character, quaternion joints;
// target ≤ 20 ms), detecting both feet's plants over it (target ≤ 1 ms), and generating the
// digest's 6 s forward walk. Run with --benchmark_repetitions=10 for medians with min and max.
//
// The capture is the one shipped in data/mocap.
#include <benchmark/benchmark.h>

#include <fstream>
#include <string>

#include "bench_support.h"
#include "choreo/sdk/motion.h"
#include "choreo/sdk/plants.h"
#include "choreo/sdk/walk_generator.h"

namespace choreo {
namespace {

// the capture shipped in data/mocap
std::string CmuPath() { return std::string(CHOREO_DATA_DIR) + "/mocap/cmu_131_02.bvh"; }

sdk::MotionReadOptions CmuOptions() {
  sdk::MotionReadOptions o;
  o.scale = 0.056444;  // the database's unit, in metres
  return o;
}

void BM_ReadCmuMotion(benchmark::State& state) {
  const std::string path = CmuPath();
  if (!std::ifstream(path).good()) {
    state.SkipWithError(("no capture at " + path).c_str());
    return;
  }
  for (auto _ : state) {
    sdk::Result<sdk::Motion> m = sdk::ReadMotion(path, CmuOptions());
    if (!m.ok()) {
      state.SkipWithError(m.status().message().c_str());
      return;
    }
    benchmark::DoNotOptimize(m.value().q.data());
  }
  state.counters["frames"] = 1247;
}

void BM_DetectPlantsCmu(benchmark::State& state) {
  const std::string path = CmuPath();
  if (!std::ifstream(path).good()) {
    state.SkipWithError(("no capture at " + path).c_str());
    return;
  }
  sdk::Result<sdk::Motion> m = sdk::ReadMotion(path, CmuOptions());
  if (!m.ok()) {
    state.SkipWithError(m.status().message().c_str());
    return;
  }
  // the feet are resolved once, as a caller detecting over many clips of one skeleton would
  sdk::Result<std::vector<sdk::PlantEffector>> feet = sdk::DefaultFeet(*m->model);
  size_t plants = 0;
  for (auto _ : state) {
    sdk::Result<sdk::Plants> p = sdk::DetectPlants(m.value(), feet.value());
    plants = p->effectors.at("LeftAnkle").size() + p->effectors.at("RightAnkle").size();
    benchmark::DoNotOptimize(plants);
  }
  // one counter name for every benchmark: the CSV reporter wants the same columns in each row
  state.counters["frames"] = static_cast<double>(m->frame_count());
  if (plants != 29) state.SkipWithError("the capture's plants changed (29 expected)");
}

void BM_GenerateForwardWalk(benchmark::State& state) {
  for (auto _ : state) {
    sdk::Result<sdk::Walk> w = sdk::GenerateWalk(sdk::WalkVariant::kForward);
    benchmark::DoNotOptimize(w.value().motion.q.data());
  }
  state.counters["frames"] = 180;
}

}  // namespace
}  // namespace choreo

BENCHMARK(choreo::BM_ReadCmuMotion)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0)
    ->ComputeStatistics("min", choreo::bench::MinOf)
    ->ComputeStatistics("max", choreo::bench::MaxOf);
BENCHMARK(choreo::BM_DetectPlantsCmu)
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(1.0)
    ->ComputeStatistics("min", choreo::bench::MinOf)
    ->ComputeStatistics("max", choreo::bench::MaxOf);
BENCHMARK(choreo::BM_GenerateForwardWalk)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0)
    ->ComputeStatistics("min", choreo::bench::MinOf)
    ->ComputeStatistics("max", choreo::bench::MaxOf);

BENCHMARK_MAIN();
