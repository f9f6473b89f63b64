# choreo.motion: the kinematic playback character (motions, IK and plant detection live in the SDK).
choreo_add_plugin(motion
  SOURCES plugin.cc playback.cc playback.h
  TESTS   tests/playback_test.cc playback.cc)
# the tests read tests/data and the shared capture beside the repository (../shared/data, or
# $CHOREO_SHARED_DATA); a test whose file is missing skips itself
if(TARGET choreo_motion_tests)
  target_compile_definitions(choreo_motion_tests PRIVATE
    CHOREO_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    CHOREO_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
endif()
