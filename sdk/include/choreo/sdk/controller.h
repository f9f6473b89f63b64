// sdk::Controller: reads state each step and writes command slots of its target.
#pragma once

#include "choreo/sdk/object.h"

namespace choreo::sdk {

/// A controller binds to command slots in Prepare (PrepareContext::BindCommand) and writes them in
/// Compute. Controllers that share no target and read no other controller's state run in
/// parallel on the world's threads; the others run in scene order (docs/architecture.md
/// "Threads"). Either way the result is the same as running them one after another in scene
/// order.
class CHOREO_SDK_API Controller : public Object {
 public:
  ~Controller() override;
  /// Writes commands for one step. `state` is this controller's own aux state (held values);
  /// `commands` holds exactly the slots it bound, indexed by their CommandBinding. Other objects'
  /// state is read through ctx.world. Called from worker threads; must not allocate.
  virtual void Compute(const StepContext& ctx, StateView state, CommandView commands) = 0;
};

}  // namespace choreo::sdk
