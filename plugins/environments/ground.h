// The ground plane every world gets by default (World(ground=None) removes it).
#pragma once

#include "choreo/sdk/environment.h"

namespace choreo::environments {

class Ground final : public sdk::Environment {
 public:
  Ground(const sdk::Params& params, sdk::Host& host);
  void Draw(sdk::ConstStateView state, sdk::DrawList& out) const override;

 private:
  sdk::Shape plane_;
  double extent_;
};

}  // namespace choreo::environments
