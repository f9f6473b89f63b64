// Obstacle field of vertical cylinders for the spring-mesh snake: the pseudo-random fields of
// T. Stephas (1997) App. A, generated as a seeded Poisson-disk set (digest
// seeds/000-snake-spring-mesh.md §6.1 and §10 item 22), plus grid, peg-row (§9 test 14) and
// explicit layouts. The field registers its cylinders with the geometry service; simulators own
// the response.
#pragma once

#include <vector>

#include "choreo/sdk/environment.h"

namespace choreo::obstacles {

struct Cylinder {
  double x = 0.0, y = 0.0, radius = 0.5;
};

class Field final : public sdk::Environment {
 public:
  Field(const sdk::Params& params, sdk::Host& host);
  ~Field() override;

  void Draw(sdk::ConstStateView state, sdk::DrawList& out) const override;
  void DescribeInterface(sdk::Interface& out) override;
  const std::vector<Cylinder>& cylinders() const { return cylinders_; }

 private:
  sdk::Host* host_;
  double height_;
  std::vector<Cylinder> cylinders_;
  std::vector<sdk::ShapeId> shapes_;
};

}  // namespace choreo::obstacles
