// Inverse kinematics on the built-in human, per frame of a smooth two-second foot trajectory at
// 120 Hz (each foot circles forward and up by up to 8 cm and 4 cm from a knees-bent stance).
// BM_TwoBoneBothFeet solves both legs (hip ball, knee hinge, ankle) with the analytic two-bone
// solver (target ≤ 2 µs per frame); BM_DlsTwoFeet solves the same two ankle targets with the
// damped least-squares solver, root locked, warm-started from the previous frame's solution
// (target ≤ 50 µs per frame). Each reports the largest residual it left, checked by forward
// kinematics after timing. Run with --benchmark_repetitions for medians with min and max.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "bench_support.h"
#include "choreo/sdk/character.h"
#include "choreo/sdk/ik.h"
#include "choreo/sdk/kinematics.h"

namespace choreo {
namespace {

constexpr int kFrames = 240;
constexpr double kFps = 120.0;
constexpr double kPi = 3.14159265358979323846;

struct Scene {
  sdk::CharacterModel model;
  Eigen::VectorXd stance;
  int foot[2] = {0, 0};
  std::vector<Eigen::Vector3d> targets[2];  // per foot, per frame: the ankle
  Eigen::Vector3d pole[2];                  // in front of each knee
};

const Scene& GetScene() {
  static const Scene scene = [] {
    Scene s;
    s.model = sdk::BuiltinCharacter("human").value();
    s.stance = s.model.NeutralQ();
    const char* shanks[2] = {"shank_l", "shank_r"};
    const char* feet[2] = {"ankle_l_link", "ankle_r_link"};
    const char* thighs[2] = {"thigh_l", "thigh_r"};
    for (const char* shank : shanks) {
      s.stance[s.model.q_index[static_cast<size_t>(s.model.FindBody(shank))]] = 0.8;
    }
    sdk::Kinematics<double> kin;
    sdk::ForwardKinematics(s.model, s.stance.data(), kin);
    for (int f = 0; f < 2; ++f) {
      s.foot[f] = s.model.FindBody(feet[f]);
      const Eigen::Vector3d p0 = kin.body[static_cast<size_t>(s.foot[f])].p;
      const double sign = f == 0 ? 1.0 : -1.0;
      for (int k = 0; k < kFrames; ++k) {
        const double phase = 2.0 * kPi * k / kFps + (f == 0 ? 0.0 : kPi);
        s.targets[f].push_back(p0 + Eigen::Vector3d(0.08 * std::sin(phase), 0.01 * sign,
                                                    0.04 * (1.0 - std::cos(phase))));
      }
      s.pole[f] = kin.body[static_cast<size_t>(s.model.FindBody(thighs[f]))].p +
                  Eigen::Vector3d(1.0, 0.0, 0.0);
    }
    return s;
  }();
  return scene;
}

double FootError(const Scene& s, const Eigen::VectorXd& q, int frame) {
  sdk::Kinematics<double> kin;
  sdk::ForwardKinematics(s.model, q.data(), kin);
  double worst = 0.0;
  for (int f = 0; f < 2; ++f) {
    worst = std::max(worst, (kin.body[static_cast<size_t>(s.foot[f])].p -
                             s.targets[f][static_cast<size_t>(frame)])
                                .norm());
  }
  return worst;
}

void BM_TwoBoneBothFeet(benchmark::State& state) {
  const Scene& s = GetScene();
  sdk::TwoBoneChain chains[2] = {
      sdk::ResolveTwoBoneChain(s.model, "thigh_l", "shank_l", "ankle_l_link").value(),
      sdk::ResolveTwoBoneChain(s.model, "thigh_r", "shank_r", "ankle_r_link").value()};
  Eigen::VectorXd q = s.stance;
  int frame = 0;
  for (auto _ : state) {
    for (int f = 0; f < 2; ++f) {
      benchmark::DoNotOptimize(sdk::SolveTwoBone(
          s.model, chains[f], s.targets[f][static_cast<size_t>(frame)], s.pole[f], q.data()));
    }
    benchmark::ClobberMemory();
    frame = (frame + 1) % kFrames;
  }
  // checked outside the timing: every frame of the trajectory is met
  double worst = 0.0;
  for (int k = 0; k < kFrames; ++k) {
    for (int f = 0; f < 2; ++f) {
      sdk::SolveTwoBone(s.model, chains[f], s.targets[f][static_cast<size_t>(k)], s.pole[f],
                        q.data());
    }
    worst = std::max(worst, FootError(s, q, k));
  }
  state.counters["max_residual_m"] = worst;
  state.counters["lm_iterations"] = 0.0;  // closed form (the CSV needs every counter in each row)
  state.SetItemsProcessed(state.iterations());
}

void BM_DlsTwoFeet(benchmark::State& state) {
  const Scene& s = GetScene();
  std::vector<sdk::IkTarget> targets(2);
  targets[0].body = s.foot[0];
  targets[1].body = s.foot[1];
  const sdk::IkOptions options;
  sdk::IkWorkspace ws;
  Eigen::VectorXd q = s.stance;
  int frame = 0;
  int64_t iterations = 0;
  for (auto _ : state) {
    for (int f = 0; f < 2; ++f) targets[f].position = s.targets[f][static_cast<size_t>(frame)];
    const sdk::IkReport& rep = sdk::SolveIk(s.model, targets, options, q.data(), ws);
    iterations += rep.iterations;
    benchmark::ClobberMemory();
    frame = (frame + 1) % kFrames;
  }
  double worst = 0.0;
  for (int k = 0; k < kFrames; ++k) {
    for (int f = 0; f < 2; ++f) targets[f].position = s.targets[f][static_cast<size_t>(k)];
    sdk::SolveIk(s.model, targets, options, q.data(), ws);
    worst = std::max(worst, FootError(s, q, k));
  }
  state.counters["max_residual_m"] = worst;
  state.counters["lm_iterations"] = static_cast<double>(iterations) /
                                    static_cast<double>(std::max<int64_t>(1, state.iterations()));
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK(BM_TwoBoneBothFeet)
    ->Unit(benchmark::kMicrosecond)
    ->ComputeStatistics("min", bench::MinOf)
    ->ComputeStatistics("max", bench::MaxOf);
BENCHMARK(BM_DlsTwoFeet)
    ->Unit(benchmark::kMicrosecond)
    ->ComputeStatistics("min", bench::MinOf)
    ->ComputeStatistics("max", bench::MaxOf);

}  // namespace
}  // namespace choreo

BENCHMARK_MAIN();
