// Articulated characters. BM_KernelChain/<integrator> steps a 20-link hinge chain (no contact)
// through the kernel with choreo.articulated.character; BM_MujocoChain/<integrator> runs mj_step
// on the same MJCF file in the same process (RK4 against MuJoCo's RK4, semi-implicit Euler against
// MuJoCo's Euler, which is semi-implicit too). BM_HumanStanding steps the built-in 46-velocity
// human on the ground under PD control at 1 kHz and reports the real-time factor on one core.
// The reporter prints the throughput ratios (target: the kernel chain ≥ 2× MuJoCo's steps/s; the
// human ≥ 100× real time).
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>

#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include "bench_support.h"
#include "choreo/core/plugin_registry.h"
#include "choreo/core/world.h"

namespace choreo {
namespace {

constexpr int kLinks = 20;
constexpr double kDt = 1e-3;
constexpr double kChainTarget = 2.0;
constexpr double kHumanTarget = 100.0;
constexpr int64_t kRestartEvery = 20000;  // steps (20 s) between restarts from the initial state

const char* IntegratorId(int which) {
  return which == 0 ? "choreo.integrators.rk4" : "choreo.integrators.semi_implicit_euler";
}

// the chain as MJCF: uniform rods hinged about y, contacts off (no geoms that collide)
std::string ChainFile() {
  static std::string path;
  if (!path.empty()) return path;
  std::string xml = "<mujoco model=\"chain20\"><compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
                    "<option><flag contact=\"disable\"/></option><worldbody>\n";
  const double l = 0.25, m = 1.0, r = 0.02;
  const double it = m * l * l / 12 + m * r * r / 4, il = m * r * r / 2;
  for (int i = 0; i < kLinks; ++i) {
    char body[512];
    std::snprintf(body, sizeof body,
                  "<body name=\"l%d\" pos=\"0 0 %g\"><inertial pos=\"0 0 %g\" mass=\"%g\" "
                  "diaginertia=\"%.17g %.17g %.17g\"/><joint name=\"j%d\" type=\"hinge\" axis=\"0 1 0\"/>\n",
                  i, i == 0 ? 3.0 : -l, -l / 2, m, it, it, il, i);
    xml += body;
  }
  for (int i = 0; i < kLinks; ++i) xml += "</body>";
  xml += "\n</worldbody></mujoco>\n";
  path = "/tmp/choreo_bench_chain20_" + std::to_string(getpid()) + ".xml";
  std::ofstream(path) << xml;
  return path;
}

void BM_KernelChain(benchmark::State& state) {
  core::WorldSettings settings;
  settings.dt = kDt;
  settings.ground = false;
  settings.integrator = IntegratorId(static_cast<int>(state.range(0)));
  auto world = core::World::Create(settings, &core::PluginRegistry::Global());
  if (!world.ok()) return state.SkipWithError(world.status().message().c_str());
  std::vector<double> q0(kLinks, 0.0);
  q0[0] = 1.0;
  auto added = world.value()->Add("choreo.articulated.character", "chain",
                                  {{"model", ChainFile()}, {"q0", q0}, {"ground_contact", false}}, {});
  if (!added.ok()) return state.SkipWithError(added.status().message().c_str());
  if (auto ok = world.value()->Prepare(); !ok.ok()) return state.SkipWithError(ok.message().c_str());
  const std::string start = world.value()->Snapshot();
  int64_t n = 0;
  for (auto _ : state) {
    if (auto ok = world.value()->Step(1); !ok.ok()) return state.SkipWithError(ok.message().c_str());
    if (++n % kRestartEvery == 0) {
      // an undamped chain under a first-order integrator gains energy; start over before it
      // blows up (MuJoCo's data is reset the same way below)
      state.PauseTiming();
      if (auto ok = world.value()->Restore(start); !ok.ok()) return state.SkipWithError(ok.message().c_str());
      state.ResumeTiming();
    }
  }
  state.counters["com_z"] = 0.0;  // the CSV reporter needs one set of columns in every row
  state.SetItemsProcessed(state.iterations());
}

void BM_MujocoChain(benchmark::State& state) {
  char error[1000] = "";
  mjModel* m = mj_loadXML(ChainFile().c_str(), nullptr, error, sizeof error);
  if (!m) return state.SkipWithError(error);
  m->opt.timestep = kDt;
  m->opt.integrator = state.range(0) == 0 ? mjINT_RK4 : mjINT_EULER;
  mjData* d = mj_makeData(m);
  d->qpos[0] = 1.0;
  int64_t n = 0;
  for (auto _ : state) {
    mj_step(m, d);
    if (++n % kRestartEvery == 0) {
      state.PauseTiming();
      mj_resetData(m, d);
      d->qpos[0] = 1.0;
      state.ResumeTiming();
    }
  }
  if (!std::isfinite(d->qpos[0])) state.SkipWithError("MuJoCo blew up");
  state.counters["com_z"] = 0.0;
  state.SetItemsProcessed(state.iterations());
  mj_deleteData(d);
  mj_deleteModel(m);
}

void BM_HumanStanding(benchmark::State& state) {
  core::WorldSettings settings;
  settings.dt = kDt;
  settings.integrator = "choreo.integrators.semi_implicit_euler";
  auto world = core::World::Create(settings, &core::PluginRegistry::Global());
  if (!world.ok()) return state.SkipWithError(world.status().message().c_str());
  auto human = world.value()->Add("choreo.articulated.character", "human", {{"model", std::string("human")}}, {});
  if (!human.ok()) return state.SkipWithError(human.status().message().c_str());
  auto pd = world.value()->Add("choreo.articulated.pd", "pd",
                               {{"target", sdk::ObjectRef{sdk::ObjectRef::kUnresolved, 0, "human"}},
                                {"kp", 2000.0},
                                {"kd", 40.0}},
                               {});
  if (!pd.ok()) return state.SkipWithError(pd.status().message().c_str());
  if (auto ok = world.value()->Prepare(); !ok.ok()) return state.SkipWithError(ok.message().c_str());
  // settle onto the contact springs before timing
  if (auto ok = world.value()->Step(500); !ok.ok()) return state.SkipWithError(ok.message().c_str());
  for (auto _ : state) {
    if (auto ok = world.value()->Step(1); !ok.ok()) return state.SkipWithError(ok.message().c_str());
  }
  auto index = world.value()->Find("human");
  auto com = world.value()->ReadProbe(index.value(), "center_of_mass");
  state.counters["com_z"] = com.ok() ? com.value().data[2] : NAN;
  state.SetItemsProcessed(state.iterations());
}

// Console output, then the ratios of CPU time per step (min and median of the repetitions).
class CharacterRatioReporter : public benchmark::ConsoleReporter {
 public:
  using ConsoleReporter::ConsoleReporter;

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.error_occurred) continue;
      std::string name = bench::FunctionName(run);
      if (!run.run_name.args.empty()) name += "/" + run.run_name.args;
      timings_[name].Take(run, bench::ToSeconds(run.GetAdjustedCPUTime(), run.time_unit));
    }
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    std::FILE* out = stdout;
    const char* names[] = {"RK4", "semi-implicit Euler"};
    for (int i = 0; i < 2; ++i) {
      auto k = timings_.find("BM_KernelChain/" + std::to_string(i));
      auto m = timings_.find("BM_MujocoChain/" + std::to_string(i));
      if (k == timings_.end() || m == timings_.end()) continue;
      const double rmin = m->second.min / k->second.min, rmed = m->second.median / k->second.median;
      std::fprintf(out,
                   "20-link chain, %s, kernel throughput / MuJoCo mj_step throughput (target >= %.1f):\n"
                   "  min:    kernel %8.3f us  mujoco %8.3f us  ratio %.2f%s\n"
                   "  median: kernel %8.3f us  mujoco %8.3f us  ratio %.2f%s\n",
                   names[i], kChainTarget, k->second.min * 1e6, m->second.min * 1e6, rmin,
                   rmin >= kChainTarget ? "" : "  BELOW TARGET", k->second.median * 1e6,
                   m->second.median * 1e6, rmed, rmed >= kChainTarget ? "" : "  BELOW TARGET");
    }
    auto h = timings_.find("BM_HumanStanding");
    if (h != timings_.end()) {
      const double rmin = kDt / h->second.min, rmed = kDt / h->second.median;
      std::fprintf(out,
                   "human standing, PD, 1 kHz, one core: real-time factor (target >= %.0f):\n"
                   "  min: %.1f us per step = %.0fx real time%s; median: %.1f us = %.0fx%s\n",
                   kHumanTarget, h->second.min * 1e6, rmin, rmin >= kHumanTarget ? "" : "  BELOW TARGET",
                   h->second.median * 1e6, rmed, rmed >= kHumanTarget ? "" : "  BELOW TARGET");
    }
    std::fflush(out);
  }

 private:
  std::map<std::string, bench::MinMedian<double>> timings_;
};

}  // namespace
}  // namespace choreo

BENCHMARK(choreo::BM_KernelChain)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->MinTime(1.0)
    ->ComputeStatistics("min", choreo::bench::MinOf);
BENCHMARK(choreo::BM_MujocoChain)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->MinTime(1.0)
    ->ComputeStatistics("min", choreo::bench::MinOf);
BENCHMARK(choreo::BM_HumanStanding)->Unit(benchmark::kMicrosecond)->MinTime(2.0)
    ->ComputeStatistics("min", choreo::bench::MinOf);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  choreo::CharacterRatioReporter reporter(isatty(fileno(stdout)) ? benchmark::ConsoleReporter::OO_Defaults
                                                                  : benchmark::ConsoleReporter::OO_Tabular);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  std::remove(choreo::ChainFile().c_str());
  return 0;
}
