# tests/bench: Google Benchmark programs (STYLE.md §6). Built with the `bench` preset only and
# never registered with ctest; results are committed under results/<machine>/.
find_package(benchmark REQUIRED)

add_executable(choreo_bench_kernel kernel_bench.cc)
target_link_libraries(choreo_bench_kernel PRIVATE choreo::core benchmark::benchmark choreo_flags)
# the benchmark loads these from <build>/plugins at run time, so they must be built with it
add_dependencies(choreo_bench_kernel choreo_particles choreo_integrators choreo_environments)
