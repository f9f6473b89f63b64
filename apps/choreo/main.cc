// choreo: the host app. Runs scene scripts, lists plugins, runs the conformance kit and
// scaffolds new plugins (DESIGN.md §6).
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "commands.h"
#include "new_plugin.h"

namespace {

int Dispatch(int argc, char** argv) {
  using namespace choreo::app;
  if (argc < 2) return Usage();
  const std::string command = argv[1];
  Args args(argv + 2, argv + argc);
  if (command == "--version" || command == "version") return VersionCommand();
  if (command == "--help" || command == "-h" || command == "help") {
    Usage();
    return 0;
  }
  if (command == "run") return RunCommand(args, false);
  if (command == "check") return RunCommand(args, true);
  if (command == "view") return ViewCommand(args);
  if (command == "sweep") return SweepCommand(args);
  if (command == "plugins") return PluginsCommand(args);
  if (command == "filter") return FilterCommand(args);
  if (command == "conformance") return ConformanceCommand(args);
  if (command == "new-plugin") return NewPluginCommand(args);
  return Usage("unknown command '" + command + "'");
}

}  // namespace

int main(int argc, char** argv) {
  // the host never dies of an exception: whatever escapes a command is reported
  try {
    return Dispatch(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "choreo: internal error: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "choreo: internal error (unknown exception)\n");
  }
  return 3;
}
