choreo_add_plugin(articulated
  SOURCES plugin.cc character.cc character.h dynamics.cc dynamics.h pd.cc pd.h
  TESTS   tests/dynamics_test.cc tests/character_test.cc tests/pd_motion_test.cc character.cc
          dynamics.cc pd.cc)
# the PD tracking test reads tests/data and the CMU capture in data/mocap
if(TARGET choreo_articulated_tests)
  target_compile_definitions(choreo_articulated_tests PRIVATE
    CHOREO_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    CHOREO_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endif()
