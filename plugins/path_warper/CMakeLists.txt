# choreo.path_warper: motion path editing (digest 003, Gleicher 2001). For now only the footplant
# cleanup and its tests are built: the plugin module (plugin.cc, the filter
# choreo.path_warper.warp) joins with the warp, and then this becomes
#   choreo_add_plugin(path_warper SOURCES plugin.cc ... cleanup.cc cleanup.h
#                     TESTS tests/cleanup_test.cc cleanup.cc)
# (a module with no factory would fail its conformance case).
if(CHOREO_BUILD_TESTS AND TARGET GTest::gtest_main)
  add_executable(choreo_path_warper_tests tests/cleanup_test.cc cleanup.cc cleanup.h)
  target_link_libraries(choreo_path_warper_tests PRIVATE choreo::sdk GTest::gtest_main
    $<$<TARGET_EXISTS:choreo_test_support>:choreo_test_support>)
  if(TARGET choreo_flags)
    target_link_libraries(choreo_path_warper_tests PRIVATE choreo_flags)
  endif()
  target_compile_features(choreo_path_warper_tests PRIVATE cxx_std_20)
  target_include_directories(choreo_path_warper_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # the tests read the CMU capture in data/mocap
  target_compile_definitions(choreo_path_warper_tests PRIVATE
    CHOREO_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  include(GoogleTest)
  gtest_discover_tests(choreo_path_warper_tests TEST_PREFIX "path_warper." PROPERTIES LABELS unit
    DISCOVERY_TIMEOUT 60)
endif()
