// Kernel benchmark: what the world's step costs over the arithmetic it runs, and how long the
// showcase scene takes to load its plugins and build.
//
//   build/bench/bin/choreo_bench_kernel [--benchmark_out=kernel.csv --benchmark_out_format=csv]
//
// BM_KernelSpringChain/N steps choreo.particles.spring_chain (N masses, defaults, ground contact)
// through World::Step(1) with semi-implicit Euler. BM_HandLoopSpringChain/N runs the same
// arithmetic as one tight loop over flat arrays; before it is timed it checks that 100 steps of
// both agree to 1e-9, so the ratio printed at the end compares equal work. BM_ShowcaseBuild is
// scenes/showcase.py's set-up without the Python interpreter: a fresh registry loads the default
// plugin folder, then the world is created, given both chains and prepared.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "bench_support.h"
#include "choreo/core/plugin_registry.h"
#include "choreo/core/world.h"

namespace choreo::bench {
namespace {

constexpr char kChainId[] = "choreo.particles.spring_chain";
constexpr char kIntegratorId[] = "choreo.integrators.semi_implicit_euler";
// small enough that the default chain (k = 100 N/m, m = 0.1 kg) is far inside the stable range
constexpr double kDt = 1e-4;
constexpr int kVerifySteps = 100;
constexpr double kVerifyTolerance = 1e-9;
constexpr double kRatioTarget = 1.2;
constexpr double kBuildTargetMs = 100.0;
constexpr int kShowcaseMasses = 21 + 15;

// ---- the chain, as both sides set it up ----

// the defaults of plugins/particles/plugin.cc and of the ground plane (the hand loop's plane is
// read at run time, as SpringChain::Project reads it, so the compiler cannot fold its zeros)
struct ChainSetup {
  int masses = 1000;
  double mass = 0.1;
  double spacing = 0.1;
  double stiffness = 100.0;
  double damping = 0.1;
  glm::dvec3 start{0.0, 0.0, 1.0};
  glm::dvec3 direction{1.0, 0.0, 0.0};
  glm::dvec3 gravity{0.0, 0.0, -9.81};
  glm::dvec3 ground_point{0.0, 0.0, 0.0};
  glm::dvec3 ground_normal{0.0, 0.0, 1.0};
  double friction = 0.8;
  double restitution = 0.0;
};

// a world holding one chain; the error says what failed
struct KernelChain {
  std::unique_ptr<core::World> world;
  uint32_t index = 0;
};

sdk::Result<KernelChain> MakeKernelChain(const ChainSetup& c) {
  core::WorldSettings settings;
  settings.dt = kDt;
  settings.gravity = c.gravity;
  settings.integrator = kIntegratorId;
  auto world = core::World::Create(settings, &core::PluginRegistry::Global());
  if (!world.ok()) return world.status();
  KernelChain out{std::move(world.value()), 0};
  auto added = out.world->Add(kChainId, "chain",
                              {{"masses", int64_t{c.masses}},
                               {"mass", c.mass},
                               {"spacing", c.spacing},
                               {"stiffness", c.stiffness},
                               {"damping", c.damping},
                               {"start", c.start},
                               {"direction", c.direction},
                               {"ground_contact", true}},
                              {});
  if (!added.ok()) return added.status();
  sdk::Status ok = out.world->Prepare();
  if (!ok.ok()) return ok;
  auto index = out.world->Find("chain");
  if (!index.ok()) return index.status();
  out.index = index.value();
  return out;
}

// The same step written out by hand over flat arrays: SpringChain::Accelerations (without the
// external-force command slot, which nothing writes here), the semi-implicit Euler update and
// SpringChain::Project against the default ground plane z = 0.
class HandChain {
 public:
  explicit HandChain(const ChainSetup& c) : c_(c) {
    const glm::dvec3 dir = c.direction / std::sqrt(glm::dot(c.direction, c.direction));
    const size_t n3 = 3 * static_cast<size_t>(c.masses);
    q_.assign(n3, 0.0);
    v_.assign(n3, 0.0);
    a_.assign(n3, 0.0);
    for (int i = 0; i < c.masses; ++i) {
      const glm::dvec3 p = c.start + dir * (c.spacing * i);
      for (int k = 0; k < 3; ++k) q_[3 * i + k] = p[k];
    }
  }

  void Step() {
    const int n = c_.masses;
    const double inv_m = 1.0 / c_.mass;
    const double k_s = c_.stiffness, k_d = c_.damping, rest = c_.spacing;
    const double gx = c_.gravity.x, gy = c_.gravity.y, gz = c_.gravity.z;
    double* q = q_.data();
    double* v = v_.data();
    double* a = a_.data();
    // gravity
    for (int i = 0; i < n; ++i) {
      a[3 * i] = gx;
      a[3 * i + 1] = gy;
      a[3 * i + 2] = gz;
    }
    // damped spring forces along each edge
    for (int i = 0; i + 1 < n; ++i) {
      const double* p0 = q + 3 * i;
      const double* v0 = v + 3 * i;
      const double dx = p0[3] - p0[0], dy = p0[4] - p0[1], dz = p0[5] - p0[2];
      const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
      if (len == 0.0) continue;
      const double ux = dx / len, uy = dy / len, uz = dz / len;
      const double rate = ux * (v0[3] - v0[0]) + uy * (v0[4] - v0[1]) + uz * (v0[5] - v0[2]);
      const double s = k_s * (len - rest) + k_d * rate;
      const double fx = s * ux * inv_m, fy = s * uy * inv_m, fz = s * uz * inv_m;
      a[3 * i] += fx;
      a[3 * i + 1] += fy;
      a[3 * i + 2] += fz;
      a[3 * i + 3] -= fx;
      a[3 * i + 4] -= fy;
      a[3 * i + 5] -= fz;
    }
    // semi-implicit Euler: velocity first, then positions with the new velocity
    const size_t n3 = q_.size();
    for (size_t k = 0; k < n3; ++k) v[k] += a[k] * kDt;
    for (size_t k = 0; k < n3; ++k) q[k] += v[k] * kDt;
    // ground plane: push out, remove the approaching normal velocity, Coulomb friction; written
    // for a general plane like SpringChain::Project, so the ratio does not credit the hand loop
    // with arithmetic it skips because the normal is +z
    const double px = c_.ground_point.x, py = c_.ground_point.y, pz = c_.ground_point.z;
    const double nx = c_.ground_normal.x, ny = c_.ground_normal.y, nz = c_.ground_normal.z;
    const double mu = c_.friction, e = c_.restitution;
    for (int i = 0; i < n; ++i) {
      double* x = q + 3 * i;
      double* w = v + 3 * i;
      const double depth = (x[0] - px) * nx + (x[1] - py) * ny + (x[2] - pz) * nz;
      if (depth >= 0.0) continue;
      const double vn = w[0] * nx + w[1] * ny + w[2] * nz;
      double tx = w[0] - vn * nx, ty = w[1] - vn * ny, tz = w[2] - vn * nz;
      const double dvn = vn < 0.0 ? -(1.0 + e) * vn : 0.0;
      const double vt_len = std::sqrt(tx * tx + ty * ty + tz * tz);
      if (vt_len > 0.0) {
        const double scale = (vt_len - std::min(vt_len, mu * dvn)) / vt_len;
        tx *= scale;
        ty *= scale;
        tz *= scale;
      }
      const double vn1 = vn + dvn;
      w[0] = tx + vn1 * nx;
      w[1] = ty + vn1 * ny;
      w[2] = tz + vn1 * nz;
      x[0] -= depth * nx;
      x[1] -= depth * ny;
      x[2] -= depth * nz;
    }
  }

  const std::vector<double>& q() const { return q_; }
  const std::vector<double>& v() const { return v_; }

 private:
  ChainSetup c_;
  std::vector<double> q_, v_, a_;
};

// Steps the kernel and the hand loop kVerifySteps times from the same state and returns "" when
// every position and velocity agrees to kVerifyTolerance, else what differs.
// `worst_dq` keeps the largest position difference seen, for the report.
std::string CompareAfterSteps(const ChainSetup& c, const char* what, double& worst_dq) {
  auto kernel = MakeKernelChain(c);
  if (!kernel.ok()) return kernel.status().message();
  HandChain hand(c);
  sdk::Status ok = kernel.value().world->Step(kVerifySteps);
  if (!ok.ok()) return ok.message();
  for (int s = 0; s < kVerifySteps; ++s) hand.Step();
  sdk::ConstStateView state = kernel.value().world->StateOf(kernel.value().index);
  // positions as asked; velocities too, since friction shows up in them first
  const struct {
    const char* name;
    std::span<const double> kernel;
    const std::vector<double>& hand;
  } fields[] = {{"q", state.q, hand.q()}, {"qdot", state.v, hand.v()}};
  for (const auto& f : fields) {
    double worst = 0.0;
    size_t worst_at = 0;
    for (size_t k = 0; k < f.hand.size(); ++k) {
      const double d = std::fabs(f.kernel[k] - f.hand[k]);
      if (!(d <= worst)) {
        worst = d;
        worst_at = k;
      }
    }
    if (&f == &fields[0]) worst_dq = std::max(worst_dq, worst);
    if (worst <= kVerifyTolerance) continue;
    char line[256];
    std::snprintf(line, sizeof line,
                  "%s: after %d steps %s[%zu] differs by %.3g (kernel %.17g, hand loop %.17g)",
                  what, kVerifySteps, f.name, worst_at, worst, f.kernel[worst_at],
                  f.hand[worst_at]);
    return line;
  }
  return "";
}

struct Verdict {
  std::string problem;  // "" when the hand loop matches
  double worst_dq = 0.0;
};

// Checked once per chain size: the benchmark's own start (in the air) and a chain tilted steeply
// into the ground, so that its springs make it slide there and the contact branch with friction is
// exercised too.
const Verdict& VerifyHandLoop(int masses) {
  static std::map<int, Verdict> verdicts;
  auto it = verdicts.find(masses);
  if (it != verdicts.end()) return it->second;
  Verdict v;
  ChainSetup in_air;
  in_air.masses = masses;
  v.problem = CompareAfterSteps(in_air, "chain in the air", v.worst_dq);
  if (v.problem.empty()) {
    ChainSetup on_ground = in_air;
    on_ground.masses = std::min(masses, 1000);
    on_ground.start = {0.0, 0.0, 0.05};
    on_ground.direction = {1.0, 0.3, -0.6};
    v.problem = CompareAfterSteps(on_ground, "chain tilted into the ground", v.worst_dq);
  }
  return verdicts.emplace(masses, v).first->second;
}

// Every benchmark reports the same counters, since the CSV reporter needs one column set for all
// rows: masses (in the scene), steps_per_second (0 for the build), verify_max_dq (largest
// kernel − hand-loop position difference after the check's 100 steps, m; 0 for the build) and
// cold_ms (the first showcase build of the process; 0 for the step benchmarks).
void SetCounters(benchmark::State& state, int masses, bool stepping, double verify_max_dq,
                 double cold_ms) {
  if (stepping) state.SetItemsProcessed(state.iterations() * masses);
  state.counters["masses"] = masses;
  state.counters["steps_per_second"] = benchmark::Counter(
      stepping ? static_cast<double>(state.iterations()) : 0.0, benchmark::Counter::kIsRate);
  state.counters["verify_max_dq"] = verify_max_dq;
  state.counters["cold_ms"] = cold_ms;
}

// ---- the benchmarks ----

void BM_KernelSpringChain(benchmark::State& state) {
  ChainSetup c;
  c.masses = static_cast<int>(state.range(0));
  auto kernel = MakeKernelChain(c);
  if (!kernel.ok()) {
    state.SkipWithError(kernel.status().message().c_str());
    return;
  }
  core::World& world = *kernel.value().world;
  for (auto _ : state) {
    sdk::Status ok = world.Step(1);
    if (!ok.ok()) {
      state.SkipWithError(ok.message().c_str());
      break;
    }
  }
  SetCounters(state, c.masses, true, VerifyHandLoop(c.masses).worst_dq, 0.0);
}

void BM_HandLoopSpringChain(benchmark::State& state) {
  ChainSetup c;
  c.masses = static_cast<int>(state.range(0));
  const Verdict& verdict = VerifyHandLoop(c.masses);
  if (!verdict.problem.empty()) {
    state.SkipWithError(("hand loop does not match the kernel: " + verdict.problem).c_str());
    return;
  }
  HandChain hand(c);
  for (auto _ : state) {
    hand.Step();
    benchmark::DoNotOptimize(hand.q().data());
    benchmark::ClobberMemory();
  }
  SetCounters(state, c.masses, true, verdict.worst_dq, 0.0);
}

// scenes/showcase.py without the interpreter; the world is returned so its destruction is not
// part of the time
sdk::Result<std::unique_ptr<core::World>> BuildShowcase(core::PluginRegistry& registry) {
  registry.LoadSearchPath(core::PluginRegistry::DefaultSearchPath());
  core::WorldSettings settings;
  settings.dt = 0.001;
  settings.gravity = {0.0, 0.0, -9.81};
  settings.integrator = kIntegratorId;
  auto world = core::World::Create(settings, &registry);
  if (!world.ok()) return world.status();
  auto bridge = world.value()->Add(kChainId, "bridge",
                                   {{"masses", int64_t{21}},
                                    {"spacing", 0.1},
                                    {"stiffness", 400.0},
                                    {"damping", 0.5},
                                    {"start", glm::dvec3(-1.0, 0.0, 1.5)},
                                    {"pinned", std::vector<double>{0.0, 20.0}}},
                                   {});
  if (!bridge.ok()) return bridge.status();
  auto rope = world.value()->Add(kChainId, "rope",
                                 {{"masses", int64_t{15}},
                                  {"spacing", 0.08},
                                  {"stiffness", 300.0},
                                  {"damping", 0.3},
                                  {"start", glm::dvec3(-0.5, 1.0, 0.8)},
                                  {"direction", glm::dvec3(1.0, 0.2, 0.3)}},
                                 {});
  if (!rope.ok()) return rope.status();
  sdk::Status ok = world.value()->Prepare();
  if (!ok.ok()) return ok;
  return world;
}

// the first build in the process, when the plugin files are not yet mapped (set by main)
double g_cold_build_ms = -1.0;

void BM_ShowcaseBuild(benchmark::State& state) {
  for (auto _ : state) {
    auto registry = std::make_unique<core::PluginRegistry>();
    auto world = BuildShowcase(*registry);
    if (!world.ok()) {
      state.SkipWithError(world.status().message().c_str());
      break;
    }
    // tear down untimed: the world before the registry whose factories made its objects
    state.PauseTiming();
    world.value().reset();
    registry.reset();
    state.ResumeTiming();
  }
  SetCounters(state, kShowcaseMasses, false, 0.0, std::max(g_cold_build_ms, 0.0));
}

// Both sides take the same fixed number of steps from the same start, so they time the same
// trajectory: with a free iteration count the faster side would run longer and spend a larger
// share of its steps lying on the ground, where Project does more work. The 1,000-mass chain
// lands after about 4,500 steps and lies on the ground for the rest; the 100,000-mass one stays
// in the air. With repetitions, the minimum is reported next to the median: on a shared machine
// it is the figure least disturbed by other work.
void RegisterBenchmarks() {
  const struct { int64_t masses, steps; } sizes[] = {{1000, 20000}, {100000, 500}};
  for (const auto& size : sizes) {
    benchmark::RegisterBenchmark("BM_KernelSpringChain", BM_KernelSpringChain)
        ->Arg(size.masses)
        ->Iterations(size.steps)
        ->Unit(benchmark::kMicrosecond)
        ->ComputeStatistics("min", bench::MinOf);
  }
  for (const auto& size : sizes) {
    benchmark::RegisterBenchmark("BM_HandLoopSpringChain", BM_HandLoopSpringChain)
        ->Arg(size.masses)
        ->Iterations(size.steps)
        ->Unit(benchmark::kMicrosecond)
        ->ComputeStatistics("min", bench::MinOf);
  }
  benchmark::RegisterBenchmark("BM_ShowcaseBuild", BM_ShowcaseBuild)
      ->Unit(benchmark::kMillisecond)
      ->ComputeStatistics("min", bench::MinOf);
}

// ---- the report: console output plus the kernel / hand-loop ratio ----

// Shows every run like the console reporter, keeps the CPU time per step of each instance (the
// minimum and the median of the repetitions; the single run without repetitions) and prints the
// ratios after the last benchmark. The --benchmark_out file is written by the library's own
// reporter, untouched.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  using ConsoleReporter::ConsoleReporter;

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.error_occurred) continue;
      timings_[run.run_name.function_name][run.run_name.args].Take(
          run, Figure{ToSeconds(run.GetAdjustedCPUTime(), run.time_unit),
                      ToSeconds(run.GetAdjustedRealTime(), run.time_unit)});
    }
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    std::FILE* out = stdout;
    std::fflush(out);
    const auto& kernel = timings_["BM_KernelSpringChain"];
    const auto& hand = timings_["BM_HandLoopSpringChain"];
    bool header = false;
    for (const auto& [args, k] : kernel) {
      auto found = hand.find(args);
      if (found == hand.end() || !(found->second.min.cpu > 0.0)) continue;
      const Timing& h = found->second;
      if (!header) {
        std::fprintf(out,
                     "\nkernel / hand loop, CPU time per step, same process (target <= %.2f)%s:\n",
                     kRatioTarget, k.aggregated ? ", min and median of the repetitions" : "");
        header = true;
      }
      const double ratio = k.min.cpu / h.min.cpu;
      std::fprintf(out, "  masses=%-7s kernel %9.3f us  hand %9.3f us  ratio %.3f", args.c_str(),
                   k.min.cpu * 1e6, h.min.cpu * 1e6, ratio);
      if (k.aggregated && h.aggregated) {
        std::fprintf(out, "  | median: kernel %9.3f us  hand %9.3f us  ratio %.3f",
                     k.median.cpu * 1e6, h.median.cpu * 1e6, k.median.cpu / h.median.cpu);
      }
      std::fprintf(out, "%s\n", ratio <= kRatioTarget ? "" : "  ABOVE TARGET");
    }
    auto build = timings_.find("BM_ShowcaseBuild");
    if (build != timings_.end() && !build->second.empty()) {
      const Timing& b = build->second.begin()->second;
      std::fprintf(out, "showcase build (wall): %.3f ms min, %.3f ms median (target < %.0f ms)%s",
                   b.min.real * 1e3, b.median.real * 1e3, kBuildTargetMs,
                   b.median.real * 1e3 < kBuildTargetMs ? "" : "  ABOVE TARGET");
      if (g_cold_build_ms >= 0.0) {
        std::fprintf(out, "; first build in the process (plugins not yet mapped): %.3f ms",
                     g_cold_build_ms);
      }
      std::fprintf(out, "\n");
    }
    std::fflush(out);
  }

 private:
  struct Figure {
    double cpu = 0.0, real = 0.0;  // seconds per iteration
  };
  using Timing = MinMedian<Figure>;
  // function name → argument text → time
  std::map<std::string, std::map<std::string, Timing>> timings_;
};

}  // namespace
}  // namespace choreo::bench

int main(int argc, char** argv) {
  using namespace choreo;
  bench::RegisterBenchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  // the cold build first, before anything in the process has mapped a plugin file
  {
    const auto t0 = std::chrono::steady_clock::now();
    core::PluginRegistry registry;
    auto world = bench::BuildShowcase(registry);
    const auto t1 = std::chrono::steady_clock::now();
    if (world.ok()) {
      bench::g_cold_build_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    } else {
      std::fprintf(stderr, "showcase build failed: %s\n", world.status().message().c_str());
    }
  }
  const auto search = core::PluginRegistry::DefaultSearchPath();
  benchmark::AddCustomContext("choreo_plugin_path", search.empty() ? "(none)" : search.front());
  benchmark::AddCustomContext("choreo_dt", std::to_string(bench::kDt));
  bench::RatioReporter reporter(isatty(fileno(stdout)) ? benchmark::ConsoleReporter::OO_Defaults
                                                       : benchmark::ConsoleReporter::OO_Tabular);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
