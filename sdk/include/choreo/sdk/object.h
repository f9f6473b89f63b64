// sdk::Object: what every plugin object, of any kind, can do.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <typeinfo>

#include "choreo/sdk/draw_list.h"
#include "choreo/sdk/export.h"
#include "choreo/sdk/host.h"
#include "choreo/sdk/params.h"
#include "choreo/sdk/state.h"
#include "choreo/sdk/status.h"
#include "choreo/sdk/step_report.h"

namespace choreo::sdk {

class Simulator;

/// Identifies an optional ability interface for Object::As<T>(). Each ability type declares
/// `static constexpr const char* kAbilityId = "choreo.ability.name";`.
using AbilityId = const char*;

/// The base of every optional ability interface (CharacterAbility, InteractiveViewer,
/// PickTarget, ...). Its type information lives once, in libchoreo_sdk.so, so Object::As<T>()
/// can check with dynamic_cast that an object handed back the interface it was asked for.
class CHOREO_SDK_API Ability {
 public:
  virtual ~Ability();
};

/// The message of Object::As<T>() when FindAbility(id) returned an interface of another type.
CHOREO_SDK_API std::string WrongAbilityMessage(AbilityId id, const Ability& found,
                                               const std::type_info& expected);

/// Passed to Prepare: the scene as built, and the binding of command slots.
class CHOREO_SDK_API PrepareContext {
 public:
  virtual ~PrepareContext();
  /// Binds the command slot `slot` of the simulator `target` for writing by the preparing
  /// controller (only controllers bind). The binding indexes the CommandView that the
  /// controller's Compute receives. Fails (naming target, slot and the other writer) when the
  /// slot is missing or already has a writer and is not additive.
  virtual Result<CommandBinding> BindCommand(const ObjectRef& target, std::string_view slot) = 0;
  /// The simulator an OBJECT parameter refers to, or an error naming what it is instead.
  virtual Result<Simulator*> SimulatorOf(const ObjectRef& ref) = 0;
  /// World index of the referenced object, for WorldAccess::StateOf during steps. Asking for it
  /// declares that the preparing object reads that object's state: when both are controllers,
  /// the world orders them (scene order) instead of running them in parallel. Reading another
  /// controller's state without this declaration stops the run with a message (DESIGN.md §4,
  /// docs/architecture.md "Threads").
  virtual Result<uint32_t> IndexOf(const ObjectRef& ref) = 0;
};

/// Read access to other objects' state during a step. Each object gets its own accessor, so the
/// world knows who reads what. Rules (docs/architecture.md "Threads"): in the controller phase a
/// controller may read simulators, environments, itself and the controllers it declared with
/// PrepareContext::IndexOf; in the simulator phase a simulator may read environments,
/// controllers and itself, never another simulator (they advance in parallel). A read outside
/// these rules returns zeros (not the live state another thread may be writing) and stops the run
/// after the phase with an error naming both objects.
class CHOREO_SDK_API WorldAccess {
 public:
  virtual ~WorldAccess();
  /// The state of the object at world index `index`; valid for the current call.
  virtual ConstStateView StateOf(uint32_t index) const = 0;
};

/// What every per-step call receives. Arguments are bundled so the ABI can grow.
struct StepContext {
  double time = 0.0;                  ///< simulated time at the start of the step, s
  double dt = 0.0;                    ///< the world step, s
  int64_t step = 0;                   ///< index of the step being taken
  glm::dvec3 gravity{0.0, 0.0, -9.81};  ///< m/s²
  Host* host = nullptr;               ///< the called object's services
  const WorldAccess* world = nullptr; ///< other objects' state (controllers, environments)
  /// Where integrators and self-integrating simulators report numerical trouble of this step
  /// (zeroed by the world before each step; written from this simulator's thread only). Null
  /// outside the simulator phase and when a caller (a test, a benchmark) does not collect it.
  StepReport* report = nullptr;
};

/// The base of every plugin object. Hooks are optional and defaulted.
class CHOREO_SDK_API Object {
 public:
  virtual ~Object();

  /// Reals this object keeps in the world state (saved with snapshots). Default: none.
  virtual StateLayout Layout() const { return {}; }
  /// Writes the initial state into world-owned storage (sized by Layout()). Default: zeros.
  virtual void InitState(StateView state) const { (void)state; }
  /// Called once after every object is created, in scene order. Bind command slots here. Return an
  /// error to refuse the scene.
  virtual Status Prepare(PrepareContext& scene) {
    (void)scene;
    return Status::Ok();
  }
  /// Called after World.restore (and after actions) so caches can be rebuilt from the state.
  virtual void OnRestore(ConstStateView state) { (void)state; }
  /// Adds object-specific probes and actions to `out`.
  virtual void DescribeInterface(Interface& out) { (void)out; }
  /// Applies a LIVE parameter between steps; the value is already validated against the schema.
  virtual Status SetLiveParam(std::string_view name, const Value& value) {
    (void)value;
    return Status::Error("parameter '" + std::string(name) + "' cannot change while running");
  }
  /// Describes this object for renderers. Called between steps; must not change the object.
  virtual void Draw(ConstStateView state, DrawList& out) const {
    (void)state;
    (void)out;
  }

  /// An optional ability (see AbilityId), or nullptr when absent. Throws sdk::Error when the
  /// object handed back an interface of another type for T's id (a plugin bug), so the caller
  /// gets a message instead of undefined behaviour.
  template <class T>
  T* As() {
    static_assert(std::is_base_of_v<Ability, T>, "abilities derive from sdk::Ability");
    Ability* found = FindAbility(T::kAbilityId);
    if (!found) return nullptr;
    T* typed = dynamic_cast<T*>(found);
    if (!typed) throw Error(WrongAbilityMessage(T::kAbilityId, *found, typeid(T)));
    return typed;
  }

 protected:
  /// Override to expose abilities: compare `id` (by string) and return the interface, e.g.
  /// `return static_cast<sdk::CharacterAbility*>(this);`.
  virtual Ability* FindAbility(std::string_view id) {
    (void)id;
    return nullptr;
  }
};

}  // namespace choreo::sdk
