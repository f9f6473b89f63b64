find_package(Eigen3 REQUIRED NO_MODULE)
# KLU (SuiteSparse, Debian's libsuitesparse-dev) refactorises implicit Euler's sparse Newton matrix
# in place, so the Newton loop allocates nothing after the first step; Debian 12 ships no CMake
# package for it, hence the plain search
find_path(CHOREO_KLU_INCLUDE klu.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOREO_KLU_LIBRARY klu REQUIRED)
if(NOT TARGET choreo_klu)
  add_library(choreo_klu INTERFACE)
  target_include_directories(choreo_klu SYSTEM INTERFACE ${CHOREO_KLU_INCLUDE})
  target_link_libraries(choreo_klu INTERFACE ${CHOREO_KLU_LIBRARY})
endif()
choreo_add_plugin(integrators
  SOURCES plugin.cc integrators.cc integrators.h
  DEPS    Eigen3::Eigen choreo_klu
  TESTS   tests/integrators_test.cc integrators.cc)
