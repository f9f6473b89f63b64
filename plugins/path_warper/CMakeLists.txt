# choreo.path_warper: motion path editing (digest 003, Gleicher 2001): the footplant cleanup and
# the interactive editor (the filter choreo.path_warper.warp joins them in plugin.cc).
choreo_add_plugin(path_warper
  SOURCES plugin.cc cleanup.cc cleanup.h editor.cc editor.h
  TESTS   tests/cleanup_test.cc tests/editor_test.cc cleanup.cc editor.cc)
if(TARGET choreo_path_warper_tests)
  target_link_libraries(choreo_path_warper_tests PRIVATE
    $<$<TARGET_EXISTS:choreo_test_support>:choreo_test_support>)
  # the tests read the CMU capture in data/mocap
  target_compile_definitions(choreo_path_warper_tests PRIVATE
    CHOREO_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endif()
