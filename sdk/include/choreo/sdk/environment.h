// sdk::Environment: world geometry, static or edited at run time.
#pragma once

#include "choreo/sdk/object.h"

namespace choreo::sdk {

/// An environment registers its shapes with the geometry service (in create or Prepare) and draws
/// itself. Edits requested between steps land in ApplyEdits, the first phase of every step.
class CHOREO_SDK_API Environment : public Object {
 public:
  ~Environment() override;
  /// Applies pending edits (a cube placed at run time lands here). Default: nothing.
  virtual void ApplyEdits(const StepContext& ctx, StateView state) { (void)ctx, (void)state; }
};

}  // namespace choreo::sdk
