# choreo.motion: the kinematic playback character and motion filters (motions, IK and plant
# detection live in the SDK).
choreo_add_plugin(motion
  SOURCES plugin.cc playback.cc playback.h filters.cc filters.h
  TESTS   tests/playback_test.cc playback.cc)
# the tests read tests/data and the CMU capture in data/mocap
if(TARGET choreo_motion_tests)
  target_compile_definitions(choreo_motion_tests PRIVATE
    CHOREO_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    CHOREO_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endif()
