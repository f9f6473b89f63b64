// Plugin scaffolds, one working example per kind.
#include "new_plugin.h"

#include <sys/stat.h>

#include <fstream>
#include <iostream>
#include <map>

namespace choreo::app {

namespace {

const char* kCMake = R"TPL(cmake_minimum_required(VERSION 3.25)
project(@NAME@ LANGUAGES CXX)

# the installed SDK: choreo::sdk and choreo_add_plugin()
find_package(Choreo REQUIRED)

enable_testing()  # choreo_add_plugin() adds the ctest case conformance.@NAME@
choreo_add_plugin(@NAME@ SOURCES plugin.cc)
)TPL";

const char* kReadme = R"TPL(# @NAME@

A Choreo @KIND@ plugin (`@ID@`), made by `choreo new-plugin`.

    cmake -S . -B build -DCMAKE_PREFIX_PATH=<choreo install prefix>
    cmake --build build
    choreo conformance build/plugins/@NAME@.so
    CHOREO_PLUGIN_PATH=$PWD/build/plugins choreo plugins --describe @ID@

Then use it in a scene: `world.add("@ID@", ...)` (integrators: `world.use_integrator(...)`).
)TPL";

const std::map<std::string, const char*> kSources = {
    {"simulator", R"TPL(// @ID@: a damped point mass on a spring to the origin (a starting point).
#include <cmath>

#include <choreo/sdk/plugin.h>

namespace @NAME@ {

// the parameters, one declaration each: the member initialisers are the defaults, Fields() gives
// names, units, bounds and docs; the kernel validates a scene against them before create
struct BobSettings {
  double stiffness = 20.0;        // N/m
  double damping = 0.5;           // N*s/m
  double mass = 1.0;              // kg
  glm::dvec3 start{0.5, 0.0, 1.0};  // m

  static choreo::sdk::FieldList<BobSettings> Fields() {
    using S = BobSettings;
    namespace sdk = choreo::sdk;
    return sdk::Fields<S>(
        sdk::Field("stiffness", &S::stiffness, "N/m", {1e-9, 1e9},
                   "Spring constant towards the origin."),
        sdk::Field("damping", &S::damping, "N*s/m", {0.0, 1e9}, "Viscous damping."),
        sdk::Field("mass", &S::mass, "kg", {1e-9, 1e9}, "Mass of the bob."),
        sdk::Field("start", &S::start, "m", {-1e6, 1e6}, "Initial position."));
  }
};

class Bob final : public choreo::sdk::Simulator {
 public:
  using Settings = BobSettings;
  Bob(const BobSettings& s, choreo::sdk::Host&)
      : stiffness_(s.stiffness), damping_(s.damping), mass_(s.mass), start_(s.start) {}

  // three coordinates and three velocities, held by the world (snapshots include them)
  choreo::sdk::StateLayout Layout() const override { return {3, 3, 0}; }
  void InitState(choreo::sdk::StateView s) const override {
    for (int i = 0; i < 3; ++i) {
      s.q[i] = start_[i];
      s.v[i] = 0.0;
    }
  }
  void Accelerations(const choreo::sdk::StepContext& ctx, choreo::sdk::ConstStateView s,
                     std::span<const double>, std::span<double> a) override {
    for (int i = 0; i < 3; ++i) {
      a[i] = ctx.gravity[i] + (-stiffness_ * s.q[i] - damping_ * s.v[i]) / mass_;
    }
  }
  void Positions(choreo::sdk::ConstStateView s, std::vector<glm::dvec3>& out) const override {
    out = {glm::dvec3(s.q[0], s.q[1], s.q[2])};
  }
  glm::dvec3 CenterOfMass(choreo::sdk::ConstStateView s) const override {
    return {s.q[0], s.q[1], s.q[2]};
  }
  void Draw(choreo::sdk::ConstStateView s, choreo::sdk::DrawList& out) const override {
    out.Sphere(CenterOfMass(s), 0.05, {0.9, 0.5, 0.1, 1.0});
  }

 private:
  double stiffness_, damping_, mass_;
  glm::dvec3 start_;
};

}  // namespace @NAME@

CHOREO_PLUGIN("@PLUGIN@", "0.1.0",
              choreo::sdk::MakeFactory<@NAME@::Bob>("@FACTORY@",
                                                    "A damped point mass on a spring"));
)TPL"},
    {"controller", R"TPL(// @ID@: pushes every mass of a spring chain with a constant force (a starting point).
#include <choreo/sdk/plugin.h>

namespace @NAME@ {

struct PushSettings {
  choreo::sdk::ObjectRef target;   // required: no default
  glm::dvec3 force{0.1, 0.0, 0.0};  // N

  static choreo::sdk::FieldList<PushSettings> Fields() {
    using S = PushSettings;
    namespace sdk = choreo::sdk;
    return sdk::Fields<S>(
        sdk::Field("target", &S::target, "simulator",
                   "The simulator to push (it needs an 'external_force' slot)."),
        sdk::Field("force", &S::force, "N", {-1e6, 1e6}, "Force on each mass.", CHOREO_PARAM_LIVE));
  }
};

class Push final : public choreo::sdk::Controller {
 public:
  using Settings = PushSettings;
  Push(const PushSettings& s, choreo::sdk::Host&) : target_(s.target), force_(s.force) {}

  // bind the target's command slot once; Compute then writes it every step
  choreo::sdk::Status Prepare(choreo::sdk::PrepareContext& scene) override {
    auto binding = scene.BindCommand(target_, "external_force");
    if (!binding.ok()) return binding.status();
    binding_ = binding.value();
    return choreo::sdk::Status::Ok();
  }
  // `force` is LIVE: the world hands over validated values between steps
  choreo::sdk::Status SetLiveParam(std::string_view name, const choreo::sdk::Value& value) override {
    if (name != "force") return choreo::sdk::Controller::SetLiveParam(name, value);
    force_ = std::get<glm::dvec3>(value);
    return choreo::sdk::Status::Ok();
  }
  // `commands` holds exactly the slots bound in Prepare; the binding picks ours
  void Compute(const choreo::sdk::StepContext&, choreo::sdk::StateView,
               choreo::sdk::CommandView commands) override {
    std::span<double> force = commands[binding_];
    for (size_t i = 0; i < force.size(); ++i) force[i] += force_[i % 3];
  }

 private:
  choreo::sdk::ObjectRef target_;
  glm::dvec3 force_;
  choreo::sdk::CommandBinding binding_;
};

}  // namespace @NAME@

CHOREO_PLUGIN("@PLUGIN@", "0.1.0",
              choreo::sdk::MakeFactory<@NAME@::Push>(
                  "@FACTORY@", "Pushes a spring chain with a constant force",
                  "target=@chain", "chain=choreo.particles.spring_chain masses=4"));
)TPL"},
    {"integrator", R"TPL(// @ID@: the explicit midpoint method, second order (a starting point).
#include <vector>

#include <choreo/sdk/plugin.h>

namespace @NAME@ {

class Midpoint final : public choreo::sdk::Integrator {
 public:
  Midpoint(const choreo::sdk::Params&, choreo::sdk::Host&) {}
  int Order() const override { return 2; }
  choreo::sdk::Status Advance(const choreo::sdk::StepContext& ctx, choreo::sdk::Simulator& sim,
                              choreo::sdk::StateView s, std::span<const double> commands,
                              double dt) override {
    const size_t nv = s.v.size();
    a_.resize(nv);
    qm_.assign(s.q.begin(), s.q.end());
    vm_.assign(s.v.begin(), s.v.end());
    // half a step to the midpoint, then the full step with the midpoint's slopes
    sim.Accelerations(ctx, s, commands, a_);
    sim.Integrate(qm_, s.v, 0.5 * dt);
    for (size_t i = 0; i < nv; ++i) vm_[i] += 0.5 * dt * a_[i];
    sim.Accelerations(ctx, choreo::sdk::ConstStateView(qm_, vm_, s.aux), commands, a_);
    sim.Integrate(s.q, vm_, dt);
    for (size_t i = 0; i < nv; ++i) s.v[i] += dt * a_[i];
    return choreo::sdk::Status::Ok();
  }

 private:
  std::vector<double> a_, qm_, vm_;
};

}  // namespace @NAME@

CHOREO_PLUGIN("@PLUGIN@", "0.1.0",
              choreo::sdk::MakeFactory<@NAME@::Midpoint>("@FACTORY@", "Explicit midpoint method"));
)TPL"},
    {"environment", R"TPL(// @ID@: one spherical obstacle registered with the geometry service (a starting point).
#include <choreo/sdk/plugin.h>

namespace @NAME@ {

struct BoulderSettings {
  glm::dvec3 center{0.0, 0.0, 0.5};  // m
  double radius = 0.5;               // m

  static choreo::sdk::FieldList<BoulderSettings> Fields() {
    using S = BoulderSettings;
    namespace sdk = choreo::sdk;
    return sdk::Fields<S>(
        sdk::Field("center", &S::center, "m", {-1e6, 1e6}, "Centre of the sphere."),
        sdk::Field("radius", &S::radius, "m", {1e-6, 1e6}, "Radius of the sphere."));
  }
};

class Boulder final : public choreo::sdk::Environment {
 public:
  using Settings = BoulderSettings;
  Boulder(const BoulderSettings& s, choreo::sdk::Host& host) {
    shape_.type = choreo::sdk::ShapeType::kSphere;
    shape_.position = s.center;
    shape_.radius = s.radius;
    auto id = host.Geometry().Add(shape_);
    if (!id.ok()) throw choreo::sdk::Error(id.status().message());
  }
  void Draw(choreo::sdk::ConstStateView, choreo::sdk::DrawList& out) const override {
    out.Sphere(shape_.position, shape_.radius, {0.5, 0.45, 0.4, 1.0});
  }

 private:
  choreo::sdk::Shape shape_;
};

}  // namespace @NAME@

CHOREO_PLUGIN("@PLUGIN@", "0.1.0",
              choreo::sdk::MakeFactory<@NAME@::Boulder>("@FACTORY@", "A spherical obstacle"));
)TPL"},
    {"motion_filter", R"TPL(// @ID@: keeps a range of a motion's frames (a starting point).
#include <algorithm>
#include <string>

#include <choreo/sdk/plugin.h>

namespace @NAME@ {

struct TrimSettings {
  int64_t first = 0;  // first frame kept
  int64_t count = 0;  // frames kept; 0 = to the end

  static choreo::sdk::FieldList<TrimSettings> Fields() {
    namespace sdk = choreo::sdk;
    return sdk::Fields<TrimSettings>(
        sdk::Field("first", &TrimSettings::first, {0, 1e9}, "First frame kept."),
        sdk::Field("count", &TrimSettings::count, {0, 1e9},
                   "Frames kept; 0 keeps every frame from `first` to the end."));
  }
};

class Trim final : public choreo::sdk::MotionFilter {
 public:
  using Settings = TrimSettings;
  Trim(const TrimSettings& s, choreo::sdk::Host&) : first_(s.first), count_(s.count) {}
  choreo::sdk::Result<choreo::sdk::Motion> Apply(const choreo::sdk::Motion& in,
                                                 choreo::sdk::FilterContext& context) override {
    const size_t n = in.frame_count();
    const size_t first = static_cast<size_t>(first_);
    if (first >= n) {
      return choreo::sdk::Status::Error("first = " + std::to_string(first_) + " is past the " +
                                        std::to_string(n) + " frames of the motion");
    }
    const size_t count = count_ == 0 ? n - first : std::min<size_t>(count_, n - first);
    context.Progress(1.0, 1, 0.0);
    context.report.iterations = 1;
    context.report.summary = "kept frames " + std::to_string(first) + " to " +
                             std::to_string(first + count - 1);
    return choreo::sdk::Slice(in, first, count);
  }

 private:
  int64_t first_, count_;
};

}  // namespace @NAME@

CHOREO_PLUGIN("@PLUGIN@", "0.1.0",
              choreo::sdk::MakeFactory<@NAME@::Trim>("@FACTORY@",
                                                     "Keeps a range of a motion's frames"));
)TPL"},
    {"renderer", R"TPL(// @ID@: draws sphere centres as dots seen from above (a starting point).
#include <algorithm>

#include <choreo/sdk/plugin.h>

namespace @NAME@ {

struct TopViewSettings {
  double extent = 10.0;  // m

  static choreo::sdk::FieldList<TopViewSettings> Fields() {
    namespace sdk = choreo::sdk;
    return sdk::Fields<TopViewSettings>(sdk::Field("extent", &TopViewSettings::extent, "m",
                                                   {1e-6, 1e6}, "Width of the square seen."));
  }
};

class TopView final : public choreo::sdk::Renderer {
 public:
  using Settings = TopViewSettings;
  TopView(const TopViewSettings& s, choreo::sdk::Host&) : extent_(s.extent) {}
  choreo::sdk::Status Render(const choreo::sdk::DrawList& draw, const choreo::sdk::Camera&,
                             choreo::sdk::Image& out) override {
    if (out.width <= 0 || out.height <= 0) return choreo::sdk::Status::Error("image size must be positive");
    out.rgba.assign(static_cast<size_t>(out.width) * out.height * 4, 255);
    for (const auto& p : draw.primitives) {
      if (p.type != choreo::sdk::PrimitiveType::kSphere) continue;
      const int x = static_cast<int>((p.a.x / extent_ + 0.5) * out.width);
      const int y = static_cast<int>((0.5 - p.a.y / extent_) * out.height);
      if (x < 0 || y < 0 || x >= out.width || y >= out.height) continue;
      uint8_t* px = &out.rgba[(static_cast<size_t>(y) * out.width + x) * 4];
      for (int c = 0; c < 3; ++c) px[c] = static_cast<uint8_t>(255 * std::clamp(p.color[c], 0.0, 1.0));
    }
    return choreo::sdk::Status::Ok();
  }

 private:
  double extent_;
};

}  // namespace @NAME@

CHOREO_PLUGIN("@PLUGIN@", "0.1.0",
              choreo::sdk::MakeFactory<@NAME@::TopView>("@FACTORY@", "Top-down dot renderer"));
)TPL"},
};

std::string Fill(std::string text, const std::map<std::string, std::string>& vars) {
  for (const auto& [key, value] : vars) {
    const std::string token = "@" + key + "@";
    for (size_t at = 0; (at = text.find(token, at)) != std::string::npos; at += value.size()) {
      text.replace(at, token.size(), value);
    }
  }
  return text;
}

bool ValidName(const std::string& n) {
  if (n.empty() || !(n[0] >= 'a' && n[0] <= 'z')) return false;
  for (char c : n) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

}  // namespace

int NewPluginCommand(const Args& args) {
  std::string name, kind, dir;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--kind" && i + 1 < args.size()) kind = args[++i];
    else if (args[i] == "--dir" && i + 1 < args.size()) dir = args[++i];
    else if (name.empty() && args[i].rfind("--", 0) != 0) name = args[i];
    else return Usage("unknown option '" + args[i] + "' for new-plugin");
  }
  if (!ValidName(name)) {
    return Usage("new-plugin needs a NAME of lowercase letters, digits and '_' (got '" + name + "')");
  }
  auto source = kSources.find(kind);
  if (source == kSources.end()) {
    return Usage("--kind '" + kind +
                 "' is not one of simulator, controller, integrator, environment, motion_filter, renderer");
  }
  if (dir.empty()) dir = name;
  struct stat st {};
  if (stat(dir.c_str(), &st) == 0) {
    std::cerr << "error: '" << dir << "' already exists; choose another NAME or --dir\n";
    return 1;
  }
  if (mkdir(dir.c_str(), 0755) != 0) {
    std::cerr << "error: cannot create '" << dir << "'\n";
    return 1;
  }
  const std::map<std::string, std::string> vars = {
      {"NAME", name}, {"KIND", kind}, {"PLUGIN", "user." + name},
      {"FACTORY", kind == "motion_filter" ? "filter" : kind}, {"ID", "user." + name + "." + (kind == "motion_filter" ? "filter" : kind)}};
  const std::pair<std::string, std::string> files[] = {
      {"CMakeLists.txt", Fill(kCMake, vars)},
      {"plugin.cc", Fill(source->second, vars)},
      {"README.md", Fill(kReadme, vars)},
  };
  for (const auto& [file, text] : files) {
    std::ofstream out(dir + "/" + file);
    out << text;
    if (!out) {
      std::cerr << "error: cannot write '" << dir << "/" << file << "'\n";
      return 1;
    }
  }
  std::cout << "wrote " << dir << "/ (" << kind << " plugin 'user." << name << "')\n"
            << "next: cmake -S " << dir << " -B " << dir << "/build -DCMAKE_PREFIX_PATH=<choreo prefix>"
            << " && cmake --build " << dir << "/build && choreo conformance " << dir << "/build/plugins/"
            << name << ".so\n";
  return 0;
}

}  // namespace choreo::app
