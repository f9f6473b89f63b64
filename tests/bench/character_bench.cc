// Articulated characters. BM_KernelChain/<integrator> steps a 20-link hinge chain (no contact)
// through the kernel with choreo.articulated.character; BM_MujocoChain/<integrator> runs mj_step
// on the same MJCF file in the same process (RK4 against MuJoCo's RK4, semi-implicit Euler against
// MuJoCo's Euler, which is semi-implicit too), with the stages the kernel side does not run
// (constraint solver, passive forces, actuation, sensors, warm start) disabled in MuJoCo.
// BM_HumanFree/<engine> steps the built-in 46-velocity human, free-floating with random joint
// velocities and no contact or limits, RK4, through the kernel on both engines
// (choreo.articulated.character, choreo.mujoco.character). Before timing, each pair is checked
// to follow the same trajectory. BM_HumanStanding steps the human on the ground under PD control
// at 1 kHz and reports the real-time factor on one core. The reporter prints the ratios, median
// first with min and max beside it (target: the kernel chain ≥ 2× MuJoCo's steps/s; the human ≥
// 100× real time). The MuJoCo compared is Debian's libmujoco build (2.2).
#include <unistd.h>

#include <algorithm>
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
constexpr int kAgreementSteps = 1000;      // steps compared before timing
constexpr double kAgreement = 1e-6;        // rad: the largest allowed difference of any coordinate
// what MuJoCo would compute and the kernel's chain does not (no contact, limits or actuators)
constexpr int kMujocoSkips =
    mjDSBL_CONSTRAINT | mjDSBL_PASSIVE | mjDSBL_ACTUATION | mjDSBL_SENSOR | mjDSBL_WARMSTART;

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

// the kernel's chain, prepared; the error says why it could not be built
sdk::Result<std::unique_ptr<core::World>> KernelChain(int integrator) {
  core::WorldSettings settings;
  settings.dt = kDt;
  settings.ground = false;
  settings.integrator = IntegratorId(integrator);
  auto world = core::World::Create(settings, &core::PluginRegistry::Global());
  if (!world.ok()) return world.status();
  std::vector<double> q0(kLinks, 0.0);
  q0[0] = 1.0;
  auto added = world.value()->Add("choreo.articulated.character", "chain",
                                  {{"model", ChainFile()}, {"q0", q0}, {"ground_contact", false}}, {});
  if (!added.ok()) return added.status();
  if (auto ok = world.value()->Prepare(); !ok.ok()) return ok;
  return world;
}

// MuJoCo's chain at the same start; the caller deletes both
mjModel* MujocoChain(int integrator, mjData** data, std::string& error) {
  char text[1000] = "";
  mjModel* m = mj_loadXML(ChainFile().c_str(), nullptr, text, sizeof text);
  if (!m) {
    error = text;
    return nullptr;
  }
  m->opt.timestep = kDt;
  m->opt.integrator = integrator == 0 ? mjINT_RK4 : mjINT_EULER;
  m->opt.disableflags |= kMujocoSkips;
  *data = mj_makeData(m);
  (*data)->qpos[0] = 1.0;
  return m;
}

// "" when both sides follow the same trajectory for kAgreementSteps, else what differs
std::string ChainsAgree(int integrator) {
  auto world = KernelChain(integrator);
  if (!world.ok()) return world.status().message();
  std::string error;
  mjData* d = nullptr;
  mjModel* m = MujocoChain(integrator, &d, error);
  if (!m) return error;
  double worst = 0.0;
  if (auto ok = world.value()->Step(kAgreementSteps); !ok.ok()) error = ok.message();
  for (int k = 0; k < kAgreementSteps; ++k) mj_step(m, d);
  const sdk::ConstStateView s = world.value()->StateOf(world.value()->Find("chain").value());
  for (int i = 0; i < kLinks; ++i) worst = std::max(worst, std::fabs(s.q[i] - d->qpos[i]));
  mj_deleteData(d);
  mj_deleteModel(m);
  if (!error.empty()) return error;
  std::printf("chain agreement (%s): largest |q_kernel - q_mujoco| after %d steps = %.3g rad\n",
              IntegratorId(integrator), kAgreementSteps, worst);
  if (!(worst <= kAgreement)) {
    return "the engines do not follow the same trajectory: largest difference " +
           std::to_string(worst) + " rad after " + std::to_string(kAgreementSteps) + " steps";
  }
  return "";
}

// The timed loop of the kernel benchmarks: World::Step(1) per iteration, starting over from the
// first state every kRestartEvery steps outside the timed region (an undamped chain under a
// first-order integrator gains energy and would blow up; MuJoCo's data is reset the same way)
void TimeSteps(benchmark::State& state, core::World& world) {
  const std::string start = world.Snapshot();
  int64_t n = 0;
  for (auto _ : state) {
    if (auto ok = world.Step(1); !ok.ok()) return state.SkipWithError(ok.message().c_str());
    if (++n % kRestartEvery == 0) {
      state.PauseTiming();
      if (auto ok = world.Restore(start); !ok.ok()) return state.SkipWithError(ok.message().c_str());
      state.ResumeTiming();
    }
  }
  state.counters["com_z"] = 0.0;  // the CSV reporter needs one set of columns in every row
  state.SetItemsProcessed(state.iterations());
}

void BM_KernelChain(benchmark::State& state) {
  const int integrator = static_cast<int>(state.range(0));
  // once per integrator (Google Benchmark calls this function several times)
  static std::map<int, std::string> agreement;
  if (!agreement.count(integrator)) agreement[integrator] = ChainsAgree(integrator);
  if (const std::string& e = agreement[integrator]; !e.empty()) return state.SkipWithError(e.c_str());
  auto world = KernelChain(integrator);
  if (!world.ok()) return state.SkipWithError(world.status().message().c_str());
  TimeSteps(state, *world.value());
}

void BM_MujocoChain(benchmark::State& state) {
  std::string error;
  mjData* d = nullptr;
  mjModel* m = MujocoChain(static_cast<int>(state.range(0)), &d, error);
  if (!m) return state.SkipWithError(error.c_str());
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

// the human free-floating on engine 0 (articulated) or 1 (mujoco), RK4, random joint velocities
sdk::Result<std::unique_ptr<core::World>> FreeHuman(int engine) {
  core::WorldSettings settings;
  settings.dt = kDt;
  settings.ground = false;
  settings.integrator = "choreo.integrators.rk4";
  auto world = core::World::Create(settings, &core::PluginRegistry::Global());
  if (!world.ok()) return world.status();
  const int nv = 46;
  std::vector<double> qdot0(nv);
  uint64_t x = 12345;
  for (double& v : qdot0) {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    v = 0.5 * (static_cast<double>(x >> 11) * 0x1.0p-53 - 0.5);  // rad/s in [-0.25, 0.25)
  }
  std::map<std::string, sdk::Value> params = {{"model", std::string("human")},
                                              {"qdot0", qdot0},
                                              {"ground_contact", false},
                                              {"joint_limits", false}};
  if (engine == 1) params["mujoco_integrator"] = std::string("rk4");
  auto added = world.value()->Add(
      engine == 0 ? "choreo.articulated.character" : "choreo.mujoco.character", "human", params, {});
  if (!added.ok()) return added.status();
  if (auto ok = world.value()->Prepare(); !ok.ok()) return ok;
  return world;
}

std::string HumansAgree() {
  auto a = FreeHuman(0);
  auto m = FreeHuman(1);
  if (!a.ok()) return a.status().message();
  if (!m.ok()) return m.status().message();
  if (auto ok = a.value()->Step(kAgreementSteps); !ok.ok()) return ok.message();
  if (auto ok = m.value()->Step(kAgreementSteps); !ok.ok()) return ok.message();
  const sdk::ConstStateView sa = a.value()->StateOf(a.value()->Find("human").value());
  const sdk::ConstStateView sm = m.value()->StateOf(m.value()->Find("human").value());
  double worst = 0.0;
  for (size_t i = 0; i < sa.q.size(); ++i) worst = std::max(worst, std::fabs(sa.q[i] - sm.q[i]));
  std::printf("human agreement (RK4): largest |q_articulated - q_mujoco| after %d steps = %.3g\n",
              kAgreementSteps, worst);
  if (!(worst <= kAgreement)) {
    return "the engines do not follow the same trajectory: largest difference " +
           std::to_string(worst) + " after " + std::to_string(kAgreementSteps) + " steps";
  }
  return "";
}

void BM_HumanFree(benchmark::State& state) {
  static const std::string agreement = HumansAgree();  // once
  if (!agreement.empty()) return state.SkipWithError(agreement.c_str());
  auto world = FreeHuman(static_cast<int>(state.range(0)));
  if (!world.ok()) return state.SkipWithError(world.status().message().c_str());
  TimeSteps(state, *world.value());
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
                   "  median: kernel %8.3f us  mujoco %8.3f us  ratio %.2f%s\n"
                   "  min:    kernel %8.3f us  mujoco %8.3f us  ratio %.2f\n"
                   "  max:    kernel %8.3f us  mujoco %8.3f us  ratio %.2f\n",
                   names[i], kChainTarget, k->second.median * 1e6, m->second.median * 1e6, rmed,
                   rmed >= kChainTarget ? "" : "  BELOW TARGET", k->second.min * 1e6,
                   m->second.min * 1e6, rmin, k->second.max * 1e6, m->second.max * 1e6,
                   m->second.max / k->second.max);
    }
    auto ha = timings_.find("BM_HumanFree/0"), hm = timings_.find("BM_HumanFree/1");
    if (ha != timings_.end() && hm != timings_.end()) {
      std::fprintf(out,
                   "46-DOF human, free-floating, RK4, through the kernel: articulated / mujoco "
                   "throughput:\n"
                   "  median: articulated %8.3f us  mujoco %8.3f us  ratio %.2f\n"
                   "  min:    articulated %8.3f us  mujoco %8.3f us  ratio %.2f\n"
                   "  max:    articulated %8.3f us  mujoco %8.3f us  ratio %.2f\n",
                   ha->second.median * 1e6, hm->second.median * 1e6,
                   hm->second.median / ha->second.median, ha->second.min * 1e6,
                   hm->second.min * 1e6, hm->second.min / ha->second.min, ha->second.max * 1e6,
                   hm->second.max * 1e6, hm->second.max / ha->second.max);
    }
    auto h = timings_.find("BM_HumanStanding");
    if (h != timings_.end()) {
      const double rmin = kDt / h->second.min, rmed = kDt / h->second.median;
      std::fprintf(out,
                   "human standing, PD, 1 kHz, one core: real-time factor (target >= %.0f):\n"
                   "  median: %.1f us per step = %.0fx real time%s; min: %.1f us = %.0fx\n",
                   kHumanTarget, h->second.median * 1e6, rmed, rmed >= kHumanTarget ? "" : "  BELOW TARGET",
                   h->second.min * 1e6, rmin);
    }
    std::fflush(out);
  }

 private:
  std::map<std::string, bench::MinMedian<double>> timings_;
};

}  // namespace
}  // namespace choreo

BENCHMARK(choreo::BM_KernelChain)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->MinTime(1.0)
    ->ComputeStatistics("min", choreo::bench::MinOf)->ComputeStatistics("max", choreo::bench::MaxOf);
BENCHMARK(choreo::BM_MujocoChain)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->MinTime(1.0)
    ->ComputeStatistics("min", choreo::bench::MinOf)->ComputeStatistics("max", choreo::bench::MaxOf);
BENCHMARK(choreo::BM_HumanFree)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->MinTime(1.0)
    ->ComputeStatistics("min", choreo::bench::MinOf)->ComputeStatistics("max", choreo::bench::MaxOf);
BENCHMARK(choreo::BM_HumanStanding)->Unit(benchmark::kMicrosecond)->MinTime(2.0)
    ->ComputeStatistics("min", choreo::bench::MinOf)->ComputeStatistics("max", choreo::bench::MaxOf);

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
