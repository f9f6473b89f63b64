# The host app `choreo` (DESIGN.md §6).
add_executable(choreo_app choreo/main.cc choreo/new_plugin.cc choreo/new_plugin.h
  choreo/commands.cc choreo/commands.h choreo/filter_command.cc choreo/sweep_command.cc choreo/render_output.cc choreo/render_output.h
  choreo/view_session.cc choreo/view_session.h choreo/progress.cc choreo/progress.h)
find_package(PNG REQUIRED)
set_target_properties(choreo_app PROPERTIES OUTPUT_NAME choreo)
target_link_libraries(choreo_app PRIVATE choreo::core choreo_conformance choreo_flags
  pybind11::embed PNG::PNG)
# the app finds the Python package next to it: <build>/python or <prefix>/lib/choreo/python
add_dependencies(choreo_app choreo_python)
target_compile_definitions(choreo_app PRIVATE CHOREO_PYTHON_EXECUTABLE="${Python3_EXECUTABLE}")
install(TARGETS choreo_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
