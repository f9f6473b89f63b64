// The world: holds the objects of a scene and their state in flat world-owned arrays, and steps
// them in the fixed order of DESIGN.md §4. Its parts live in one file each:
//   world_impl.h        the bookkeeping (entries, World::Impl) shared by the files below
//   world_build.cc      validation, creation, layout, Prepare, controller waves
//   world_step.cc       the phases of a step, read rules, the guard, frames, runs
//   world_access.cc     objects, probes, actions, parameters, drawing, step reports
//   world_recording.cc  recording
//   world_snapshot.cc   snapshots and the state hash
//   object_host.cc      the services and the checked state access each object gets
#include "choreo/core/world.h"

#include "world_impl.h"

namespace choreo::core {

std::string SourceLocation::Prefix() const {
  if (file.empty()) return "";
  return file + ":" + std::to_string(line) + ": ";
}

// ---- World ----

World::World() : impl_(std::make_unique<Impl>()) {}

World::~World() {
  impl_->recorder.reset();
  impl_->DestroyAll();
}

}  // namespace choreo::core
