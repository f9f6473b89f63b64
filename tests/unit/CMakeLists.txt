include(GoogleTest)

# every public SDK header compiles alone (STYLE.md §4)
set(header_tests "")
foreach(header IN LISTS CHOREO_SDK_HEADERS)
  string(REPLACE "include/" "" include_path ${header})
  string(MAKE_C_IDENTIFIER ${include_path} stem)
  set(file ${CMAKE_CURRENT_BINARY_DIR}/header_self/${stem}.cc)
  file(WRITE ${file}.in "#include \"${include_path}\"\n#include \"${include_path}\"  // twice: guarded\n")
  configure_file(${file}.in ${file} COPYONLY)
  list(APPEND header_tests ${file})
endforeach()
add_library(choreo_header_self_test OBJECT ${header_tests})
target_link_libraries(choreo_header_self_test PRIVATE choreo::sdk choreo_flags)

# the kernel's own tests: the world, its threads, loading and recording. The tsan preset builds
# and runs just these (the only "core." tests it builds) under ThreadSanitizer.
add_executable(choreo_kernel_tests
  core/plugin_registry_test.cc
  core/recorder_test.cc
  core/world_test.cc
  core/world_threads_test.cc)
target_link_libraries(choreo_kernel_tests PRIVATE choreo::core choreo_flags GTest::gtest_main
  GTest::gmock)
target_include_directories(choreo_kernel_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_compile_definitions(choreo_kernel_tests PRIVATE
  CHOREO_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  CHOREO_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  CHOREO_TEST_PLUGIN_DIR="${CHOREO_TEST_PLUGIN_DIR}"
  CHOREO_BUILD_PLUGIN_DIR="${CHOREO_PLUGIN_OUTPUT_DIR}")
add_dependencies(choreo_kernel_tests choreo_test_plugins choreo_integrators choreo_particles
  choreo_environments)
if(TARGET choreo_articulated)
  add_dependencies(choreo_kernel_tests choreo_articulated)
endif()
gtest_discover_tests(choreo_kernel_tests TEST_PREFIX "core." PROPERTIES LABELS unit
  DISCOVERY_TIMEOUT 60)

add_executable(choreo_unit_tests
  core/geometry_test.cc
  core/param_validation_test.cc
  core/mjcf_import_test.cc
  sdk/abi_layout_test.cc
  sdk/anthropometry_test.cc
  sdk/builtin_characters_test.cc
  sdk/character_test.cc
  sdk/bvh_export_test.cc
  sdk/bvh_test.cc
  sdk/motion_test.cc
  sdk/dynamics_test.cc
  sdk/ik_test.cc
  sdk/kinematics_test.cc
  sdk/manifold_test.cc
  sdk/params_test.cc
  sdk/path_test.cc
  sdk/plants_test.cc
  sdk/settings_test.cc
  sdk/walk_generator_test.cc)
target_link_libraries(choreo_unit_tests PRIVATE choreo::core choreo_conformance choreo_flags
  GTest::gtest_main GTest::gmock)
target_include_directories(choreo_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
# the geometry tests reach the kernel's private backends, compiled in again here
target_sources(choreo_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src/shape_queries.cc
  ${PROJECT_SOURCE_DIR}/core/src/geometry_service.cc)
# tests compiled out with an option OFF still appear in ctest, as Skipped naming the option
if(NOT CHOREO_WITH_EMBREE)
  choreo_skipped_gtests(core. ${CMAKE_CURRENT_SOURCE_DIR}/core/geometry_test.cc CHOREO_HAVE_EMBREE
    "built with CHOREO_WITH_EMBREE=OFF")
endif()
if(NOT CHOREO_WITH_MUJOCO)
  choreo_skipped_gtests(core. ${CMAKE_CURRENT_SOURCE_DIR}/core/mjcf_import_test.cc
    CHOREO_HAVE_MUJOCO "built with CHOREO_WITH_MUJOCO=OFF")
endif()
if(NOT CHOREO_WITH_CERES)
  choreo_skipped_gtests(core. ${CMAKE_CURRENT_SOURCE_DIR}/sdk/kinematics_test.cc CHOREO_HAVE_CERES
    "built with CHOREO_WITH_CERES=OFF")
endif()
if(CHOREO_WITH_EMBREE)
  target_sources(choreo_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src/embree_geometry.cc)
  target_link_libraries(choreo_unit_tests PRIVATE embree)
  target_compile_definitions(choreo_unit_tests PRIVATE CHOREO_HAVE_EMBREE=1)
endif()
if(CHOREO_WITH_MUJOCO)
  # the MJCF import is checked against MuJoCo's own forward kinematics
  target_link_libraries(choreo_unit_tests PRIVATE choreo_libmujoco)
  target_compile_definitions(choreo_unit_tests PRIVATE CHOREO_HAVE_MUJOCO=1
    CHOREO_MUJOCO_MODEL_DIR="/usr/share/mujoco/model")
endif()
if(CHOREO_WITH_CERES)
  # kinematics, dynamics and the manifold instantiated with ceres::Jet (header-only use)
  target_link_libraries(choreo_unit_tests PRIVATE Ceres::ceres)
  target_compile_definitions(choreo_unit_tests PRIVATE CHOREO_HAVE_CERES=1)
endif()
target_compile_definitions(choreo_unit_tests PRIVATE
  CHOREO_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  CHOREO_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  CHOREO_TEST_PLUGIN_DIR="${CHOREO_TEST_PLUGIN_DIR}"
  CHOREO_BUILD_PLUGIN_DIR="${CHOREO_PLUGIN_OUTPUT_DIR}")
add_dependencies(choreo_unit_tests choreo_test_plugins choreo_integrators choreo_particles
  choreo_environments choreo_header_self_test)
gtest_discover_tests(choreo_unit_tests TEST_PREFIX "core." PROPERTIES LABELS unit
  DISCOVERY_TIMEOUT 60)

# the host app's view session (pick and drag routing), over in-process objects
if(TARGET choreo_app)
  find_package(PNG REQUIRED)
  add_executable(choreo_app_tests app/view_session_test.cc
    ${PROJECT_SOURCE_DIR}/apps/choreo/view_session.cc
    ${PROJECT_SOURCE_DIR}/apps/choreo/render_output.cc)
  target_include_directories(choreo_app_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/choreo)
  target_link_libraries(choreo_app_tests PRIVATE choreo::core choreo_flags PNG::PNG
    GTest::gtest_main GTest::gmock)
  gtest_discover_tests(choreo_app_tests TEST_PREFIX "app." PROPERTIES LABELS unit
    DISCOVERY_TIMEOUT 60)
endif()
