// Stepping a world: the phases of one step, the read rules between objects, the NaN guard, step
// reports, frames and runs.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "world_impl.h"

namespace choreo::core {

bool World::Impl::CheckRead(uint32_t reader, uint32_t index) {
  CHOREO_ASSERT(index < entries.size(), "StateOf: index out of range");
  if (index == reader || phase == Phase::kBetweenSteps) return true;
  const Entry& r = entries[reader];
  const Entry& t = entries[index];
  const ChoreoKind kind = t.kind();
  std::string rule;
  if (phase == Phase::kControllers && kind == CHOREO_KIND_CONTROLLER &&
      std::find(r.declared_reads.begin(), r.declared_reads.end(), index) ==
          r.declared_reads.end()) {
    rule =
        "controllers may read another controller's state only after declaring it with "
        "PrepareContext::IndexOf in Prepare, which orders the two";
  } else if (phase == Phase::kSimulators && kind == CHOREO_KIND_SIMULATOR) {
    rule = "simulators advance in parallel, so one may not read another's state during a step";
  }
  if (rule.empty()) return true;
  if (!step_errors[reader].empty()) return false;
  // only the reader's own thread writes its slot
  step_errors[reader] = std::string(KindName(r.kind())) + " " + r.Describe() +
                        " read the state of " + KindName(kind) + " " + t.Describe() + " at step " +
                        std::to_string(step) + ": " + rule +
                        " (docs/architecture.md, Threads); the run stopped";
  return false;
}

namespace {

// true when every |x| ≤ kExplosionBound (NaN fails). Branch-free over the high 32 bits of |x|, so
// the compiler vectorises it: positive doubles order like their bit patterns, and NaN and Inf sit
// above every finite bound.
bool AllWithinBound(std::span<const double> values) {
  uint64_t bound_bits;
  std::memcpy(&bound_bits, &kExplosionBound, 8);
  const uint32_t bound_hi = static_cast<uint32_t>(bound_bits >> 32);
  uint32_t bad = 0;
  for (double x : values) {
    uint64_t bits;
    std::memcpy(&bits, &x, 8);
    const uint32_t hi = static_cast<uint32_t>(bits >> 32) & 0x7fffffffu;
    bad |= hi > bound_hi;
  }
  return bad == 0;
}

}  // namespace

sdk::Status World::Impl::CheckFinite(const Entry& e) {
  auto scan = [&](std::span<const double> values, const char* what) -> sdk::Status {
    if (AllWithinBound(values)) return sdk::Status::Ok();
    // the slow path names the first bad value
    for (size_t k = 0; k < values.size(); ++k) {
      if (!std::isfinite(values[k]) || std::fabs(values[k]) > kExplosionBound) {
        std::ostringstream m;
        m.precision(17);
        m << "simulator " << e.Describe() << " produced "
          << (std::isfinite(values[k]) ? "an exploding" : "a non-finite") << " value at step "
          << step << " (t = " << time << " s): " << what << "[" << k << "] = " << values[k]
          << "; the run stopped and everything recorded up to step " << step
          << " is kept\nhint: reduce dt (now " << settings.dt
          << " s) or check the simulator's parameters";
        return sdk::Status::Error(m.str());
      }
    }
    return sdk::Status::Ok();
  };
  sdk::ConstStateView s = ConstView(e);
  sdk::Status ok = scan(s.q, "q");
  if (ok.ok()) ok = scan(s.v, "qdot");
  if (ok.ok()) ok = scan(s.aux, "aux");
  return ok;
}

// ---- the phases of one step (DESIGN.md §4), in the order of kPhases ----

// 1. environments apply pending edits, in scene order, on this thread
sdk::Status World::Impl::RunEnvironments(const sdk::StepContext& base) {
  phase = Phase::kBetweenSteps;
  for (uint32_t i : environments) {
    Entry& e = entries[i];
    sdk::StepContext ctx = base;
    ctx.host = e.host.get();
    ctx.world = e.access.get();
    sdk::Status ok = Guarded(
        [&] { return "environment " + e.Describe(); }, "ApplyEdits",
        [&] { static_cast<sdk::Environment*>(e.owned.object)->ApplyEdits(ctx, View(e)); }, step);
    if (!ok.ok()) return ok;
  }
  return sdk::Status::Ok();
}

// 2. controllers compute commands, wave by wave; inside a wave no two controllers share a target
// or read each other, so they run in parallel and the result is that of scene order
sdk::Status World::Impl::RunControllers(const sdk::StepContext& base) {
  // additive slots with a writer start from zero each step (an unbound one keeps its initial
  // value, so it need not be rewritten)
  for (uint32_t i : simulators) {
    Entry& e = entries[i];
    for (size_t s = 0; s < e.slots.size(); ++s) {
      if (e.slots[s].additive && !e.slot_writers[s].empty()) {
        std::fill_n(cmd.begin() + static_cast<long>(e.cmd_off + e.slot_offsets[s]), e.slots[s].size,
                    0.0);
      }
    }
  }
  phase = Phase::kControllers;
  for (const std::vector<uint32_t>& wave : controller_waves) {
    pool->ParallelFor(wave.size(), [&](size_t k) {
      Entry& e = entries[wave[k]];
      sdk::StepContext ctx = base;
      ctx.host = e.host.get();
      ctx.world = e.access.get();
      sdk::Status ok = Guarded(
          [&] { return "controller " + e.Describe(); }, "Compute",
          [&] {
            static_cast<sdk::Controller*>(e.owned.object)->Compute(ctx, View(e), e.commands());
          },
          step);
      if (!ok.ok()) step_errors[wave[k]] = ok.message();
    });
  }
  phase = Phase::kBetweenSteps;
  for (uint32_t i : controllers) {
    if (!step_errors[i].empty()) return TakeStepError(i);
  }
  return sdk::Status::Ok();
}

// 3. simulators advance, all in parallel, each by its own integrator instance, then project;
// 4. the guard scans each one's state on the same thread while it is in cache
sdk::Status World::Impl::RunSimulators(const sdk::StepContext& base) {
  phase = Phase::kSimulators;
  pool->ParallelFor(simulators.size(), [&](size_t k) { AdvanceSimulator(base, simulators[k]); });
  MergeStepReports();
  phase = Phase::kBetweenSteps;
  // the first simulator in scene order with a problem is the one reported, whatever the threads
  for (uint32_t i : simulators) {
    if (!step_errors[i].empty()) return TakeStepError(i);
  }
  return sdk::Status::Ok();
}

// one simulator's task of phase 3 (and its part of phase 4), on a worker thread
void World::Impl::AdvanceSimulator(const sdk::StepContext& base, uint32_t index) {
  Entry& e = entries[index];
  sdk::StepContext ctx = base;
  ctx.host = e.host.get();
  ctx.world = e.access.get();
  step_reports[index] = {};
  ctx.report = &step_reports[index];
  sdk::Simulator* sim = e.simulator();
  std::string integrator_error;
  sdk::Status ok = Guarded(
      [&] { return "simulator " + e.Describe(); }, "its step",
      [&] {
        sdk::StateView state = View(e);
        std::span<const double> commands = Commands(e);
        if (sim->SelfIntegrating()) {
          sim->Step(ctx, state, commands);
          return;
        }
        // the state before the step, for Project, copied only for simulators that read it
        thread_local std::vector<double> before;
        const bool keep_before = sim->NeedsStateBeforeStep();
        if (keep_before) {
          before.assign(state.q.begin(), state.q.end());
          before.insert(before.end(), state.v.begin(), state.v.end());
        }
        sdk::Status advanced = static_cast<sdk::Integrator*>(e.integrator.object)
                                   ->Advance(ctx, *sim, state, commands, settings.dt);
        if (!advanced.ok()) {
          integrator_error = advanced.message();
          return;
        }
        sdk::ConstStateView prior;
        if (keep_before) {
          prior = sdk::ConstStateView(
              std::span<const double>(before.data(), state.q.size()),
              std::span<const double>(before.data() + state.q.size(), state.v.size()), state.aux);
        }
        sim->Project(ctx, prior, state);
      },
      step);
  if (!ok.ok()) {
    step_errors[index] = ok.message();
    return;
  }
  if (!integrator_error.empty()) {
    step_errors[index] = "simulator " + e.Describe() + ": integrator: " + integrator_error;
    return;
  }
  // a read of another simulator recorded by CheckRead
  if (!step_errors[index].empty()) return;
  // the guard: a non-finite or exploding value stops the run
  sdk::Status finite = CheckFinite(e);
  if (!finite.ok()) step_errors[index] = finite.message();
}

// 5. time is a multiple of dt, never a running sum, so it does not drift over long runs;
// 6. the recorder samples at its rate
sdk::Status World::Impl::AdvanceTimeAndRecord(const sdk::StepContext&) {
  ++step;
  time = static_cast<double>(step) * settings.dt;
  if (recorder && step % recorder->every() == 0) return SampleRecording();
  return sdk::Status::Ok();
}

namespace {

// The step, phase by phase: each returns an error to stop the run there (docs/architecture.md §6).
using PhaseFn = sdk::Status (World::Impl::*)(const sdk::StepContext&);
constexpr PhaseFn kPhases[] = {
    &World::Impl::RunEnvironments,
    &World::Impl::RunControllers,
    &World::Impl::RunSimulators,
    &World::Impl::AdvanceTimeAndRecord,
};

}  // namespace

sdk::Status World::Impl::StepOnce() {
  sdk::StepContext base;
  base.time = time;
  base.dt = settings.dt;
  base.step = step;
  base.gravity = settings.gravity;
  for (PhaseFn run : kPhases) {
    sdk::Status ok = (this->*run)(base);
    if (!ok.ok()) return ok;
  }
  return sdk::Status::Ok();
}

void World::Impl::MergeStepReports() {
  for (uint32_t i : simulators) {
    const sdk::StepReport& r = step_reports[i];
    SimulatorReport& run = run_reports[i];
    ++run.steps;
    run.flags |= r.flags;
    run.newton_iterations += r.newton_iterations;
    run.max_residual = std::max(run.max_residual, r.max_residual);
    if (r.tolerance > 0.0) run.tolerance = r.tolerance;
    if (r.max_iterations > 0) run.max_iterations = r.max_iterations;
    run.last = r;
    if (!(r.flags & sdk::StepReport::kNotConverged)) continue;
    if (++run.not_converged_steps > 1) continue;
    // the first time per simulator: one line with what happened and what to change
    run.first_not_converged_step = step;
    run.first_not_converged_time = time;
    const Entry& e = entries[i];
    const std::string integ = e.integrator_id.empty() ? settings.integrator : e.integrator_id;
    char residual[32];
    std::snprintf(residual, sizeof(residual), "%.3g", r.max_residual);
    Warn("simulator " + e.Describe() + ": integrator " + integ + " did not converge at step " +
         std::to_string(step) + " (t = " + sdk::FormatValue(time) + " s): residual " + residual +
         " after " + std::to_string(r.newton_iterations) + " Newton iteration" +
         (r.newton_iterations == 1 ? "" : "s") + ", tolerance " + sdk::FormatValue(r.tolerance) +
         "; the step kept the last iterate\nhint: raise newton_iterations (now " +
         std::to_string(r.max_iterations) + "), loosen tolerance or lower dt (now " +
         sdk::FormatValue(settings.dt) +
         " s); this is logged once per simulator, "
         "step_report() counts every step");
  }
}

void World::Impl::MaybeFrame(World& self) {
  if (!frame_fn || time + 0.5 * settings.dt < next_frame_time) return;
  next_frame_time += frame_interval;
  // frames are a view of the world: a failing one is dropped, the simulation goes on
  sdk::Status ok = Guarded(
      "the frame callback", "a frame", [&] { return frame_fn(self); }, step);
  if (!ok.ok()) {
    frame_error = ok;
    frame_fn = nullptr;
    Warn("frames stopped at t = " + sdk::FormatValue(time) + " s: " + ok.message() +
         "; the simulation and its recording go on");
  }
}

sdk::Status World::Step(int64_t n) {
  sdk::Status ok = Prepare();
  if (!ok.ok()) return ok;
  if (!impl_->fault.empty()) return sdk::Status::Error(impl_->fault);
  impl_->MaybeFrame(*this);
  for (int64_t k = 0; k < n; ++k) {
    ok = impl_->StepOnce();
    if (!ok.ok()) {
      impl_->fault = ok.message();
      return ok;
    }
    impl_->MaybeFrame(*this);
  }
  return sdk::Status::Ok();
}

void World::SetFrameCallback(double interval, FrameFn fn) {
  impl_->frame_fn = std::move(fn);
  impl_->frame_interval = interval > 0.0 ? interval : impl_->settings.dt;
  impl_->next_frame_time = impl_->time;
  impl_->frame_error = sdk::Status::Ok();
}

const sdk::Status& World::frame_error() const { return impl_->frame_error; }
void World::SetView(View view) { impl_->view = std::move(view); }
const World::View& World::view() const { return impl_->view; }

sdk::Status World::RunUntil(double until, const ProgressFn& progress) {
  sdk::Status ok = Prepare();
  if (!ok.ok()) return ok;
  if (!std::isfinite(until)) {
    return sdk::Status::Error("run(until=" + sdk::FormatValue(until) + "): until must be finite");
  }
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last_report = start;
  Progress p;
  p.start_time = impl_->time;
  p.until = until;
  const double dt = impl_->settings.dt;
  // the number of steps is fixed up front so the end time does not depend on rounding drift
  const int64_t total =
      std::max<int64_t>(0, static_cast<int64_t>(std::llround((until - impl_->time) / dt)));
  impl_->MaybeFrame(*this);  // a run of no steps still shows its first frame
  for (int64_t k = 0; k < total; ++k) {
    ok = Step(1);
    if (!ok.ok()) break;
    if (progress && (k & 63) == 0) {
      auto now = Clock::now();
      if (now - last_report > std::chrono::milliseconds(250)) {
        last_report = now;
        p.time = impl_->time;
        p.steps = k + 1;
        p.wall_seconds = std::chrono::duration<double>(now - start).count();
        progress(p);
      }
    }
  }
  if (progress) {
    p.time = impl_->time;
    p.steps = total;
    p.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    p.finished = true;
    progress(p);
  }
  return ok;
}

}  // namespace choreo::core
