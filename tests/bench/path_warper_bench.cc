// The path warper's interactive loop on the digest's lantern-sized clip (003 §5, §7 test 15): a
// generated forward walk of 550 frames at 30 Hz with a 2 s stride, so 18 steps (one a second, as
// the paper's search motion), duty 0.55, one core.
//
// BM_DragAndReapply: one drag event, the least-squares drag of a curve point (DragPath) and the
// motion put back onto the new path in exact arc-length mode (PathWarper::Apply: arc-length
// table, Newton inversion, Eq. 1 on every frame). Aim ≤ 1 ms; the paper's 30 Hz (33 ms) is the
// least acceptable.
// BM_Cleanup: recipe step 5 after an edit, the plant targets (PlantTargets) and the footplant
// cleanup (PFIK+F, choreo::path_warper::Cleanup), of the walk re-pathed onto a circle of R = 3 m
// in arc-length mode: 3,756 scalar constraints (the paper's "over 3700"). Aim ≤ 5 ms; the paper's
// 5 Hz (200 ms) is the least acceptable. BM_CleanupPerFrameIk times the negative control (targets
// and per-frame IK alone) on the same input, BM_PlantTargets the targets alone (its counter
// max_target_error_m: the error before cleanup).
//
// Each checks its result after timing (the drag's pin residual, the cleanup's worst target
// error) and reports it as a counter. Run with --benchmark_repetitions=10 for medians with min
// and max.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "bench_support.h"
#include "choreo/sdk/path.h"
#include "choreo/sdk/walk_generator.h"
#include "cleanup.h"

namespace choreo {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Setup {
  sdk::Motion motion;
  sdk::PathWarper warper;
  size_t steps = 0;
};

const Setup& GetSetup() {
  static const Setup setup = [] {
    // the lantern-sized walk: 550 frames at 30 Hz, one step a second; duty 0.55 plants 1.1
    // feet a frame on average, the paper's 6.7 scalar constraints a frame (digest §4.3)
    sdk::WalkOptions o;
    o.fps = 30.0;
    o.duration = 550.0 / 30.0;  // the generator makes round(duration·fps) frames
    o.cycle = 2.0;
    o.duty = 0.55;
    sdk::Walk walk = sdk::GenerateWalk(sdk::WalkVariant::kForward, o).value();
    sdk::PathWarper warper = sdk::PathWarper::Fit(walk.motion).value();
    // steps: the feet that land during the clip (both stand at its first frame)
    size_t steps = 0;
    for (const sdk::Footprint& f : walk.footprints) steps += f.first > 0 ? 1 : 0;
    return Setup{walk.motion, std::move(warper), steps};
  }();
  return setup;
}

// the edit a user's drag makes: the curve point a third of the way along pulled sideways, a
// little further on every event
struct Drag {
  double u = 0.0;
  Eigen::Vector2d start, side;
};

Drag MakeDrag(const sdk::PathCurve& path) {
  Drag d;
  d.u = path.Domain() / 3.0;
  d.start = path.Point(d.u);
  const Eigen::Vector2d t = path.Derivative(d.u).normalized();
  d.side = {-t.y(), t.x()};
  return d;
}

void BM_DragAndReapply(benchmark::State& state) {
  const Setup& s = GetSetup();
  const sdk::PathCurve& initial = s.warper.initial_path();
  const Drag drag = MakeDrag(initial);
  sdk::PathWarpOptions options;
  options.timing = sdk::PathWarpOptions::Timing::kArcLength;
  int event = 0;
  for (auto _ : state) {
    const double offset = 0.01 * (1 + event % 100);  // m: 1 cm to 1 m over 100 events
    sdk::Result<sdk::PathCurve> dragged =
        sdk::DragPath(initial, {{drag.u, drag.start + offset * drag.side}});
    sdk::Result<sdk::PathWarpResult> r = s.warper.Apply(dragged.value(), options);
    benchmark::DoNotOptimize(r.value().motion.q.data());
    ++event;
  }
  // checked after timing: the pin lands on its goal, and every frame was put on the new path
  const Eigen::Vector2d goal = drag.start + 0.5 * drag.side;
  const sdk::PathCurve dragged = sdk::DragPath(initial, {{drag.u, goal}}).value();
  const sdk::PathWarpResult r = s.warper.Apply(dragged, options).value();
  state.counters["frames"] = static_cast<double>(r.motion.frame_count());
  state.counters["steps"] = static_cast<double>(s.steps);
  state.counters["pin_residual_m"] = (dragged.Point(drag.u) - goal).norm();
  state.counters["constraints"] = 0;
  state.counters["max_target_error_m"] = 0;
  if (r.motion.frame_count() != 550) state.SkipWithError("the walk is not 550 frames");
}

struct CleanupCase {
  sdk::Motion edited;
  std::vector<sdk::PathTransform> transforms;     // A_i of the edit
  std::vector<sdk::PlantConstraint> constraints;  // found once, when the motion is loaded
  std::vector<sdk::PlantTarget> targets;
  int scalars = 0;
  double error_before = 0.0;
};

// digest test 13 (a) on the lantern-sized walk: onto a circle of R = 3 m from the fitted path's
// start, turning left, in exact arc-length mode; targets from each plant's middle frame
const CleanupCase& GetCleanupCase() {
  static const CleanupCase c = [] {
    const Setup& s = GetSetup();
    const sdk::PathFrames& f0 = s.warper.initial_frames();
    const sdk::PathCurve circle =
        sdk::PathCurve::Arc(f0.point[0], f0.heading[0], 3.0, 2 * kPi).value();
    sdk::PathWarpOptions options;
    options.timing = sdk::PathWarpOptions::Timing::kArcLength;
    sdk::PathWarpResult r = s.warper.Apply(circle, options).value();
    CleanupCase out;
    out.constraints = sdk::PlantConstraints(s.motion).value();
    out.targets = sdk::PlantTargets(s.motion, r.transforms, out.constraints).value();
    for (const sdk::PlantTarget& t : out.targets) {
      out.scalars += 3 * (t.constraint.last - t.constraint.first + 1);
    }
    path_warper::CleanupReport before;
    path_warper::MeasureTargets(r.motion, out.targets, before);
    out.error_before = before.max_target_error;
    out.edited = std::move(r.motion);
    out.transforms = std::move(r.transforms);
    return out;
  }();
  return c;
}

void RunCleanup(benchmark::State& state, path_warper::CleanupMethod method) {
  const CleanupCase& c = GetCleanupCase();
  path_warper::CleanupOptions options;
  options.method = method;
  // recipe step 5 after each edit: the targets move with the path, then the cleanup
  for (auto _ : state) {
    sdk::Result<std::vector<sdk::PlantTarget>> targets =
        sdk::PlantTargets(GetSetup().motion, c.transforms, c.constraints);
    path_warper::CleanupReport report;
    sdk::Result<sdk::Motion> out = path_warper::Cleanup(c.edited, targets.value(), options, report);
    benchmark::DoNotOptimize(out.value().q.data());
  }
  path_warper::CleanupReport report;
  const sdk::Motion out = path_warper::Cleanup(c.edited, c.targets, options, report).value();
  state.counters["frames"] = static_cast<double>(out.frame_count());
  state.counters["steps"] = static_cast<double>(GetSetup().steps);
  state.counters["pin_residual_m"] = 0;
  state.counters["constraints"] = c.scalars;
  state.counters["max_target_error_m"] = report.max_target_error;
  // a cleanup that did nothing would time nothing: the edit must have moved the feet
  if (c.error_before < 1e-2) state.SkipWithError("the circle edit left the plants in place");
}

// the targets alone: one FK pass per constrained point and frame
void BM_PlantTargets(benchmark::State& state) {
  const CleanupCase& c = GetCleanupCase();
  for (auto _ : state) {
    sdk::Result<std::vector<sdk::PlantTarget>> targets =
        sdk::PlantTargets(GetSetup().motion, c.transforms, c.constraints);
    benchmark::DoNotOptimize(targets.value().data());
  }
  state.counters["frames"] = static_cast<double>(c.edited.frame_count());
  state.counters["steps"] = static_cast<double>(GetSetup().steps);
  state.counters["pin_residual_m"] = 0;
  state.counters["constraints"] = c.scalars;
  state.counters["max_target_error_m"] = c.error_before;
}

void BM_Cleanup(benchmark::State& state) {
  RunCleanup(state, path_warper::CleanupMethod::kPfikFilter);
}

void BM_CleanupPerFrameIk(benchmark::State& state) {
  RunCleanup(state, path_warper::CleanupMethod::kPerFrameIk);
}

}  // namespace
}  // namespace choreo

BENCHMARK(choreo::BM_DragAndReapply)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.5)
    ->ComputeStatistics("min", choreo::bench::MinOf)
    ->ComputeStatistics("max", choreo::bench::MaxOf);
BENCHMARK(choreo::BM_PlantTargets)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.5)
    ->ComputeStatistics("min", choreo::bench::MinOf)
    ->ComputeStatistics("max", choreo::bench::MaxOf);
BENCHMARK(choreo::BM_Cleanup)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.5)
    ->ComputeStatistics("min", choreo::bench::MinOf)
    ->ComputeStatistics("max", choreo::bench::MaxOf);
BENCHMARK(choreo::BM_CleanupPerFrameIk)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.5)
    ->ComputeStatistics("min", choreo::bench::MinOf)
    ->ComputeStatistics("max", choreo::bench::MaxOf);

BENCHMARK_MAIN();
