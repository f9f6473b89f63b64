# choreo.path_warper: motion path editing (digest 003, Gleicher 2001): the filter
# choreo.path_warper.warp (warp.h) and its footplant cleanup (cleanup.h).
choreo_add_plugin(path_warper
  SOURCES plugin.cc warp.cc warp.h cleanup.cc cleanup.h editor.cc editor.h
  TESTS   tests/cleanup_test.cc tests/editor_test.cc cleanup.cc editor.cc warp.cc)
if(TARGET choreo_path_warper_tests)
  # the tests read the CMU capture in data/mocap
  target_compile_definitions(choreo_path_warper_tests PRIVATE
    CHOREO_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endif()
