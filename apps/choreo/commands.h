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

/// `choreo sweep SCENE.py --param NAME=V1,V2,... -o RESULTS/`: runs choreo.sweep.main in the
/// embedded interpreter. Returns its exit status (0 all ok, 1 some point failed, 2 usage).
int SweepCommand(const Args& args);

/// The folder holding the `choreo` Python package: the build tree's or the install tree's.
std::string PythonDirectory();

/// Prints the usage text to stderr and returns the usage-error exit code (2).
int Usage(const std::string& problem = "");

}  // namespace choreo::app
