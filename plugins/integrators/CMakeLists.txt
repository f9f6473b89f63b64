find_package(Eigen3 REQUIRED NO_MODULE)
choreo_add_plugin(integrators
  SOURCES plugin.cc integrators.cc integrators.h
  DEPS    Eigen3::Eigen
  TESTS   tests/integrators_test.cc integrators.cc)
