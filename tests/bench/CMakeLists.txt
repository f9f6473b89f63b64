# tests/bench: Google Benchmark programs (STYLE.md §6). Built with the `bench` preset only and
# never registered with ctest; results are committed under results/<machine>/.
find_package(benchmark REQUIRED)

add_executable(choreo_bench_kernel kernel_bench.cc)
target_link_libraries(choreo_bench_kernel PRIVATE choreo::core benchmark::benchmark choreo_flags)
# the benchmark loads these from <build>/plugins at run time, so they must be built with it
add_dependencies(choreo_bench_kernel choreo_particles choreo_integrators choreo_environments)

# motion input and plant detection on the shared CMU capture, and the walk generator
add_executable(choreo_bench_plants plants_bench.cc)
target_link_libraries(choreo_bench_plants PRIVATE choreo::sdk benchmark::benchmark choreo_flags)
target_compile_definitions(choreo_bench_plants PRIVATE
  CHOREO_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# the ray tracer against a bare Embree loop over the same scene
if(TARGET choreo_render_embree)
  add_executable(choreo_bench_render render_bench.cc ${PROJECT_SOURCE_DIR}/plugins/render_embree/tracer.cc)
  target_include_directories(choreo_bench_render PRIVATE ${PROJECT_SOURCE_DIR}/plugins/render_embree)
  target_link_libraries(choreo_bench_render PRIVATE choreo::core benchmark::benchmark choreo_flags embree
    Threads::Threads)
  add_dependencies(choreo_bench_render choreo_particles choreo_integrators choreo_environments)
endif()

# the geometry service's Embree backend against brute force (both private to the kernel)
if(CHOREO_WITH_EMBREE)
  add_executable(choreo_bench_geometry geometry_bench.cc
    ${PROJECT_SOURCE_DIR}/core/src/embree_geometry.cc ${PROJECT_SOURCE_DIR}/core/src/geometry_service.cc
    ${PROJECT_SOURCE_DIR}/core/src/shape_queries.cc)
  target_include_directories(choreo_bench_geometry PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
  target_compile_definitions(choreo_bench_geometry PRIVATE CHOREO_HAVE_EMBREE=1)
  target_link_libraries(choreo_bench_geometry PRIVATE choreo::sdk benchmark::benchmark choreo_flags embree)
endif()

# spring-mesh snakes: many in one world on 1 and 2 threads, and one in small and huge peg fields
if(TARGET choreo_spring_mesh AND TARGET choreo_obstacles)
  add_executable(choreo_bench_snake snake_bench.cc)
  target_link_libraries(choreo_bench_snake PRIVATE choreo::core benchmark::benchmark choreo_flags)
  add_dependencies(choreo_bench_snake choreo_spring_mesh choreo_obstacles choreo_integrators choreo_environments)
endif()

# articulated characters: a 20-link chain against MuJoCo's mj_step, and the standing human
if(TARGET choreo_articulated AND CHOREO_WITH_MUJOCO)
  add_executable(choreo_bench_character character_bench.cc)
  target_link_libraries(choreo_bench_character PRIVATE choreo::core benchmark::benchmark choreo_flags
    choreo_libmujoco)
  add_dependencies(choreo_bench_character choreo_articulated choreo_mujoco choreo_integrators
    choreo_environments)
endif()

# inverse kinematics on the human: two-bone and damped least squares per frame
add_executable(choreo_bench_ik ik_bench.cc)
target_link_libraries(choreo_bench_ik PRIVATE choreo::sdk benchmark::benchmark choreo_flags)

# the antagonistic actuator on the standing human against the bare step of the same scene
if(TARGET choreo_articulated AND TARGET choreo_antagonistic)
  add_executable(choreo_bench_antagonistic antagonistic_bench.cc)
  target_link_libraries(choreo_bench_antagonistic PRIVATE choreo::core benchmark::benchmark
    choreo_flags)
  add_dependencies(choreo_bench_antagonistic choreo_articulated choreo_antagonistic
    choreo_integrators choreo_environments)
endif()

# the path warper's drag loop (DragPath + PathWarper::Apply) and its footplant cleanup, on a
# 550-frame, 18-step walk; the cleanup's sources are compiled in, as its tests do
if(TARGET choreo_path_warper)
  add_executable(choreo_bench_path_warper path_warper_bench.cc
    ${PROJECT_SOURCE_DIR}/plugins/path_warper/cleanup.cc)
  target_include_directories(choreo_bench_path_warper PRIVATE
    ${PROJECT_SOURCE_DIR}/plugins/path_warper)
  target_link_libraries(choreo_bench_path_warper PRIVATE choreo::sdk benchmark::benchmark
    choreo_flags)
endif()
