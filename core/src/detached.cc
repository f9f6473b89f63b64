// Objects made outside a world, with a Host of their own.
#include "choreo/core/detached.h"

#include "choreo/core/log.h"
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

template <>
sdk::Renderer* DetachedObject::as<sdk::Renderer>() const {
  return kind() == CHOREO_KIND_RENDERER ? static_cast<sdk::Renderer*>(object_) : nullptr;
}
template <>
sdk::MotionFilter* DetachedObject::as<sdk::MotionFilter>() const {
  return kind() == CHOREO_KIND_MOTION_FILTER ? static_cast<sdk::MotionFilter*>(object_) : nullptr;
}

}  // namespace choreo::core
