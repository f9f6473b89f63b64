// ObjectHost (the services one object reaches the kernel through) and ObjectAccess (its checked
// view of other objects' state during a step).
#include "world_impl.h"

namespace choreo::core {

// ---- ObjectHost ----

void ObjectHost::Log(sdk::LogLevel level, std::string_view message) {
  std::string line = "'" + world_->entries[index_].name + "': " + std::string(message);
  if (level >= sdk::LogLevel::kWarning) {
    world_->Warn(line);
  } else {
    core::Log(level, line);
  }
}
sdk::GeometryService& ObjectHost::Geometry() { return geometry_; }
uint64_t ObjectHost::Seed() const {
  const std::string& name = world_->entries[index_].name;
  return Fnv1a(name.data(), name.size(), world_->settings.seed ^ 0xcbf29ce484222325ull);
}
const std::string& ObjectHost::Name() const { return world_->entries[index_].name; }
sdk::Object* ObjectHost::Lookup(const sdk::ObjectRef& ref) {
  auto i = world_->ResolveRef(ref);
  return i.ok() ? world_->entries[i.value()].owned.object : nullptr;
}
glm::dvec3 ObjectHost::Gravity() const { return world_->settings.gravity; }
double ObjectHost::TimeStep() const { return world_->settings.dt; }

// ---- ObjectAccess ----

sdk::ConstStateView ObjectAccess::StateOf(uint32_t index) const {
  if (world_->CheckRead(self_, index)) return world_->StateOf(index);
  const sdk::StateLayout& l = world_->entries[index].layout;
  const double* z = world_->zeros.data();
  return {std::span<const double>(z, l.nq), std::span<const double>(z, l.nv),
          std::span<const double>(z, l.naux)};
}

}  // namespace choreo::core
