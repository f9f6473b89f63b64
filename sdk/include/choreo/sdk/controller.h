// sdk::Controller: reads state each step and writes command slots of its target.
#pragma once

#include "choreo/sdk/object.h"

namespace choreo::sdk {

/// A controller binds to command slots in Prepare (PrepareContext::BindCommand) and writes them in
/// Compute. Controllers run one after another, in scene order, before the simulators step.
class CHOREO_SDK_API Controller : public Object {
 public:
  ~Controller() override;
  /// Writes commands for one step through ctx.world->CommandsOf(). `state` is this controller's own
  /// aux state (held values). Must not allocate.
  virtual void Compute(const StepContext& ctx, StateView state) = 0;
};

}  // namespace choreo::sdk
