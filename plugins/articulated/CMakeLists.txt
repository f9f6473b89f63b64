choreo_add_plugin(articulated
  SOURCES plugin.cc character.cc character.h dynamics.cc dynamics.h pd.cc pd.h
  TESTS   tests/dynamics_test.cc tests/character_test.cc character.cc dynamics.cc pd.cc)
