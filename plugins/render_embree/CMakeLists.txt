choreo_add_plugin(render_embree
  SOURCES  plugin.cc tracer.cc tracer.h
  DEPS     embree Threads::Threads
  REQUIRES CHOREO_WITH_EMBREE
  TESTS    tests/tracer_test.cc tracer.cc)
