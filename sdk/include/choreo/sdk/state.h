// State layouts, state views, command slots, probes and actions (DESIGN.md §3 "State", "Commands").
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "choreo/sdk/assert.h"
#include "choreo/sdk/status.h"

namespace choreo::sdk {

/// How many reals an object keeps in the world state. Simulators use q (configuration, nq), v
/// (velocity, nv) and aux; controllers and environments use aux only. The world owns the storage:
/// sizes are read at prepare time and after explicit edits, never mid-step.
struct StateLayout {
  int32_t nq = 0;
  int32_t nv = 0;
  int32_t naux = 0;
};

/// Mutable view of one object's state; valid for the duration of one call.
struct StateView {
  std::span<double> q;
  std::span<double> v;
  std::span<double> aux;
};

/// Read-only view of one object's state; valid for the duration of one call.
struct ConstStateView {
  std::span<const double> q;
  std::span<const double> v;
  std::span<const double> aux;
  ConstStateView() = default;
  ConstStateView(std::span<const double> q_, std::span<const double> v_,
                 std::span<const double> aux_)
      : q(q_), v(v_), aux(aux_) {}
  ConstStateView(const StateView& s) : q(s.q), v(s.v), aux(s.aux) {}  // NOLINT: view narrowing
};

/// A named block of command reals a simulator reads each step (rest-length scales, torques,
/// kinematic targets). Commands are held between control steps and saved in snapshots.
struct CommandSlot {
  std::string name;
  int32_t size = 1;
  /// Several controllers may write an additive slot; the world zeroes it before the control phase
  /// and each writer adds. A non-additive slot has exactly one writer and keeps its last value.
  bool additive = false;
  /// The value the slot starts with (and that a non-additive slot keeps when nobody writes it).
  double initial = 0.0;
  std::string doc;
};

/// A command slot a controller bound in Prepare (PrepareContext::BindCommand): its place in the
/// CommandView the controller's Compute receives. It carries no world index and no offset, so a
/// controller can reach no command but the ones it bound.
struct CommandBinding {
  static constexpr uint32_t kUnbound = 0xffffffffu;
  uint32_t slot = kUnbound;  ///< index into the binder's CommandView, in bind order
  int32_t size = 0;          ///< reals in the slot
  /// True once BindCommand filled it.
  bool bound() const { return slot != kUnbound; }
};

/// One bound slot as a CommandView holds it.
struct BoundCommand {
  std::span<double> values;  ///< the slot's reals in the target's command array
  std::string_view slot;     ///< the slot's name ("torque")
  std::string_view target;   ///< the scene name of the simulator it belongs to
};

/// The command slots one controller bound, in bind order; valid for one Compute call. Reads and
/// writes touch only those slots. Additive slots start the step at zero and each writer adds.
class CommandView {
 public:
  CommandView() = default;
  explicit CommandView(std::span<const BoundCommand> slots) : slots_(slots) {}
  /// The reals of a slot this controller bound.
  std::span<double> operator[](const CommandBinding& binding) const {
    CHOREO_ASSERT(binding.slot < slots_.size(), "CommandView: the binding is not one of this "
                                                "controller's (bind it in Prepare)");
    return slots_[binding.slot].values;
  }
  /// The reals of the bound slot called `slot` (of `target` when given); asserts when this
  /// controller bound no such slot. A linear search: prefer a CommandBinding in Compute.
  std::span<double> Slot(std::string_view slot, std::string_view target = {}) const {
    for (const BoundCommand& b : slots_) {
      if (b.slot == slot && (target.empty() || b.target == target)) return b.values;
    }
    CHOREO_ASSERT(false, "CommandView::Slot: this controller bound no slot of that name");
    return {};
  }
  /// Number of bound slots.
  size_t size() const { return slots_.size(); }
  /// The bound slots, in bind order.
  std::span<const BoundCommand> slots() const { return slots_; }

 private:
  std::span<const BoundCommand> slots_;
};

/// An array returned by a probe: row-major data with its shape ({} for a scalar, {3}, {N, 3}).
struct ProbeValue {
  std::vector<double> data;
  std::vector<int64_t> shape;
};

/// A read-only, named measurement of an object (`positions`, `center_of_mass`, ...). `read` must
/// not change the object; it may be called from Python at any time between steps.
struct Probe {
  std::string name;
  std::string doc;
  std::function<void(ConstStateView state, ProbeValue& out)> read;
  /// Recorded by `World.record` each sample (the shape must stay fixed over a run).
  bool recorded = false;
};

/// A named edit of an object's state between steps (`set_q`, `place_cube`, ...). `args` are the
/// reals the caller passed; returning an error leaves the state as it was.
struct Action {
  std::string name;
  std::string doc;
  std::function<Status(StateView state, std::span<const double> args)> apply;
};

/// What an object adds to its probes and actions (the kernel adds the common ones first).
struct Interface {
  std::vector<Probe> probes;
  std::vector<Action> actions;
};

}  // namespace choreo::sdk
