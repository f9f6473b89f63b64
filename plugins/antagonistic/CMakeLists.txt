choreo_add_plugin(antagonistic
  SOURCES plugin.cc actuator.cc actuator.h pd.cc pd.h dofs.cc dofs.h gains.cc gains.h shape.cc
          shape.h
  TESTS   tests/algebra_test.cc gains.cc shape.cc dofs.cc)
