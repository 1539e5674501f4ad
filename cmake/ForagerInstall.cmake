# The simulation side's install (issue 19): `cmake --install build --prefix P` puts
#
#   P/bin/forager                        the CLI (RUNPATH $ORIGIN/../lib)
#   P/bin/forager-bupimo                 the robot bridge (for replays on this machine)
#   P/lib/libforager_plugin.so           forager::plugin
#   P/lib/libforager_priority.so         the default controller (forager::priority)
#   P/lib/libforager_testing.a           forager::testing (include/forager/testing.h)
#   P/include/forager/*.h                the controller ABI, the plugin's and the test API's headers
#   P/lib/cmake/forager/                 forager-config.cmake, its version file, the targets
#   P/share/forager/models/              the scenes with params/, operator/, textures/, testing/
#   P/share/forager/examples/my_controller/   the out-of-tree controller example
#
# and the robot package's files (bridge/, controller/: COMPONENT robot). An out-of-tree project
# then does find_package(forager CONFIG REQUIRED) with CMAKE_PREFIX_PATH=P. Everything is found
# relative to P (install_paths.h), so P may move: the forager-sim package is this tree at /usr.
include(CMakePackageConfigHelpers)

set(FORAGER_CMAKE_DIR lib/cmake/forager)

# Installed programs find libforager_plugin.so next to their own ../lib.
set_target_properties(forager PROPERTIES INSTALL_RPATH "$ORIGIN/../lib")
set_target_properties(forager_priority PROPERTIES EXPORT_NAME priority)
set_target_properties(forager PROPERTIES EXPORT_NAME forager)

set(FORAGER_EXPORTED forager_controller_abi forager_plugin forager forager_priority)
if(TARGET forager_testing)
  list(APPEND FORAGER_EXPORTED forager_testing)
endif()
# forager_priority's file is installed by controller/ too (COMPONENT robot); this rule exports
# it and puts the same file in the same place for the simulation side.
install(TARGETS ${FORAGER_EXPORTED} EXPORT foragerTargets
        RUNTIME DESTINATION bin COMPONENT sim
        LIBRARY DESTINATION lib COMPONENT sim
        ARCHIVE DESTINATION lib COMPONENT sim)

# Headers: the plugin's public ones, the test API's, and the controller headers they include
# (controller_abi.h and robot_io.h come with the robot component).
install(FILES
        ${PROJECT_SOURCE_DIR}/plugin/include/forager/beacon_keys.h
        ${PROJECT_SOURCE_DIR}/plugin/include/forager/drive.h
        ${PROJECT_SOURCE_DIR}/plugin/include/forager/experiment_rules.h
        ${PROJECT_SOURCE_DIR}/plugin/include/forager/install_paths.h
        ${PROJECT_SOURCE_DIR}/plugin/include/forager/mujoco_util.h
        ${PROJECT_SOURCE_DIR}/plugin/include/forager/operator.h
        ${PROJECT_SOURCE_DIR}/plugin/include/forager/plugin.h
        ${PROJECT_SOURCE_DIR}/plugin/include/forager/scene_config.h
        ${PROJECT_SOURCE_DIR}/plugin/include/forager/spherical_renderer.h
        ${PROJECT_SOURCE_DIR}/plugin/include/forager/testing.h
        ${PROJECT_SOURCE_DIR}/plugin/include/forager/world.h
        ${PROJECT_SOURCE_DIR}/controller/include/forager/controller_loader.h
        ${PROJECT_SOURCE_DIR}/controller/include/forager/events.h
        ${PROJECT_SOURCE_DIR}/controller/include/forager/profile.h
        ${PROJECT_SOURCE_DIR}/controller/include/forager/spherical_map.h
        DESTINATION include/forager COMPONENT sim)

# Scenes and what they name (params/, operator/, textures/, the included robot classes), the
# test scenes, and the models' README; not the generator.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/ DESTINATION share/forager/models COMPONENT sim
        FILES_MATCHING PATTERN "*.xml" PATTERN "*.json" PATTERN "*.png" PATTERN "README.md"
        PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/my_controller
        DESTINATION share/forager/examples COMPONENT sim
        PATTERN "build*" EXCLUDE)

# The package config, its version file and the exported targets (forager::...).
install(EXPORT foragerTargets NAMESPACE forager:: FILE forager-targets.cmake
        DESTINATION ${FORAGER_CMAKE_DIR} COMPONENT sim)
file(STRINGS ${PROJECT_SOURCE_DIR}/controller/include/forager/controller_abi.h FORAGER_ABI_LINE
     REGEX "^#define FORAGER_CONTROLLER_ABI_VERSION [0-9]+")
string(REGEX REPLACE ".* ([0-9]+)$" "\\1" FORAGER_CONTROLLER_ABI_VERSION "${FORAGER_ABI_LINE}")
set(FORAGER_DATA_DIR share/forager)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/forager-config.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/forager-config.cmake
  INSTALL_DESTINATION ${FORAGER_CMAKE_DIR}
  PATH_VARS FORAGER_DATA_DIR)
# 0.x: a minor release may change the C++ API (the controller ABI has its own number).
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/forager-config-version.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/forager-config.cmake
              ${PROJECT_BINARY_DIR}/cmake/forager-config-version.cmake
        DESTINATION ${FORAGER_CMAKE_DIR} COMPONENT sim)
