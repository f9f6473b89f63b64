# The plugin is named mujoco_character (module mujoco_character.so, ctest conformance.mujoco_character)
# because the top-level CMakeLists.txt already uses the target name choreo_mujoco for the interface
# library that wraps libmujoco; its factory id is choreo.mujoco.character all the same.
choreo_add_plugin(mujoco_character
  SOURCES  plugin.cc mujoco_character.cc mujoco_character.h mjcf_writer.cc mjcf_writer.h
  DEPS     choreo_mujoco
  REQUIRES CHOREO_WITH_MUJOCO
  TESTS    tests/mujoco_test.cc mujoco_character.cc mjcf_writer.cc)
