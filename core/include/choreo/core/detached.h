// Objects made outside a world: renderers and motion filters, which the host app and the
// conformance kit create from a factory with validated parameters and a world-less Host.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "choreo/core/plugin_registry.h"
#include "choreo/sdk/character.h"
#include "choreo/sdk/object.h"
#include "choreo/sdk/params.h"

namespace choreo::core {

/// sdk::LoadCharacter outside a world (a built-in name, a .bvh or an MJCF file), for tools such
/// as BVH export that need a character without simulating it.
sdk::Result<sdk::CharacterModel> LoadCharacterDetached(const std::string& model);

class DetachedObject {
 public:
  /// Validates `params` against the factory's schema (every problem at once, naming `name`) and
  /// creates the object. The error names the factory, the object and each bad parameter.
  static sdk::Result<std::unique_ptr<DetachedObject>> Create(
      const FactoryInfo& factory, const std::map<std::string, sdk::Value>& params,
      const std::string& name);
  ~DetachedObject();
  DetachedObject(const DetachedObject&) = delete;
  DetachedObject& operator=(const DetachedObject&) = delete;

  sdk::Object* object() const { return object_; }
  ChoreoKind kind() const { return factory_->factory->kind; }
  const FactoryInfo& factory() const { return *factory_; }
  /// The object as its kind's interface (T = sdk::Renderer, sdk::MotionFilter); nullptr when the
  /// kind differs.
  template <class T>
  T* as() const;

 private:
  DetachedObject() = default;
  const FactoryInfo* factory_ = nullptr;
  sdk::Object* object_ = nullptr;
  std::unique_ptr<sdk::Host> host_;
  sdk::Params params_;
};

}  // namespace choreo::core

namespace choreo::sdk {
class Renderer;
class MotionFilter;
}  // namespace choreo::sdk

namespace choreo::core {
template <>
sdk::Renderer* DetachedObject::as<sdk::Renderer>() const;
template <>
sdk::MotionFilter* DetachedObject::as<sdk::MotionFilter>() const;
}  // namespace choreo::core
