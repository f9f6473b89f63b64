choreo_add_plugin(environments
  SOURCES plugin.cc ground.cc ground.h)
