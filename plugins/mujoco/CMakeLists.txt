# choreo.mujoco.character: the SDK character stepped by Debian's MuJoCo 2.2 (libchoreo_libmujoco wraps it).
choreo_add_plugin(mujoco
  SOURCES  plugin.cc mujoco_character.cc mujoco_character.h mjcf_writer.cc mjcf_writer.h
  DEPS     choreo_libmujoco
  REQUIRES CHOREO_WITH_MUJOCO
  TESTS    tests/mujoco_test.cc mujoco_character.cc mjcf_writer.cc)
