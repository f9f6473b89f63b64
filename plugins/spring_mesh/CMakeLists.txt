choreo_add_plugin(spring_mesh
  SOURCES plugin.cc spring_mesh.cc spring_mesh.h muscle_wave.cc muscle_wave.h collision.cc
          collision.h
  TESTS   tests/spring_mesh_test.cc spring_mesh.cc muscle_wave.cc collision.cc)
