# libchoreo_sdk.so: the only library a plugin links (STYLE.md §1).
set(CHOREO_SDK_HEADERS
  include/choreo/sdk/anthropometry.h include/choreo/sdk/assert.h include/choreo/sdk/bvh.h include/choreo/sdk/character.h
  include/choreo/sdk/character_interface.h include/choreo/sdk/controller.h include/choreo/sdk/draw_list.h
  include/choreo/sdk/dynamics.h include/choreo/sdk/dynamics_impl.h
  include/choreo/sdk/environment.h include/choreo/sdk/export.h include/choreo/sdk/geometry.h
  include/choreo/sdk/host.h include/choreo/sdk/ik.h include/choreo/sdk/integrator.h include/choreo/sdk/kinematics.h include/choreo/sdk/manifold.h
  include/choreo/sdk/motion.h
  include/choreo/sdk/motion_filter.h include/choreo/sdk/object.h include/choreo/sdk/params.h
  include/choreo/sdk/path.h
  include/choreo/sdk/plants.h include/choreo/sdk/walk_generator.h
  include/choreo/sdk/settings.h
  include/choreo/sdk/plugin.h include/choreo/sdk/plugin_abi.h include/choreo/sdk/renderer.h
  include/choreo/sdk/simulator.h include/choreo/sdk/state.h include/choreo/sdk/status.h
  include/choreo/sdk/step_report.h
  include/choreo/sdk/version.h include/choreo/sdk/viewer.h)
set(CHOREO_SDK_HEADERS ${CHOREO_SDK_HEADERS} PARENT_SCOPE)

add_library(choreo_sdk SHARED src/sdk.cc
  src/anthropometry.cc        # de Leva (1996) segment masses and inertias for skeletons
  src/builtin_characters.cc   # the human and the reference rigs
  src/bvh.cc                  # BVH read/write, Euler <-> quaternion joints, LoadCharacter
  src/bvh_export.cc           # MotionToBvh: any character's motion as BVH
  src/character.cc            # CharacterModel validation and layout
  src/character_interface.cc  # the probes and actions every character simulator shares
  src/dynamics.cc             # double instantiations of dynamics.h
  src/force_source.cc         # forces at a hypothetical state: AddGeneralizedForce
  src/ik.cc                   # damped least-squares and two-bone inverse kinematics
  src/kinematics.cc           # double instantiations of kinematics.h
  src/motion.cc               # sdk::Motion: operations, annotation files, ReadMotion/WriteMotion
  src/path.cc                 # motion path editing: curves, fit, drag, Eq. 1, plant targets
  src/plants.cc               # foot-plant detection and ground/flight stages
  src/walk_generator.cc       # procedural walks with exact plants (digest 003 §8)
  ${CHOREO_SDK_HEADERS})
add_library(choreo::sdk ALIAS choreo_sdk)
set_target_properties(choreo_sdk PROPERTIES EXPORT_NAME sdk VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(choreo_sdk PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(choreo_sdk PUBLIC glm::glm Eigen3::Eigen
  PRIVATE choreo_flags nlohmann_json::nlohmann_json)
target_compile_features(choreo_sdk PUBLIC cxx_std_20)
# ABI-relevant definitions are PUBLIC: they feed CHOREO_BUILD_TAG of host and plugins alike
if(CHOREO_ENABLE_ASSERTS)
  target_compile_definitions(choreo_sdk PUBLIC CHOREO_ENABLE_ASSERTS=1)
endif()
target_compile_definitions(choreo_sdk PRIVATE
  CHOREO_SDK_VERSION="${PROJECT_VERSION}"
  CHOREO_BUILD_CONFIGURATION="$<CONFIG>, asserts $<IF:$<BOOL:${CHOREO_ENABLE_ASSERTS}>,on,off>, sanitizers $<IF:$<BOOL:${CHOREO_SANITIZE}>,address+undefined,$<IF:$<BOOL:${CHOREO_SANITIZE_THREAD}>,thread,off>>, ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")

# ---- the installed package: find_package(Choreo) + choreo_add_plugin() ----
include(CMakePackageConfigHelpers)
install(TARGETS choreo_sdk EXPORT ChoreoTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT ChoreoTargets NAMESPACE choreo:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Choreo)
configure_package_config_file(cmake/ChoreoConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ChoreoConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Choreo)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ChoreoConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ChoreoConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/ChoreoConfigVersion.cmake cmake/ChoreoPlugin.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Choreo)
