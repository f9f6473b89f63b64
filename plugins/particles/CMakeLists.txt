choreo_add_plugin(particles
  SOURCES plugin.cc spring_chain.cc spring_chain.h
  TESTS   tests/spring_chain_test.cc spring_chain.cc)
