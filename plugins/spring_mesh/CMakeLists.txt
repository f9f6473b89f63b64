choreo_add_plugin(spring_mesh
  SOURCES plugin.cc spring_mesh.cc spring_mesh.h muscle_wave.cc muscle_wave.h collision.cc
          collision.h
  TESTS   tests/spring_mesh_test.cc spring_mesh.cc muscle_wave.cc collision.cc
          # the broad-phase test runs the plugin against the kernel's reference geometry service
          ../../core/src/geometry_service.cc ../../core/src/shape_queries.cc)
