// The subcommands of the host app.
#pragma once

#include <string>
#include <vector>

namespace choreo::app {

/// Arguments after the subcommand name.
using Args = std::vector<std::string>;

int RunCommand(const Args& args, bool check_only);
int PluginsCommand(const Args& args);
int ConformanceCommand(const Args& args);
int VersionCommand();
int ViewCommand(const Args& args);
/// `choreo filter IN.bvh --with TYPE_ID [--param k=v]... -o OUT.bvh [--scale S] [--quiet]`.
int FilterCommand(const Args& args);

/// Prints the usage text to stderr and returns the usage-error exit code (2).
int Usage(const std::string& problem = "");

}  // namespace choreo::app
