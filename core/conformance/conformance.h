// The conformance kit: checks any plugin file against the contracts of DESIGN.md §3 and
// STYLE.md §6. Each check runs in a child process, so a crashing plugin is reported, not fatal.
#pragma once

#include <ostream>
#include <string>

namespace choreo::conformance {

struct Options {
  std::string plugin_path;  ///< the plugin file under test
  std::string filter;       ///< run only checks whose name contains this ("" = all)
  int timeout_seconds = 300;  ///< per check
};

/// Runs every check, prints one line per check and a closing "N passed, M failed" line; returns
/// 0 when all pass, 1 otherwise, 2 when the plugin cannot be loaded at all.
int Run(const Options& options, std::ostream& out);

}  // namespace choreo::conformance
