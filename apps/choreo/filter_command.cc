// `choreo filter IN.bvh --with TYPE_ID --param k=v ... -o OUT.bvh`: a motion filter on a file.
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>

#include "choreo/core/detached.h"
#include "choreo/core/param_validation.h"
#include "choreo/sdk/motion.h"
#include "commands.h"

namespace choreo::app {

namespace {

std::atomic<bool> g_interrupted{false};

void OnInterrupt(int) { g_interrupted = true; }

}  // namespace

int FilterCommand(const Args& args) {
  std::string in, out, type_id;
  double scale = 1.0;
  bool quiet = false;
  std::map<std::string, sdk::Value> params;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--with" && i + 1 < args.size()) {
      type_id = args[++i];
    } else if (a == "--param" && i + 1 < args.size()) {
      auto kv = core::ParseKeyValues(args[++i]);
      if (!kv.ok()) return Usage("--param '" + args[i] + "': " + kv.status().message());
      for (auto& [k, v] : kv.value()) params[k] = v;
    } else if ((a == "-o" || a == "--output") && i + 1 < args.size()) {
      out = args[++i];
    } else if (a == "--scale" && i + 1 < args.size()) {
      char* end = nullptr;
      scale = std::strtod(args[++i].c_str(), &end);
      if (!end || *end || !(scale > 0.0) || !std::isfinite(scale)) {
        return Usage("--scale '" + args[i] + "' must be a positive number of metres per file unit");
      }
    } else if (a == "--quiet") {
      quiet = true;
    } else if (in.empty() && a.rfind("--", 0) != 0) {
      in = a;
    } else {
      return Usage("unknown option '" + a + "' for filter");
    }
  }
  if (in.empty()) return Usage("filter needs an input motion (a .bvh file)");
  if (type_id.empty()) return Usage("filter needs --with TYPE_ID (see `choreo plugins`)");
  if (out.empty()) return Usage("filter needs -o OUT.bvh");

  sdk::MotionReadOptions read;
  read.scale = scale;
  auto motion = sdk::ReadMotion(in, read);
  if (!motion.ok()) {
    std::cerr << "error: " << motion.status().message() << "\n";
    return 1;
  }
  const double height = sdk::StandingHeight(*motion.value().model);
  if (height < 0.3 || height > 3.0) {
    std::cerr << "warning: " << in << ": the skeleton stands " << height << " m tall with --scale "
              << scale << ", outside 0.3–3 m; is the file in centimetres (--scale 0.01), or CMU "
              << "database units (--scale 0.056444)?\n";
  }

  const bool terminal = !quiet && isatty(STDERR_FILENO);
  bool drew = false;
  auto on_progress = [&](const core::FilterProgress& p) {
    if (!terminal || p.elapsed < 0.5) return;
    std::fprintf(stderr, "\r%s: ", type_id.c_str());
    if (p.fraction >= 0.0) std::fprintf(stderr, "%.0f%% ", 100.0 * p.fraction);
    std::fprintf(stderr, "iteration %d, residual %.3g", p.iteration, p.residual);
    if (p.remaining >= 0.0) std::fprintf(stderr, ", %.0f s left", p.remaining);
    std::fprintf(stderr, "   ");
    drew = true;
  };
  g_interrupted = false;
  auto previous = std::signal(SIGINT, OnInterrupt);
  core::HostFilterContext context(on_progress, [] { return g_interrupted.load(); });
  auto result = core::RunFilter(type_id, motion.value(), params, context);
  std::signal(SIGINT, previous);
  if (drew) std::fprintf(stderr, "\n");
  if (!result.ok()) {
    std::cerr << "error: " << in << ": " << result.status().message() << "\n";
    return 1;
  }
  if (sdk::Status s = sdk::WriteMotion(result.value(), out, scale); !s.ok()) {
    std::cerr << "error: " << s.message() << "\n";
    return 1;
  }
  const sdk::FilterReport& r = context.report;
  if (!quiet) {
    std::cout << type_id << ": " << (r.summary.empty() ? "done" : r.summary) << " (" << r.iterations
              << (r.iterations == 1 ? " iteration" : " iterations");
    // a residual means something only where the filter names its unit
    if (!r.residual_unit.empty())
      std::cout << ", residual " << r.residual << " " << r.residual_unit;
    std::cout << (r.converged ? "" : ", not converged") << ")\n";
    for (const auto& [k, v] : r.values) std::cout << "  " << k << " = " << v << "\n";
    // arrays can be long: their shape here, their values from Python (choreo.filter)
    for (const sdk::FilterArray& a : r.arrays) {
      std::cout << "  " << a.name << ": array";
      for (size_t i = 0; i < a.shape.size(); ++i) std::cout << (i ? " x " : " ") << a.shape[i];
      std::cout << "\n";
    }
    for (const auto& [name, list] : r.intervals) {
      std::cout << "  " << name << ":";
      if (list.empty()) std::cout << " none";
      for (const auto& [first, last] : list) std::cout << " [" << first << ", " << last << "]";
      std::cout << "\n";
    }
    if (r.best_so_far) std::cout << "  interrupted: " << out << " holds the best result so far\n";
    std::cout << "wrote " << out << " (" << result.value().frame_count() << " frames)\n";
  }
  return 0;
}

}  // namespace choreo::app
