# tests/: unit/ (gtest, mirrors core/src and sdk), python/ and cli/ (the scene runtime and the
# host app, run as a user would), golden/ (scenes as regression cases), fixtures/ (test-only
# plugins), bench/ (Google Benchmark, never part of plain ctest).

# The project's shared data (the CMU capture, anthropometry tables) lives beside the repository,
# as the issues cite it ("../shared/data"); tests and benchmarks that need it skip without it.
set(CHOREO_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
  "Shared data folder (mocap/cmu_131_02.bvh); $CHOREO_SHARED_DATA overrides it at run time")
if(CHOREO_BUILD_TESTS)
  add_subdirectory(fixtures)
  add_subdirectory(unit)
  add_subdirectory(python)
  add_subdirectory(golden)
endif()
if(CHOREO_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
