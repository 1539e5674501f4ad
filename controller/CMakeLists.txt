# The controller: vision, behaviours, events. Depends on OpenCV and apriltag only; knows nothing
# of MuJoCo or OpenGL.

# The ABI header alone: what hosts and controllers compile against. Installed as
# forager::controller_abi (cmake/ForagerInstall.cmake).
add_library(forager_controller_abi INTERFACE)
target_include_directories(forager_controller_abi INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(forager_controller_abi PROPERTIES EXPORT_NAME controller_abi)

# What every part shares, in both the simulation and the robot build: whole-file reads, the one
# strict JSON settings reader, RFC 4180 CSV cells and records, image sizes read from headers,
# UTF-8 checks.
add_library(forager_common STATIC src/text_file.cc src/json_reader.cc src/csv.cc
  src/image_header.cc src/utf8.cc)
target_include_directories(forager_common PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(forager_common PUBLIC nlohmann_json::nlohmann_json)
set_target_properties(forager_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
forager_target_warnings(forager_common)

# The host side of the ABI: dlopen()s a controller library. Used by the plugin and the bridge.
add_library(forager_controller_loader STATIC src/controller_loader.cc)
target_link_libraries(forager_controller_loader PUBLIC forager_controller_abi
                      PRIVATE forager_common ${CMAKE_DL_LIBS})
forager_target_warnings(forager_controller_loader)

# The controller's pure core (vision, behaviours, cube-to-sphere map): a static PIC library that
# the controller plugin, the simulator and the tests link. Each part appends its sources below
# with target_sources(forager_controller_core PRIVATE ...).
add_library(forager_controller_core STATIC)
target_include_directories(forager_controller_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(forager_controller_core PUBLIC forager_controller_abi forager_common
                      Eigen3::Eigen)
set_target_properties(forager_controller_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
forager_target_warnings(forager_controller_core)

# Spherical camera: cube faces to one equirectangular image (pure; no MuJoCo, no GL).
target_sources(forager_controller_core PRIVATE src/spherical_map.cc)

# Vision (thesis chapter 4): colour blobs, obstacle and gripper regions, AprilTag 16h5, profiles.
target_sources(forager_controller_core PRIVATE
  src/profile.cc
  src/vision_params.cc
  src/vision_colour.cc
  src/apriltag_detector.cc
  src/vision.cc)
target_link_libraries(forager_controller_core PUBLIC opencv_core opencv_imgproc
  nlohmann_json::nlohmann_json PRIVATE PkgConfig::APRILTAG)

# Behaviours (thesis 5.1-5.2), their parameters, the event vocabulary and the metrics parser
# (thesis 6.1-6.2).
target_sources(forager_controller_core PRIVATE
  src/events.cc src/params.cc src/forager.cc src/metrics.cc)

# Shared file pieces: SHA-256 (run provenance) and the one atomic writer, the latter its own
# dependency-free library so that the bridge (robot build) writes its run.json through it too.
add_library(forager_atomic_file STATIC src/atomic_file.cc)
target_include_directories(forager_atomic_file PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
forager_target_warnings(forager_atomic_file)
target_sources(forager_controller_core PRIVATE src/sha256.cc)
target_link_libraries(forager_controller_core PUBLIC forager_atomic_file)
target_link_libraries(forager_controller_core PUBLIC nlohmann_json::nlohmann_json)

# The priority forager as a loadable controller behind the C ABI (controller_abi.h):
# build/lib/libforager_priority.so. Only the ABI's functions are exported (version script).
add_library(forager_priority SHARED src/abi_priority.cc)
target_link_libraries(forager_priority PRIVATE forager_controller_core)
set_target_properties(forager_priority PROPERTIES
  C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/abi_priority.map)
target_link_options(forager_priority PRIVATE
  "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/abi_priority.map"
  "LINKER:--no-undefined")
forager_target_warnings(forager_priority)

# Installed with the robot package (top-level CPack block): the controller library next to
# forager-bupimo (<prefix>/lib, where ControllerLibrary::DefaultPath() looks: <exe>/../lib), the
# ABI headers a third-party controller compiles against, and the Bupimo parameter file.
install(TARGETS forager_priority LIBRARY DESTINATION lib COMPONENT robot)
install(FILES include/forager/controller_abi.h include/forager/robot_io.h
        DESTINATION include/forager COMPONENT robot)
install(FILES ${PROJECT_SOURCE_DIR}/models/params/bupimo.json
        DESTINATION share/forager-bupimo/params COMPONENT robot)

# Provenance of this build (forager/build_info.h): the git commit and whether the tree was
# dirty, regenerated on every build by cmake/BuildInfo.cmake (the header is replaced only when
# a value changed, so an unchanged tree recompiles nothing). Its own small library: a new
# commit recompiles one file and relinks what records provenance, nothing else.
set(FORAGER_BUILD_INFO_DIR ${PROJECT_BINARY_DIR}/generated)
set(FORAGER_BUILD_INFO_HEADER ${FORAGER_BUILD_INFO_DIR}/forager_build_info_values.h)
set(FORAGER_BUILD_INFO_COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DOUTPUT=${FORAGER_BUILD_INFO_HEADER} -P ${PROJECT_SOURCE_DIR}/cmake/BuildInfo.cmake)
file(MAKE_DIRECTORY ${FORAGER_BUILD_INFO_DIR})
execute_process(COMMAND ${FORAGER_BUILD_INFO_COMMAND})  # at configure time too
add_custom_target(forager_build_info_header
  COMMAND ${FORAGER_BUILD_INFO_COMMAND}
  BYPRODUCTS ${FORAGER_BUILD_INFO_HEADER}
  COMMENT "Recording the git commit of the build (cmake/BuildInfo.cmake)")
add_library(forager_build_info STATIC src/build_info.cc)
add_dependencies(forager_build_info forager_build_info_header)
target_include_directories(forager_build_info
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${FORAGER_BUILD_INFO_DIR})
forager_target_warnings(forager_build_info)
