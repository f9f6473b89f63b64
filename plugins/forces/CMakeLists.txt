# choreo.forces: forces that push characters and that estimators query (sdk/force_source.h).
# The tests drive the pushes against both character engines, so they compile those engines'
# sources too (the MuJoCo half only when MuJoCo is built).
set(forces_test_sources tests/push_test.cc push.cc ../articulated/character.cc
    ../articulated/dynamics.cc)
set(forces_test_deps "")
if(CHOREO_WITH_MUJOCO)
  list(APPEND forces_test_sources tests/push_mujoco_test.cc ../mujoco/mujoco_character.cc
       ../mujoco/mjcf_writer.cc)
  set(forces_test_deps choreo_libmujoco)
endif()
choreo_add_plugin(forces
  SOURCES plugin.cc push.cc push.h
  TESTS   ${forces_test_sources})
if(TARGET choreo_forces_tests AND CHOREO_WITH_MUJOCO)
  target_link_libraries(choreo_forces_tests PRIVATE ${forces_test_deps})
elseif(CHOREO_BUILD_TESTS AND NOT CHOREO_WITH_MUJOCO)
  # listed as Skipped, so a build without MuJoCo shows what it did not check
  choreo_skipped_gtests(forces. ${CMAKE_CURRENT_SOURCE_DIR}/tests/push_mujoco_test.cc ""
    "the MuJoCo half of the forces tests is not built: CHOREO_WITH_MUJOCO is OFF")
endif()
