// Spring-mesh snakes at scale (figures in docs/performance.md):
//   BM_ManySnakes/threads    1,000 snakes in one world, one World::Step, on 1 and 2 threads; the
//                            state hashes of the two runs must be equal (checked before timing)
//   BM_PegField/pegs         one undulating snake in a peg field of 100 or 100,000 cylinders
//   BM_KernelSnake           one 15-segment undulating snake per World::Step (dt 0.009, gravity
//                            (0,0,-0.3), semi-implicit Euler, muscle wave, default ground)
//   BM_HandLoopSnake         the same model as plain loops over flat arrays, same process; both
//                            must agree to 1e-9 on every node position over 200 steps (checked
//                            before timing); the ratio kernel / hand is printed at the end
#include <algorithm>
#include <cmath>
#include <numbers>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

#include <benchmark/benchmark.h>

#include "bench_support.h"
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


// ---- one snake: the kernel against a hand-written loop of the same model ----

constexpr double kSnakeDt = 0.009;
constexpr double kSnakeRatioTarget = 1.3;

std::unique_ptr<core::World> OneSnake() {
  core::WorldSettings s;
  s.dt = kSnakeDt;
  s.gravity = {0, 0, -0.3};
  s.integrator = "choreo.integrators.semi_implicit_euler";
  auto world = core::World::Create(s).value();
  (void)world->Add("choreo.spring_mesh.snake", "snake", {}, {});
  (void)world->Add("choreo.spring_mesh.muscle_wave", "wave",
                   {{"target", sdk::ObjectRef{sdk::ObjectRef::kUnresolved, 0, "snake"}}}, {});
  sdk::Status ok = world->Prepare();
  if (!ok.ok()) {
    std::fprintf(stderr, "%s\n", ok.message().c_str());
    return nullptr;
  }
  return world;
}

// The snake preset (SnakePreset, MuscleWave defaults: undulation, head to tail, c 0.32, λ 12,
// T 20, no steering), the pyramid topology in Build()'s node and spring order, and one step of
// StepOnce: rest lengths, a = gravity − μv (ventral) + springs, v += a·dt, directional friction
// from the spines at the start of the step, q += v·dt, inelastic floor. No cylinders are
// registered, so the kernel's obstacle pass changes nothing and is left out here.
struct HandSnake {
  static constexpr int kSeg = 15;
  static constexpr int kNodes = 4 * kSeg + 1;              // 61
  static constexpr int kSprings = 10 * kSeg + 3 * (kSeg - 1);  // 192
  static constexpr double kMass = 1.0, kStiff = 4.0, kDamp = 28.0, kDrag = 0.02;
  static constexpr double kG = 1.0, kH = 1.0, kZ = 0.5, kRho = 1.0;
  static constexpr double kAmp = 0.32, kLambda = 12.0, kPeriod = 20.0;

  int sa[kSprings], sb[kSprings];
  double natural[kSprings], rest[kSprings];
  int muscle_left[kSeg - 1], muscle_right[kSeg - 1], muscle_dorsal[kSeg - 1];
  char ventral[kNodes];
  double q[3 * kNodes], v[3 * kNodes], a[3 * kNodes];
  double spine[3 * kNodes];  // x, y per node (z is 0)
  double seg[2 * kSeg];
  int64_t step = 0;

  HandSnake() {
    const int n = kSeg;
    auto J = [](int k) { return k; };
    auto L = [](int i) { return kSeg + 1 + i; };
    auto R = [](int i) { return 2 * kSeg + 1 + i; };
    auto D = [](int i) { return 3 * kSeg + 1 + i; };
    double local[3 * kNodes];
    auto put = [&](int i, double x, double y, double z) {
      local[3 * i] = x;
      local[3 * i + 1] = y;
      local[3 * i + 2] = z;
    };
    for (int i = 0; i < kNodes; ++i) ventral[i] = 1;
    for (int k = 0; k <= n; ++k) put(J(k), -k * kG, 0.0, 0.0);
    for (int i = 0; i < n; ++i) {
      put(L(i), -(i + 0.5) * kG, 0.5 * kH, 0.0);
      put(R(i), -(i + 0.5) * kG, -0.5 * kH, 0.0);
      put(D(i), -(i + 0.5) * kG, 0.0, kZ);
      ventral[D(i)] = 0;
    }
    int count = 0;
    auto add = [&](int p, int r) {
      sa[count] = p;
      sb[count] = r;
      const double dx = local[3 * r] - local[3 * p], dy = local[3 * r + 1] - local[3 * p + 1],
                   dz = local[3 * r + 2] - local[3 * p + 2];
      natural[count] = std::sqrt(dx * dx + dy * dy + dz * dz);
      return count++;
    };
    for (int i = 0; i < n; ++i) {
      add(J(i), J(i + 1));
      add(L(i), R(i));
      add(J(i), L(i));
      add(J(i), R(i));
      add(J(i + 1), L(i));
      add(J(i + 1), R(i));
      add(D(i), J(i));
      add(D(i), J(i + 1));
      add(D(i), L(i));
      add(D(i), R(i));
    }
    for (int i = 0; i + 1 < n; ++i) {
      muscle_left[i] = add(L(i), L(i + 1));
      muscle_right[i] = add(R(i), R(i + 1));
      muscle_dorsal[i] = add(D(i), D(i + 1));
    }
    // origin 0, yaw 0: the rest pose is the local pose
    const double c = std::cos(0.0), sn = std::sin(0.0);
    for (int i = 0; i < kNodes; ++i) {
      const double x = local[3 * i], y = local[3 * i + 1];
      q[3 * i] = 0.0 + (c * x - sn * y);
      q[3 * i + 1] = 0.0 + (sn * x + c * y);
      q[3 * i + 2] = 0.0 + local[3 * i + 2];
    }
    std::fill(std::begin(v), std::end(v), 0.0);
  }

  static void FlatUnit(double x, double y, double& ox, double& oy) {
    const double len = std::sqrt(x * x + y * y);
    if (len > 0.0) {
      ox = x / len;
      oy = y / len;
    } else {
      ox = oy = 0.0;
    }
  }

  void Step() {
    const double dt = kSnakeDt, t = static_cast<double>(step) * dt;
    // muscle wave (controller phase, at the start-of-step time)
    for (int k = 0; k < kSprings; ++k) rest[k] = natural[k];
    for (int i = 0; i + 1 < kSeg; ++i) {
      const double phase =
          2.0 * std::numbers::pi * (static_cast<size_t>(i) / kLambda + -1.0 * t / kPeriod);
      const double wave = std::sin(phase);
      const double l_nat = natural[muscle_left[i]];
      const double d_right = kAmp * l_nat * wave, d_left = -d_right;
      rest[muscle_left[i]] = l_nat + 1.0 * d_left;
      rest[muscle_right[i]] = l_nat + 1.0 * d_right;
      rest[muscle_dorsal[i]] = l_nat;
    }
    // accelerations: gravity and ventral drag, then springs
    const double inv_m = 1.0 / kMass;
    const double grav[3] = {0.0, 0.0, -0.3};
    for (int i = 0; i < kNodes; ++i) {
      for (int c = 0; c < 3; ++c) {
        a[3 * i + c] = grav[c] - (ventral[i] ? kDrag * v[3 * i + c] * inv_m : 0.0);
      }
    }
    for (int k = 0; k < kSprings; ++k) {
      const int p = 3 * sa[k], r = 3 * sb[k];
      const double dx = q[r] - q[p], dy = q[r + 1] - q[p + 1], dz = q[r + 2] - q[p + 2];
      const double l = std::sqrt(dx * dx + dy * dy + dz * dz);
      if (!(l > 0.0)) continue;
      const double ex = dx / l, ey = dy / l, ez = dz / l;
      const double rate = (v[r] - v[p]) * ex + (v[r + 1] - v[p + 1]) * ey + (v[r + 2] - v[p + 2]) * ez;
      const double m = kStiff * (rest[k] - l) - kDamp * rate;
      const double f[3] = {m * ex, m * ey, m * ez};
      for (int c = 0; c < 3; ++c) {
        a[r + c] += f[c] * inv_m;
        a[p + c] -= f[c] * inv_m;
      }
    }
    // spines from the start-of-step positions, for directional friction
    for (int i = 0; i < kSeg; ++i) {
      FlatUnit(q[3 * i] - q[3 * (i + 1)], q[3 * i + 1] - q[3 * (i + 1) + 1], seg[2 * i], seg[2 * i + 1]);
    }
    spine[0] = seg[0];
    spine[1] = seg[1];
    spine[2 * kSeg] = seg[2 * (kSeg - 1)];
    spine[2 * kSeg + 1] = seg[2 * (kSeg - 1) + 1];
    for (int k = 1; k < kSeg; ++k) {
      double mx, my;
      FlatUnit(seg[2 * (k - 1)] + seg[2 * k], seg[2 * (k - 1) + 1] + seg[2 * k + 1], mx, my);
      if (mx == 0.0 && my == 0.0) {
        mx = seg[2 * k];
        my = seg[2 * k + 1];
      }
      spine[2 * k] = mx;
      spine[2 * k + 1] = my;
    }
    for (int i = 0; i < kSeg; ++i) {
      for (int node : {kSeg + 1 + i, 2 * kSeg + 1 + i, 3 * kSeg + 1 + i}) {
        spine[2 * node] = seg[2 * i];
        spine[2 * node + 1] = seg[2 * i + 1];
      }
    }
    // per node: v += a·dt, ratchet, q += v·dt, inelastic floor
    const double contact_z = 1e-3 * kG;
    for (int i = 0; i < kNodes; ++i) {
      double* vi = v + 3 * i;
      double* qi = q + 3 * i;
      for (int c = 0; c < 3; ++c) vi[c] += a[3 * i + c] * dt;
      if (ventral[i] && !(qi[2] > contact_z)) {
        const double sx = spine[2 * i], sy = spine[2 * i + 1];
        const double vs = vi[0] * sx + vi[1] * sy + vi[2] * 0.0;
        if (vs < 0.0) {
          const double k = kRho * vs;
          vi[0] = vi[0] - k * sx;
          vi[1] = vi[1] - k * sy;
          vi[2] = vi[2] - k * 0.0;
        }
      }
      const double x0[3] = {qi[0], qi[1], qi[2]};
      for (int c = 0; c < 3; ++c) qi[c] += vi[c] * dt;
      const double z1 = qi[2];
      if (!(z1 < 0.0)) continue;
      const double z0 = std::max(x0[2], 0.0);
      const double tau = z0 / (z0 - z1);
      if (vi[2] < 0.0) vi[2] = 0.0;
      const double rem = (1.0 - tau) * dt;
      const double xc0 = x0[0] + tau * (qi[0] - x0[0]);
      const double xc1 = x0[1] + tau * (qi[1] - x0[1]);
      qi[0] = xc0 + rem * vi[0];
      qi[1] = xc1 + rem * vi[1];
      qi[2] = std::max(0.0 + rem * vi[2], 0.0);
    }
    ++step;
  }
};

// largest |q_kernel − q_hand| over every node position of `steps` steps from the rest state, or
// a negative value when the world cannot be built or stepped
double g_snake_max_diff = -1.0;
double g_snake_travel = 0.0;  // largest node displacement from rest over the check, for scale

double VerifySnake(int steps) {
  auto world = OneSnake();
  if (!world) return -1.0;
  auto index = world->Find("snake");
  if (!index.ok()) return -1.0;
  HandSnake hand;
  const std::vector<double> rest_q(std::begin(hand.q), std::end(hand.q));
  double worst = 0.0;
  auto compare = [&] {
    const sdk::ConstStateView s = world->StateOf(index.value());
    if (s.q.size() != static_cast<size_t>(3 * HandSnake::kNodes)) return false;
    for (size_t i = 0; i < s.q.size(); ++i) {
      const double d = std::fabs(s.q[i] - hand.q[i]);
      if (!(d <= worst)) worst = std::isnan(d) ? 1e300 : d;
    }
    return true;
  };
  if (!compare()) return -1.0;
  for (int k = 0; k < steps; ++k) {
    if (!world->Step(1).ok()) return -1.0;
    hand.Step();
    if (!compare()) return -1.0;
  }
  g_snake_max_diff = worst;
  g_snake_travel = 0.0;
  for (int i = 0; i < HandSnake::kNodes; ++i) {
    const double dx = hand.q[3 * i] - rest_q[3 * i], dy = hand.q[3 * i + 1] - rest_q[3 * i + 1],
                 dz = hand.q[3 * i + 2] - rest_q[3 * i + 2];
    g_snake_travel = std::max(g_snake_travel, std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  return worst;
}

constexpr int kVerifySteps = 200;
constexpr double kVerifyTolerance = 1e-9;

bool CheckAgreement(benchmark::State& state) {
  const double diff = VerifySnake(kVerifySteps);
  if (diff < 0.0) {
    state.SkipWithError("the one-snake world could not be built or stepped");
    return false;
  }
  if (!(diff <= kVerifyTolerance)) {
    const std::string what = "kernel and hand loop differ by " + std::to_string(diff) +
                             " over " + std::to_string(kVerifySteps) + " steps";
    state.SkipWithError(what.c_str());
    return false;
  }
  return true;
}

void BM_KernelSnake(benchmark::State& state) {
  if (!CheckAgreement(state)) return;
  auto world = OneSnake();
  for (auto _ : state) {
    sdk::Status ok = world->Step(1);
    if (!ok.ok()) {
      state.SkipWithError(ok.message().c_str());
      break;
    }
  }
  state.counters["shapes"] = 0;
}

void BM_HandLoopSnake(benchmark::State& state) {
  if (!CheckAgreement(state)) return;
  HandSnake hand;
  for (auto _ : state) {
    hand.Step();
    benchmark::DoNotOptimize(hand.q);
    benchmark::ClobberMemory();
  }
  if (!std::isfinite(hand.q[0])) state.SkipWithError("hand loop blew up");
  state.counters["shapes"] = 0;
}

// Console output as usual, then the kernel / hand ratio of CPU time per step (min and median of
// the repetitions). The --benchmark_out file is written by the library's own reporter, untouched.
class SnakeRatioReporter : public benchmark::ConsoleReporter {
 public:
  using ConsoleReporter::ConsoleReporter;

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.error_occurred) continue;
      const std::string name = bench::FunctionName(run);
      if (name != "BM_KernelSnake" && name != "BM_HandLoopSnake") continue;
      timings_[name].Take(run, bench::ToSeconds(run.GetAdjustedCPUTime(), run.time_unit));
    }
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    std::FILE* out = stdout;
    std::fflush(out);
    auto k = timings_.find("BM_KernelSnake"), h = timings_.find("BM_HandLoopSnake");
    if (g_snake_max_diff >= 0.0) {
      std::fprintf(out, "\none snake, kernel vs hand loop: max |dq| over %d steps = %.3g (tolerance %.0e; "
                   "largest node travel %.3g)\n",
                   kVerifySteps, g_snake_max_diff, kVerifyTolerance, g_snake_travel);
    }
    if (k != timings_.end() && h != timings_.end() && h->second.min > 0.0 &&
        h->second.median > 0.0) {
      const double rmin = k->second.min / h->second.min;
      const double rmed = k->second.median / h->second.median;
      std::fprintf(out,
                   "one snake, kernel / hand loop, CPU time per step, same process (target <= %.2f)%s:\n"
                   "  min:    kernel %9.3f us  hand %9.3f us  ratio %.3f%s\n"
                   "  median: kernel %9.3f us  hand %9.3f us  ratio %.3f%s\n",
                   kSnakeRatioTarget,
                   k->second.aggregated ? ", min and median of the repetitions" : "",
                   k->second.min * 1e6, h->second.min * 1e6, rmin,
                   rmin <= kSnakeRatioTarget ? "" : "  ABOVE TARGET", k->second.median * 1e6,
                   h->second.median * 1e6, rmed, rmed <= kSnakeRatioTarget ? "" : "  ABOVE TARGET");
    }
    std::fflush(out);
  }

 private:
  using Timing = bench::MinMedian<double>;  // CPU seconds per step
  std::map<std::string, Timing> timings_;
};

}  // namespace
}  // namespace choreo

BENCHMARK(choreo::BM_ManySnakes)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(choreo::BM_PegField)->Arg(100)->Arg(100000)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK(choreo::BM_KernelSnake)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK(choreo::BM_HandLoopSnake)->Unit(benchmark::kMicrosecond)->MinTime(1.0);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  choreo::SnakeRatioReporter reporter(isatty(fileno(stdout))
                                          ? benchmark::ConsoleReporter::OO_Defaults
                                          : benchmark::ConsoleReporter::OO_Tabular);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
