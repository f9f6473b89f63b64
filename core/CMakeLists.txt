# libchoreo_core.so: the kernel. Seen by apps/ only; never includes plugins/.
add_library(choreo_core SHARED
  src/detached.cc include/choreo/core/detached.h
  src/geometry_service.cc src/geometry_service.h
  src/log.cc
  src/mjcf_import.cc src/mjcf_import.h
  src/param_validation.cc
  src/schema_json.cc include/choreo/core/schema_json.h
  src/plugin_registry.cc
  src/recorder.cc src/recorder.h
  src/scene_runtime.cc
  src/shape_queries.cc src/shape_queries.h
  src/thread_pool.cc src/thread_pool.h
  src/object_host.cc
  src/world.cc src/world_impl.h
  src/world_access.cc
  src/world_build.cc
  src/world_recording.cc
  src/world_snapshot.cc
  src/world_step.cc
  include/choreo/core/log.h include/choreo/core/param_validation.h
  include/choreo/core/plugin_registry.h include/choreo/core/scene_runtime.h
  include/choreo/core/world.h)
add_library(choreo::core ALIAS choreo_core)
# the geometry service's broad phase: Embree 3 when available, else brute force
if(CHOREO_WITH_EMBREE)
  target_sources(choreo_core PRIVATE src/embree_geometry.cc src/embree_geometry.h)
  target_link_libraries(choreo_core PRIVATE embree)
  target_compile_definitions(choreo_core PRIVATE CHOREO_HAVE_EMBREE=1)
endif()
if(CHOREO_WITH_MUJOCO)
  target_link_libraries(choreo_core PRIVATE choreo_libmujoco)
  target_compile_definitions(choreo_core PRIVATE CHOREO_HAVE_MUJOCO=1)
endif()
target_include_directories(choreo_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(choreo_core PUBLIC choreo::sdk PRIVATE choreo_flags ${CMAKE_DL_LIBS} Threads::Threads)
set_target_properties(choreo_core PROPERTIES CXX_VISIBILITY_PRESET default)
install(TARGETS choreo_core LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# the conformance kit behind `choreo conformance`
add_library(choreo_conformance STATIC
  conformance/conformance.cc conformance/conformance.h conformance/reference_systems.cc
  conformance/reference_systems.h)
target_include_directories(choreo_conformance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/conformance)
target_link_libraries(choreo_conformance PUBLIC choreo::core PRIVATE choreo_flags)

# the Python bindings: one extension module, imported by /usr/bin/python3 and by the host app
pybind11_add_module(choreo_python MODULE python/bindings.cc python/bind_motion.cc python/bind_path.cc
  python/bind_motion.h)
target_link_libraries(choreo_python PRIVATE choreo::core choreo_flags)
set_target_properties(choreo_python PROPERTIES OUTPUT_NAME _choreo
  LIBRARY_OUTPUT_DIRECTORY ${CHOREO_PYTHON_OUTPUT_DIR}/choreo
  INSTALL_RPATH "$ORIGIN/../../..")
foreach(py __init__.py character.py motion.py sweep.py)
  configure_file(python/choreo/${py} ${CHOREO_PYTHON_OUTPUT_DIR}/choreo/${py} COPYONLY)
  install(FILES python/choreo/${py} DESTINATION ${CMAKE_INSTALL_LIBDIR}/choreo/python/choreo)
endforeach()
install(TARGETS choreo_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/choreo/python/choreo)
