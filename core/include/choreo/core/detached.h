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

#include <chrono>
#include <functional>

#include "choreo/sdk/motion_filter.h"

namespace choreo::core {

/// A filter's progress as the host shows it.
struct FilterProgress {
  double fraction = -1.0;  ///< done, in [0, 1]; negative when the filter cannot tell
  int iteration = 0;
  double residual = 0.0;
  double elapsed = 0.0;     ///< s since Apply began
  double remaining = -1.0;  ///< s left, estimated from the fraction; negative when unknown
};

/// The host's FilterContext: times the run, estimates the time left and asks `cancelled` (Ctrl-C
/// in the CLI, KeyboardInterrupt in Python) whether to stop.
class HostFilterContext final : public sdk::FilterContext {
 public:
  HostFilterContext(std::function<void(const FilterProgress&)> on_progress,
                    std::function<bool()> cancelled);
  void Progress(double fraction, int iteration, double residual) override;
  bool Cancelled() const override;
  /// True once `cancelled` said so (it is asked no more after that).
  bool cancel_seen() const { return cancel_seen_; }

 private:
  std::function<void(const FilterProgress&)> on_progress_;
  std::function<bool()> cancelled_;
  std::chrono::steady_clock::time_point start_;
  mutable bool cancel_seen_ = false;
};

/// Runs the motion filter `type_id` on `input` with `params` (validated like a world object's,
/// every problem at once): the error names the filter and the bad parameters, a type id that is
/// not a motion filter (listing the filters there are), an input that fails Motion::Check, an
/// exception the filter threw, or an output that fails Motion::Check. A run stopped through the
/// context keeps the filter's result with report.best_so_far set.
sdk::Result<sdk::Motion> RunFilter(const std::string& type_id, const sdk::Motion& input,
                                   const std::map<std::string, sdk::Value>& params,
                                   HostFilterContext& context);

}  // namespace choreo::core

namespace choreo::core {
template <>
sdk::Renderer* DetachedObject::as<sdk::Renderer>() const;
template <>
sdk::MotionFilter* DetachedObject::as<sdk::MotionFilter>() const;
}  // namespace choreo::core
