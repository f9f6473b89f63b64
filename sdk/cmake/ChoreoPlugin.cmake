# choreo_add_plugin(): every plugin, in tree or out of tree, is built by this one function, so the
# flags that make a plugin loadable (module library, hidden visibility, no "lib" prefix, the SDK
# as the only Choreo dependency) are set in one place.
#
#   choreo_add_plugin(NAME
#     SOURCES  plugin.cc thing.cc thing.h
#     [DEPS     Eigen3::Eigen ...]           other libraries (never choreo::core)
#     [REQUIRES CHOREO_WITH_CERES ...]       skipped with a message when an option is OFF
#     [TESTS    tests/thing_test.cc ...])    gtest files, in-tree only
#
# Makes the MODULE target choreo_<NAME> (alias choreo::plugin::<NAME>), writing <NAME>.so into
# CHOREO_PLUGIN_OUTPUT_DIR (default: <build>/plugins), and a ctest case conformance.<NAME> when the
# choreo executable is known. A plugin skipped by REQUIRES still lists conformance.<NAME> and its
# gtest cases in ctest, each reporting Skipped with the option that is OFF.
include_guard(GLOBAL)

# choreo_skipped_test(NAME REASON [LABEL]): a ctest case (label LABEL, default unit) that
# reports Skipped, printing REASON, where a test could not be built; so a build without an
# optional library shows what it did not check instead of silently having fewer tests.
function(choreo_skipped_test name reason)
  set(label unit)
  if(ARGC GREATER 2)
    set(label ${ARGV2})
  endif()
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: ${name}: ${reason}")
  set_tests_properties(${name} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: " LABELS ${label})
endfunction()

# choreo_skipped_gtests(PREFIX FILE MACRO REASON): a Skipped case (choreo_skipped_test) for each
# TEST/TEST_F of the gtest source FILE, named PREFIX<Suite>.<Name> as gtest_discover_tests would
# name it; a TEST_P becomes PREFIX<Instantiation>/<Suite>.<Name> (the parameter part, known only
# when built, is left off). With MACRO, only the tests between `#ifdef MACRO` and its
# `#else`/`#endif` count; with MACRO "" the whole file.
function(choreo_skipped_gtests prefix file macro reason)
  file(STRINGS ${file} lines REGEX "^(#if|#else|#elif|#endif|TEST|INSTANTIATE_TEST_SUITE_P)")
  set(depth 0)
  if(macro STREQUAL "")
    set(depth 1)
  endif()
  set(plain "")
  set(parameterized "")
  set(instantiations "")
  foreach(line IN LISTS lines)
    if(depth EQUAL 0)
      if(line MATCHES "^#ifdef ${macro}( |$)" OR line MATCHES "^#if defined\\(${macro}\\)")
        set(depth 1)
      endif()
    elseif(line MATCHES "^#if")
      math(EXPR depth "${depth} + 1")
    elseif(line MATCHES "^#endif")
      math(EXPR depth "${depth} - 1")
    elseif(line MATCHES "^#(else|elif)" AND depth EQUAL 1 AND NOT macro STREQUAL "")
      set(depth 0)
    elseif(line MATCHES "^TEST(_F)?\\(([A-Za-z0-9_]+), *([A-Za-z0-9_]+)\\)")
      list(APPEND plain ${CMAKE_MATCH_2}.${CMAKE_MATCH_3})
    elseif(line MATCHES "^TEST_P\\(([A-Za-z0-9_]+), *([A-Za-z0-9_]+)\\)")
      list(APPEND parameterized ${CMAKE_MATCH_1}.${CMAKE_MATCH_2})
    elseif(line MATCHES "^INSTANTIATE_TEST_SUITE_P\\(([A-Za-z0-9_]+), *([A-Za-z0-9_]+)")
      list(APPEND instantiations ${CMAKE_MATCH_2}/${CMAKE_MATCH_1})
    endif()
  endforeach()
  foreach(test IN LISTS plain)
    choreo_skipped_test(${prefix}${test} "${reason}")
  endforeach()
  foreach(test IN LISTS parameterized)
    string(REGEX REPLACE "\\..*" "" suite ${test})
    foreach(inst IN LISTS instantiations)
      if(inst MATCHES "^${suite}/(.*)$")
        choreo_skipped_test(${prefix}${CMAKE_MATCH_1}/${test} "${reason}")
      endif()
    endforeach()
  endforeach()
endfunction()

function(choreo_add_plugin name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;REQUIRES;TESTS" ${ARGN})
  foreach(option IN LISTS ARG_REQUIRES)
    if(NOT ${option})
      message(STATUS "choreo: plugin '${name}' skipped (${option} is OFF)")
      set(reason "plugin '${name}' not built: ${option} is OFF")
      if((TARGET choreo_app OR CHOREO_EXECUTABLE) AND
         (NOT DEFINED CHOREO_BUILD_TESTS OR CHOREO_BUILD_TESTS))
        choreo_skipped_test(conformance.${name} "${reason}" conformance)
      endif()
      if(CHOREO_BUILD_TESTS)
        foreach(file IN LISTS ARG_TESTS)
          if(file MATCHES "_test\\.cc$" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${file})
            choreo_skipped_gtests(${name}. ${CMAKE_CURRENT_SOURCE_DIR}/${file} "" "${reason}")
          endif()
        endforeach()
      endif()
      return()
    endif()
  endforeach()
  foreach(dep IN LISTS ARG_DEPS)
    if(dep MATCHES "^choreo::core")
      message(FATAL_ERROR "plugin '${name}' may link choreo::sdk only, not ${dep} (DESIGN.md §1)")
    endif()
  endforeach()
  if(NOT CHOREO_PLUGIN_OUTPUT_DIR)
    set(CHOREO_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugins)
  endif()

  set(target choreo_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  set_property(GLOBAL APPEND PROPERTY CHOREO_PLUGIN_TARGETS ${target})
  add_library(choreo::plugin::${name} ALIAS ${target})
  target_link_libraries(${target} PRIVATE choreo::sdk ${ARG_DEPS})
  if(TARGET choreo_flags)
    target_link_libraries(${target} PRIVATE choreo_flags)
  endif()
  target_compile_features(${target} PRIVATE cxx_std_20)
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME ${name}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${CHOREO_PLUGIN_OUTPUT_DIR})
  if(CMAKE_PROJECT_NAME STREQUAL "Choreo")
    install(TARGETS ${target} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/choreo/plugins)
  endif()

  # the conformance kit, one ctest case per plugin
  set(choreo_exe "")
  if(TARGET choreo_app)
    set(choreo_exe $<TARGET_FILE:choreo_app>)
  elseif(CHOREO_EXECUTABLE)
    set(choreo_exe ${CHOREO_EXECUTABLE})
  endif()
  if(choreo_exe AND (NOT DEFINED CHOREO_BUILD_TESTS OR CHOREO_BUILD_TESTS))
    add_test(NAME conformance.${name} COMMAND ${choreo_exe} conformance $<TARGET_FILE:${target}>)
    set_tests_properties(conformance.${name} PROPERTIES LABELS conformance TIMEOUT 600)
  endif()

  # the plugin's own unit tests link its sources directly (not the module)
  if(ARG_TESTS AND CHOREO_BUILD_TESTS AND TARGET GTest::gtest_main)
    set(test_target ${target}_tests)
    add_executable(${test_target} ${ARG_TESTS})
    target_link_libraries(${test_target} PRIVATE choreo::sdk GTest::gtest_main ${ARG_DEPS}
      $<$<TARGET_EXISTS:choreo_test_support>:choreo_test_support>)
    if(TARGET choreo_flags)
      target_link_libraries(${test_target} PRIVATE choreo_flags)
    endif()
    target_include_directories(${test_target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    include(GoogleTest)
    gtest_discover_tests(${test_target} TEST_PREFIX "${name}." PROPERTIES LABELS unit
      DISCOVERY_TIMEOUT 60)
  endif()
endfunction()
