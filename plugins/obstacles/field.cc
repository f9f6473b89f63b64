// Obstacle field (see field.h).
#include "field.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "choreo/sdk/simulator.h"

namespace choreo::obstacles {

namespace {

std::string Fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", x);
  return buf;
}

// the creature's start pose in the ground plane, from its own Layout/InitState
std::vector<glm::dvec3> StartPose(const sdk::ObjectRef& ref, sdk::Host& host) {
  if (ref.name.empty() && ref.index == sdk::ObjectRef::kUnresolved) return {};
  auto* sim = dynamic_cast<sdk::Simulator*>(host.Lookup(ref));
  if (!sim) {
    throw sdk::Error("parameter 'clear_of' = '" + ref.name +
                     "' is not a simulator created before this field; add the creature first");
  }
  const sdk::StateLayout layout = sim->Layout();
  std::vector<double> q(layout.nq), v(layout.nv), aux(layout.naux);
  sim->InitState({q, v, aux});
  std::vector<glm::dvec3> out;
  sim->Positions(sdk::ConstStateView(q, v, aux), out);
  return out;
}

bool Overlaps(const Cylinder& c, const std::vector<glm::dvec3>& pose, double clearance) {
  for (const glm::dvec3& p : pose) {
    if (std::hypot(p.x - c.x, p.y - c.y) < c.radius + clearance) return true;
  }
  return false;
}

}  // namespace

sdk::FieldList<FieldSettings> FieldSettings::Fields() {
  using S = FieldSettings;
  return sdk::Fields<S>(
      sdk::EnumField("layout", &S::layout, "random|grid|peg_row|list",
                     "How cylinders are placed: seeded Poisson disk, grid, alternating peg row, "
                     "list."),
      sdk::Field("count", &S::count, {0, 100000}, "Number of cylinders to place (random layout)."),
      sdk::Field("radius_min", &S::radius_min, "1", {1e-3, 1e3},
                 "Smallest radius (random), or the radius of every cylinder (grid, peg_row)."),
      sdk::Field("radius_max", &S::radius_max, "1", {1e-3, 1e3}, "Largest radius (random layout)."),
      sdk::Field("gap", &S::gap, "1", {0.0, 1e3},
                 "Least free distance between neighbouring cylinders (random layout)."),
      sdk::Field("region_min", &S::region_min, "1", sdk::kAnyReal,
                 "Lower corner (x, y) of the region."),
      sdk::Field("region_max", &S::region_max, "1", sdk::kAnyReal,
                 "Upper corner (x, y) of the region."),
      sdk::Field("pitch", &S::pitch, "1", {1e-3, 1e4}, "Centre spacing of the grid or peg row."),
      sdk::Field("row_start", &S::row_start, "1", {-1e6, 1e6}, "x of the first peg (peg_row)."),
      sdk::Field("row_end", &S::row_end, "1", {-1e6, 1e6}, "Largest x of a peg (peg_row)."),
      sdk::Field("row_offset", &S::row_offset, "1", {0.0, 1e3},
                 "|y| of the pegs, alternating -, + from the first (peg_row)."),
      sdk::Field("centres", &S::centres, "1", sdk::kAnyReal,
                 "Cylinder centres (list layout; z ignored)."),
      sdk::Field("radii", &S::radii, "1", {1e-3, 1e3},
                 "Radii (list layout): one for all, or one per centre."),
      sdk::Field("height", &S::height, "1", {1e-3, 1e3}, "Cylinder height above the floor."),
      sdk::Field("clear_of", &S::clear_of, "simulator",
                 "A creature whose start pose the cylinders must keep clear of.", true),
      sdk::Field("clearance", &S::clearance, "1", {0.0, 1e3},
                 "Extra free distance kept between the start pose and any cylinder."));
}

Field::Field(const FieldSettings& p, sdk::Host& host) : host_(&host), height_(p.height) {
  const std::vector<glm::dvec3> pose = StartPose(p.clear_of, host);
  const double clearance = p.clearance;
  const std::string& layout = p.layout;
  std::vector<Cylinder> explicit_set;
  if (layout == "random") {
    // Poisson-disk dart throwing: radius U[r_min, r_max], centre gap >= r1 + r2 + gap
    const double r_min = p.radius_min, r_max = p.radius_max;
    if (r_min > r_max) {
      throw sdk::Error("parameter 'radius_min' = " + Fmt(r_min) + " must not exceed 'radius_max' = " +
                       Fmt(r_max));
    }
    const glm::dvec2 lo = p.region_min, hi = p.region_max;
    const double gap = p.gap;
    const int count = p.count;
    sdk::RandomStream rng(host.Seed());
    for (int attempt = 0; attempt < 200 * count && static_cast<int>(cylinders_.size()) < count;
         ++attempt) {
      Cylinder c{rng.Uniform(lo.x, hi.x), rng.Uniform(lo.y, hi.y), rng.Uniform(r_min, r_max)};
      bool ok = !Overlaps(c, pose, clearance);
      for (const Cylinder& o : cylinders_) {
        if (!ok) break;
        ok = std::hypot(o.x - c.x, o.y - c.y) >= o.radius + c.radius + gap;
      }
      if (ok) cylinders_.push_back(c);
    }
    if (static_cast<int>(cylinders_.size()) < count) {
      host.Log(sdk::LogLevel::kWarning, "placed " + std::to_string(cylinders_.size()) + " of " +
                                            std::to_string(count) + " obstacles in the region");
    }
  } else if (layout == "grid") {
    const double pitch = p.pitch;
    const glm::dvec2 lo = p.region_min, hi = p.region_max;
    for (double y = lo.y; y <= hi.y + 1e-12; y += pitch) {
      for (double x = lo.x; x <= hi.x + 1e-12; x += pitch) {
        const Cylinder c{x, y, p.radius_min};
        if (!Overlaps(c, pose, clearance)) cylinders_.push_back(c);
      }
    }
  } else if (layout == "peg_row") {
    // digest §9 test 14: x_k = start + pitch·k, y alternating −offset / +offset
    const double start = p.row_start, end = p.row_end, pitch = p.pitch;
    const double offset = p.row_offset;
    for (int k = 0; start + pitch * k <= end + 1e-12; ++k) {
      explicit_set.push_back({start + pitch * k, k % 2 == 0 ? -offset : offset, p.radius_min});
    }
  } else {
    const auto& centres = p.centres;
    const auto& radii = p.radii;
    if (radii.size() != centres.size() && radii.size() != 1) {
      throw sdk::Error("parameter 'radii' has " + std::to_string(radii.size()) +
                       " entries; expected 1 or one per centre (" +
                       std::to_string(centres.size()) + ")");
    }
    for (size_t i = 0; i < centres.size(); ++i) {
      explicit_set.push_back({centres[i].x, centres[i].y, radii.size() == 1 ? radii[0] : radii[i]});
    }
  }
  // obstacles the scene placed itself must not overlap the creature's start pose
  for (size_t i = 0; i < explicit_set.size(); ++i) {
    const Cylinder& c = explicit_set[i];
    if (Overlaps(c, pose, clearance)) {
      throw sdk::Error("obstacle " + std::to_string(i) + " at (" + Fmt(c.x) + ", " + Fmt(c.y) +
                       ") with radius " + Fmt(c.radius) +
                       " overlaps the start pose of parameter 'clear_of' = '" + p.clear_of.name +
                       "'; move it or shrink it");
    }
    cylinders_.push_back(c);
  }
  // register every cylinder, standing on the floor
  for (const Cylinder& c : cylinders_) {
    sdk::Shape shape;
    shape.type = sdk::ShapeType::kCylinder;
    shape.position = {c.x, c.y, 0.5 * height_};
    shape.axis = {0.0, 0.0, 1.0};
    shape.half_height = 0.5 * height_;
    shape.radius = c.radius;
    shape.restitution = 1.0;
    shape.friction = 0.0;
    auto id = host.Geometry().Add(shape);
    if (!id.ok()) throw sdk::Error(id.status().message());
    shapes_.push_back(id.value());
  }
}

Field::~Field() {
  for (const sdk::ShapeId& id : shapes_) (void)host_->Geometry().Remove(id);
}

void Field::Draw(sdk::ConstStateView state, sdk::DrawList& out) const {
  (void)state;
  for (const Cylinder& c : cylinders_) {
    out.Cylinder({c.x, c.y, 0.0}, {c.x, c.y, height_}, c.radius, sdk::Color(0.55, 0.45, 0.35, 1));
  }
}

void Field::DescribeInterface(sdk::Interface& out) {
  out.probes.push_back({"obstacles", "Cylinders as rows (x, y, radius).",
                        [this](sdk::ConstStateView, sdk::ProbeValue& v) {
                          v.data.clear();
                          for (const Cylinder& c : cylinders_) {
                            v.data.insert(v.data.end(), {c.x, c.y, c.radius});
                          }
                          v.shape = {static_cast<int64_t>(cylinders_.size()), 3};
                        },
                        false});
}

}  // namespace choreo::obstacles
