// Objects made outside a world, with a Host of their own.
#include "choreo/core/detached.h"

#include "choreo/core/log.h"
#include "choreo/core/schema_json.h"
#include "choreo/core/param_validation.h"
#include "choreo/sdk/bvh.h"
#include "choreo/sdk/motion_filter.h"
#include "choreo/sdk/renderer.h"
#include "geometry_service.h"
#include "mjcf_import.h"

namespace choreo::core {

namespace {

// services for an object that lives outside any world
class DetachedHost final : public sdk::Host {
 public:
  explicit DetachedHost(std::string name) : name_(std::move(name)) {}
  void Log(sdk::LogLevel level, std::string_view message) override {
    core::Log(level, "'" + name_ + "': " + std::string(message));
  }
  sdk::GeometryService& Geometry() override { return geometry_; }
  uint64_t Seed() const override { return 0; }
  const std::string& Name() const override { return name_; }
  sdk::Object* Lookup(const sdk::ObjectRef&) override { return nullptr; }
  glm::dvec3 Gravity() const override { return {0.0, 0.0, -9.81}; }
  double TimeStep() const override { return 0.0; }
  sdk::Status ImportCharacter(std::string_view path, sdk::CharacterModel& out) override {
    return ImportMjcf(path, out);
  }

 private:
  BruteForceGeometry geometry_;
  std::string name_;
};

}  // namespace

sdk::Result<sdk::CharacterModel> LoadCharacterDetached(const std::string& model) {
  DetachedHost host("character loader");
  return sdk::LoadCharacter(host, model);
}

sdk::Result<std::unique_ptr<DetachedObject>> DetachedObject::Create(
    const FactoryInfo& factory, const std::map<std::string, sdk::Value>& params,
    const std::string& name) {
  std::unique_ptr<DetachedObject> d(new DetachedObject());
  d->factory_ = &factory;
  std::vector<std::string> problems;
  d->params_ = ValidateParams(factory.factory->params, factory.factory->param_count, params, problems);
  const std::string who = "'" + name + "' (" + factory.id + ", plugin " + factory.plugin_version + ")";
  if (!problems.empty()) {
    std::string msg = who + ":";
    for (const std::string& p : problems) msg += "\n  " + p;
    return sdk::Status::Error(msg);
  }
  d->host_ = std::make_unique<DetachedHost>(name);
  ChoreoCreateArgs args{sizeof(ChoreoCreateArgs), &d->params_, d->host_.get(), name.c_str()};
  ChoreoStatus status{};
  void* made = factory.factory->create(&args, &status);
  if (!made || status.code != 0) {
    if (made) factory.factory->destroy(made);
    return sdk::Status::Error(who + ": create failed: " + status.message);
  }
  d->object_ = static_cast<sdk::Object*>(made);
  return d;
}

DetachedObject::~DetachedObject() {
  if (object_) factory_->factory->destroy(object_);
}

HostFilterContext::HostFilterContext(std::function<void(const FilterProgress&)> on_progress,
                                     std::function<bool()> cancelled)
    : on_progress_(std::move(on_progress)),
      cancelled_(std::move(cancelled)),
      start_(std::chrono::steady_clock::now()) {}

void HostFilterContext::Progress(double fraction, int iteration, double residual) {
  if (!on_progress_) return;
  FilterProgress p;
  p.fraction = fraction;
  p.iteration = iteration;
  p.residual = residual;
  p.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (fraction > 0.0 && fraction <= 1.0) p.remaining = p.elapsed * (1.0 - fraction) / fraction;
  on_progress_(p);
}

bool HostFilterContext::Cancelled() const {
  if (!cancel_seen_ && cancelled_ && cancelled_()) cancel_seen_ = true;
  return cancel_seen_;
}

sdk::Result<sdk::Motion> RunFilter(const std::string& type_id, const sdk::Motion& input,
                                   const std::map<std::string, sdk::Value>& params,
                                   HostFilterContext& context) {
  PluginRegistry& registry = PluginRegistry::Global();
  auto factory = registry.Find(type_id);
  if (!factory.ok()) return factory.status();
  if (factory.value()->factory->kind != CHOREO_KIND_MOTION_FILTER) {
    std::string filters;
    for (const FactoryInfo* f : registry.Factories()) {
      if (f->factory->kind == CHOREO_KIND_MOTION_FILTER) filters += (filters.empty() ? "" : ", ") + f->id;
    }
    const std::string kind = KindName(factory.value()->factory->kind);
    const char* article = kind.find_first_of("aeiou") == 0 ? "an " : "a ";
    return sdk::Status::Error("'" + type_id + "' is " + article + kind +
                              ", not a motion filter; the motion filters are: " +
                              (filters.empty() ? "(none loaded)" : filters));
  }
  if (sdk::Status s = input.Check(); !s.ok()) return sdk::Status::Error(type_id + ": " + s.message());
  auto made = DetachedObject::Create(*factory.value(), params, type_id);
  if (!made.ok()) return made.status();
  sdk::MotionFilter* filter = made.value()->as<sdk::MotionFilter>();
  sdk::Result<sdk::Motion> out = sdk::Status::Error("");
  try {
    out = filter->Apply(input, context);
  } catch (const std::exception& e) {
    return sdk::Status::Error(type_id + ": the filter threw an exception: " + e.what());
  } catch (...) {
    return sdk::Status::Error(type_id + ": the filter threw an exception that is not a std::exception");
  }
  if (!out.ok()) return sdk::Status::Error(type_id + ": " + out.status().message());
  if (sdk::Status s = out.value().Check(); !s.ok()) {
    return sdk::Status::Error(type_id + " returned a malformed motion: " + s.message());
  }
  if (context.cancel_seen()) context.report.best_so_far = true;
  return out;
}

template <>
sdk::Renderer* DetachedObject::as<sdk::Renderer>() const {
  return kind() == CHOREO_KIND_RENDERER ? static_cast<sdk::Renderer*>(object_) : nullptr;
}
template <>
sdk::MotionFilter* DetachedObject::as<sdk::MotionFilter>() const {
  return kind() == CHOREO_KIND_MOTION_FILTER ? static_cast<sdk::MotionFilter*>(object_) : nullptr;
}

}  // namespace choreo::core
