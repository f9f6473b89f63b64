# The scene runtime and the host app, exercised the way a user runs them.
set(env
  "PYTHONPATH=${CHOREO_PYTHON_OUTPUT_DIR}"
  "CHOREO_EXE=$<TARGET_FILE:choreo_app>"
  "CHOREO_TEST_PLUGIN_DIR=${CHOREO_TEST_PLUGIN_DIR}"
  "CHOREO_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "CHOREO_BUILD_DIR=${CMAKE_BINARY_DIR}"
  "PYTHONDONTWRITEBYTECODE=1")
# run_suite.py exits 77 (Skipped) when every test of a suite skipped itself in this build
foreach(suite scene_api cli bad_input render snake viewer characters params playback motion
    antagonistic antagonistic_scenes balance path_warper path_editor sweep_api sweep_distributed)
  add_test(NAME python.${suite}
    COMMAND ${Python3_EXECUTABLE} run_suite.py test_${suite}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python.${suite} PROPERTIES LABELS unit ENVIRONMENT "${env}" TIMEOUT 300
    SKIP_RETURN_CODE 77)
endforeach()
# out-of-tree plugins: install the SDK, scaffold a controller and a simulator, build, conform
add_test(NAME python.out_of_tree
  COMMAND ${Python3_EXECUTABLE} -m unittest -v test_out_of_tree
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python.out_of_tree PROPERTIES LABELS unit ENVIRONMENT "${env}" TIMEOUT 900
  RUN_SERIAL TRUE)
