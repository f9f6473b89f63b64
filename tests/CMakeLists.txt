# tests/: unit/ (gtest, mirrors core/src and sdk), python/ and cli/ (the scene runtime and the
# host app, run as a user would), golden/ (scenes as regression cases), fixtures/ (test-only
# plugins), bench/ (Google Benchmark, never part of plain ctest).
if(CHOREO_BUILD_TESTS)
  add_subdirectory(fixtures)
  add_subdirectory(unit)
  add_subdirectory(python)
  add_subdirectory(golden)
endif()
if(CHOREO_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
