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
std::vector<glm::dvec3> StartPose(const sdk::Params& p, sdk::Host& host) {
  const sdk::ObjectRef& ref = p.Object("clear_of");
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

Field::Field(const sdk::Params& p, sdk::Host& host) : host_(&host), height_(p.Real("height")) {
  const std::vector<glm::dvec3> pose = StartPose(p, host);
  const double clearance = p.Real("clearance");
  const std::string& layout = p.String("layout");
  std::vector<Cylinder> explicit_set;
  if (layout == "random") {
    // Poisson-disk dart throwing: radius U[r_min, r_max], centre gap >= r1 + r2 + gap
    const double r_min = p.Real("radius_min"), r_max = p.Real("radius_max");
    if (r_min > r_max) {
      throw sdk::Error("parameter 'radius_min' = " + Fmt(r_min) + " must not exceed 'radius_max' = " +
                       Fmt(r_max));
    }
    const glm::dvec2 lo = p.Vec2("region_min"), hi = p.Vec2("region_max");
    const double gap = p.Real("gap");
    const int count = static_cast<int>(p.Int("count"));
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
    const double pitch = p.Real("pitch");
    const glm::dvec2 lo = p.Vec2("region_min"), hi = p.Vec2("region_max");
    for (double y = lo.y; y <= hi.y + 1e-12; y += pitch) {
      for (double x = lo.x; x <= hi.x + 1e-12; x += pitch) {
        const Cylinder c{x, y, p.Real("radius_min")};
        if (!Overlaps(c, pose, clearance)) cylinders_.push_back(c);
      }
    }
  } else if (layout == "peg_row") {
    // digest §9 test 14: x_k = start + pitch·k, y alternating −offset / +offset
    const double start = p.Real("row_start"), end = p.Real("row_end"), pitch = p.Real("pitch");
    const double offset = p.Real("row_offset");
    for (int k = 0; start + pitch * k <= end + 1e-12; ++k) {
      explicit_set.push_back({start + pitch * k, k % 2 == 0 ? -offset : offset,
                              p.Real("radius_min")});
    }
  } else {
    const auto& centres = p.Vec3List("centres");
    const auto& radii = p.RealList("radii");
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
                       " overlaps the start pose of parameter 'clear_of' = '" +
                       p.Object("clear_of").name + "'; move it or shrink it");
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
