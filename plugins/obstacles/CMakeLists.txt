choreo_add_plugin(obstacles
  SOURCES plugin.cc field.cc field.h)
