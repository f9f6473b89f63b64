// Obstacle field of vertical cylinders for the spring-mesh snake: the pseudo-random fields of
// T. Stephas (1997) App. A, generated as a seeded Poisson-disk set (digest
// seeds/000-snake-spring-mesh.md §6.1 and §10 item 22), plus grid, peg-row (§9 test 14) and
// explicit layouts. The field registers its cylinders with the geometry service; simulators own
// the response.
#pragma once

#include <string>
#include <vector>

#include "choreo/sdk/environment.h"
#include "choreo/sdk/settings.h"

namespace choreo::obstacles {

struct Cylinder {
  double x = 0.0, y = 0.0, radius = 0.5;
};

/// The parameters of an obstacle field (Fields() names, bounds and docs; defaults are the
/// initialisers). Model units of the thesis.
struct FieldSettings {
  std::string layout = "random";  ///< random | grid | peg_row | list
  int count = 40;                 ///< cylinders to place (random)
  double radius_min = 0.5;        ///< smallest radius, or every radius (grid, peg_row)
  double radius_max = 1.5;        ///< largest radius (random)
  double gap = 3.0;               ///< least free distance between neighbours (random)
  glm::dvec2 region_min{-10.0, -20.0};
  glm::dvec2 region_max{60.0, 20.0};
  double pitch = 3.5;               ///< centre spacing (grid, peg_row)
  double row_start = -16.0;         ///< x of the first peg (peg_row)
  double row_end = 80.0;            ///< largest x of a peg (peg_row)
  double row_offset = 1.3;          ///< |y| of the pegs (peg_row)
  std::vector<glm::dvec3> centres;  ///< list layout; z ignored
  std::vector<double> radii{0.5};   ///< list layout: one for all, or one per centre
  double height = 2.0;              ///< above the floor
  sdk::ObjectRef clear_of;          ///< a creature whose start pose stays clear (optional)
  double clearance = 0.0;           ///< extra free distance kept around that pose

  /// The field table of the `field` factory.
  static sdk::FieldList<FieldSettings> Fields();
};

class Field final : public sdk::Environment {
 public:
  using Settings = FieldSettings;
  /// Checks the rules across parameters (radius_min <= radius_max, one radius or one per centre,
  /// explicit cylinders clear of the start pose).
  Field(const FieldSettings& settings, sdk::Host& host);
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
