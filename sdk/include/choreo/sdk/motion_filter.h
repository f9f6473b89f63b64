// sdk::MotionFilter: an offline operator, Motion (+ parameters) in, Motion out.
#pragma once

#include "choreo/sdk/motion.h"
#include "choreo/sdk/object.h"

namespace choreo::sdk {

/// Transforms a motion. Long filters report progress through Host::Log.
class CHOREO_SDK_API MotionFilter : public Object {
 public:
  ~MotionFilter() override;
  /// Returns the filtered motion, or an error explaining why the input cannot be processed.
  virtual Result<Motion> Apply(const Motion& input) = 0;
};

}  // namespace choreo::sdk
