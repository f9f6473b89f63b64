// `choreo sweep SCENE.py --param NAME=V1,V2,... -o RESULTS/`: choreo.sweep.main in the embedded
// interpreter, the way `choreo run` runs scenes.
#include <pybind11/embed.h>
#include <pybind11/stl.h>

#include <cstdlib>
#include <iostream>
#include <string>

#include "commands.h"

namespace py = pybind11;

namespace choreo::app {

int SweepCommand(const Args& args) {
  const std::string package_dir = PythonDirectory();
  // Dask's worker processes are fresh interpreters: they reach the package through PYTHONPATH
  const char* old_path = std::getenv("PYTHONPATH");
  std::string path = package_dir;
  if (old_path && *old_path) path += std::string(":") + old_path;
  setenv("PYTHONPATH", path.c_str(), 1);
  // sys.executable must be Debian's interpreter (with numpy, pandas and Dask), since workers are
  // started as `sys.executable`, whatever python3 comes first on PATH
  PyConfig config;
  PyConfig_InitPythonConfig(&config);
  PyConfig_SetString(&config, &config.program_name, L"" CHOREO_PYTHON_EXECUTABLE);
  py::scoped_interpreter interpreter(&config);
  try {
    py::module_ sys = py::module_::import("sys");
    sys.attr("path").attr("insert")(0, package_dir);
    sys.attr("argv") = py::make_tuple("choreo sweep");
    py::module_ sweep = py::module_::import("choreo.sweep");
    return sweep.attr("main")(args).cast<int>();
  } catch (py::error_already_set& e) {
    if (e.matches(PyExc_KeyboardInterrupt)) {
      std::cerr << "choreo sweep: interrupted; re-run the same command to resume\n";
      return 130;
    }
    py::module_ tb = py::module_::import("traceback");
    py::object trace = e.trace() ? py::reinterpret_borrow<py::object>(e.trace()) : py::none();
    py::list lines = tb.attr("format_exception")(e.type(), e.value(), trace);
    std::string text;
    for (py::handle l : lines) text += py::str(l).cast<std::string>();
    std::cerr << "choreo sweep: internal error:\n" << text;
    return 1;
  }
}

}  // namespace choreo::app
