// The antagonistic actuator's cost per step on the built-in 46-velocity human (40 actuated scalar
// DOFs: every joint component but the free root's), against the bare simulator step in the same
// process. Every benchmark steps the same scene: the human on the ground (choreo.articulated.
// character, ground contact on, 24 contact spheres), semi-implicit Euler at dt = 1e-3 s, one
// thread. BM_HumanBare has no controller; BM_HumanActuated/<variant> adds
// choreo.antagonistic.actuator holding the start pose at tension 20 N*m/rad, raised where gravity
// needs more (stability = raise):
//   /0 compensation = none (E = 0: the gains are the plain PD map), damping_mode = ratio, 0.01 s;
//   /1 compensation = gravity (one inverse-dynamics pass per step for E at the kinematic
//      preview), damping_mode = ratio, 0.01 s;
//   /2 compensation = gravity, damping_mode = zeta, 1 (adds a mass matrix per update for I).
// The paper's k_d = 0.1 s * K is unstable on the hands at this step (G4), hence the smaller ratio.
// Both scenes start over from their first state every kRestartEvery steps, outside the timed
// region, so the bare human (a ragdoll) and the held one see similar contact counts. Before any
// timing each scene is run for 2 s and must stay finite, and the actuator must be driving. The
// reporter prints median, min and max of the CPU time per step and the ratios actuated / bare.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "bench_support.h"
#include "choreo/core/plugin_registry.h"
#include "choreo/core/world.h"

namespace choreo {
namespace {

constexpr double kDt = 1e-3;
constexpr int64_t kRestartEvery = 500;  // steps (0.5 s) between restarts from the first state
constexpr int kCheckSteps = 2000;       // steps run before timing, state checked finite

struct Variant {
  const char* compensation;
  const char* damping_mode;
  double damping;
};
constexpr Variant kVariants[] = {
    {"none", "ratio", 0.01}, {"gravity", "ratio", 0.01}, {"gravity", "zeta", 1.0}};
constexpr int kVariantCount = 3;

std::string VariantName(int which) {
  if (which < 0) return "bare";
  const Variant& v = kVariants[which];
  char text[96];
  std::snprintf(text, sizeof text, "compensation = %s, damping_mode = %s %g", v.compensation,
                v.damping_mode, v.damping);
  return text;
}

// the human on the ground, with the actuator of kVariants[variant] (-1: bare); prepared
sdk::Result<std::unique_ptr<core::World>> Human(int variant) {
  core::WorldSettings settings;
  settings.dt = kDt;
  settings.integrator = "choreo.integrators.semi_implicit_euler";
  auto world = core::World::Create(settings, &core::PluginRegistry::Global());
  if (!world.ok()) return world.status();
  auto human = world.value()->Add("choreo.articulated.character", "human",
                                  {{"model", std::string("human")}}, {});
  if (!human.ok()) return human.status();
  if (variant >= 0) {
    const Variant& v = kVariants[variant];
    auto actuator =
        world.value()->Add("choreo.antagonistic.actuator", "act",
                           {{"target", sdk::ObjectRef{sdk::ObjectRef::kUnresolved, 0, "human"}},
                            {"tension", std::vector<double>{20.0}},
                            {"compensation", std::string(v.compensation)},
                            {"damping_mode", std::string(v.damping_mode)},
                            {"damping", v.damping}},
                           {});
    if (!actuator.ok()) return actuator.status();
  }
  if (auto ok = world.value()->Prepare(); !ok.ok()) return ok;
  return world;
}

// "" when the scene runs kCheckSteps with a finite state (and, actuated, non-zero torques)
std::string SceneRuns(int variant) {
  auto world = Human(variant);
  if (!world.ok()) return world.status().message();
  core::World& w = *world.value();
  if (auto ok = w.Step(kCheckSteps); !ok.ok()) return ok.message();
  const sdk::ConstStateView s = w.StateOf(w.Find("human").value());
  for (double x : s.q) {
    if (!std::isfinite(x)) return "the human's state is not finite after the check run";
  }
  double torque = 0.0;
  if (variant >= 0) {
    auto probe = w.ReadProbe(w.Find("act").value(), "torques");
    if (!probe.ok()) return probe.status().message();
    for (double t : probe.value().data) torque = std::max(torque, std::fabs(t));
    if (!(torque > 0.0)) return "the actuator writes no torque";
  }
  auto com = w.ReadProbe(w.Find("human").value(), "center_of_mass");
  std::printf(
      "human, %s: %d steps run, centre of mass height %.3f m, largest actuator torque "
      "%.3g N*m\n",
      VariantName(variant).c_str(), kCheckSteps, com.ok() ? com.value().data[2] : NAN, torque);
  return "";
}

void TimeSteps(benchmark::State& state, core::World& world) {
  const std::string start = world.Snapshot();
  int64_t n = 0;
  for (auto _ : state) {
    if (auto ok = world.Step(1); !ok.ok()) return state.SkipWithError(ok.message().c_str());
    if (++n % kRestartEvery == 0) {
      state.PauseTiming();
      if (auto ok = world.Restore(start); !ok.ok())
        return state.SkipWithError(ok.message().c_str());
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations());
}

void TimeScene(benchmark::State& state, int variant) {
  // each scene is checked once (Google Benchmark calls this function several times)
  static std::map<int, std::string> checked;
  if (!checked.count(variant)) checked[variant] = SceneRuns(variant);
  if (const std::string& e = checked[variant]; !e.empty()) {
    return state.SkipWithError(e.c_str());
  }
  auto world = Human(variant);
  if (!world.ok()) return state.SkipWithError(world.status().message().c_str());
  TimeSteps(state, *world.value());
}

void BM_HumanBare(benchmark::State& state) { TimeScene(state, -1); }
void BM_HumanActuated(benchmark::State& state) {
  TimeScene(state, static_cast<int>(state.range(0)));
}

// Console output, then per variant the actuated and bare CPU time per step and their ratio.
class ActuatorReporter : public benchmark::ConsoleReporter {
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
    auto bare = timings_.find("BM_HumanBare");
    if (bare == timings_.end()) return;
    const bench::MinMedian<double>& b = bare->second;
    for (int i = 0; i < kVariantCount; ++i) {
      auto a = timings_.find("BM_HumanActuated/" + std::to_string(i));
      if (a == timings_.end()) continue;
      const bench::MinMedian<double>& t = a->second;
      std::printf(
          "46-DOF human on the ground, dt 1e-3, semi-implicit Euler: with the actuator "
          "(%s) / bare step:\n"
          "  median: actuated %8.3f us  bare %8.3f us  ratio %.2f  (actuator %.3f us per step)\n"
          "  min:    actuated %8.3f us  bare %8.3f us  ratio %.2f\n"
          "  max:    actuated %8.3f us  bare %8.3f us  ratio %.2f\n",
          VariantName(i).c_str(), t.median * 1e6, b.median * 1e6, t.median / b.median,
          (t.median - b.median) * 1e6, t.min * 1e6, b.min * 1e6, t.min / b.min, t.max * 1e6,
          b.max * 1e6, t.max / b.max);
    }
    std::fflush(stdout);
  }

 private:
  std::map<std::string, bench::MinMedian<double>> timings_;
};

}  // namespace
}  // namespace choreo

BENCHMARK(choreo::BM_HumanBare)
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(1.0)
    ->ComputeStatistics("min", choreo::bench::MinOf)
    ->ComputeStatistics("max", choreo::bench::MaxOf);
BENCHMARK(choreo::BM_HumanActuated)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(1.0)
    ->ComputeStatistics("min", choreo::bench::MinOf)
    ->ComputeStatistics("max", choreo::bench::MaxOf);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  choreo::ActuatorReporter reporter(isatty(fileno(stdout))
                                        ? benchmark::ConsoleReporter::OO_Defaults
                                        : benchmark::ConsoleReporter::OO_Tabular);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
