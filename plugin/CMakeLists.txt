# The MuJoCo-side library: spherical camera (EGL offscreen), the experiment host (world rules,
# one controller per robot through the C ABI, beacons, event log), its C entry point
# (include/forager/plugin.h) and where the installed files lie (install_paths.h).
# Installed as forager::plugin (cmake/ForagerInstall.cmake): the controller's static libraries
# are inside it, so outside the build tree its interface is its headers, MuJoCo and Eigen.
add_library(forager_plugin SHARED
  src/mujoco_util.cc
  src/drive.cc
  src/experiment_rules.cc
  src/marker_sweep.cc
  src/scene_config.cc
  src/world.cc
  src/geometric_sensor.cc
  src/perception_agreement.cc
  src/operator.cc
  src/plugin_abi.cc
  src/run_record.cc
  src/install_paths.cc
)
target_include_directories(forager_plugin PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(forager_plugin
  PUBLIC mujoco::mujoco Eigen3::Eigen forager_controller_abi
         $<BUILD_INTERFACE:forager_controller_loader> $<BUILD_INTERFACE:forager_controller_core>
  PRIVATE nlohmann_json::nlohmann_json OpenGL::EGL OpenGL::OpenGL ${CMAKE_DL_LIBS}
          $<BUILD_INTERFACE:forager_build_info>)
set_target_properties(forager_plugin PROPERTIES EXPORT_NAME plugin)
# run_record.cc: the results writer records the version and the build's provenance.
target_compile_definitions(forager_plugin PRIVATE FORAGER_VERSION="${PROJECT_VERSION}")
forager_target_warnings(forager_plugin)

# The build tree has the install's layout for data too: build/share/forager/models is a link
# to the source's models/, so DataDir() (<libdir>/../share/forager) works from build/lib.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/forager)
if(NOT IS_SYMLINK ${PROJECT_BINARY_DIR}/share/forager/models)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/models ${PROJECT_BINARY_DIR}/share/forager/models
       SYMBOLIC)
endif()

# The public in-loop test API (include/forager/testing.h), forager::testing: static, so that a
# test program links exactly one GoogleTest, its own. Built when GoogleTest is found.
if(TARGET GTest::gtest)
  add_library(forager_testing STATIC src/testing.cc)
  target_link_libraries(forager_testing PUBLIC forager_plugin GTest::gtest)
  set_target_properties(forager_testing PROPERTIES EXPORT_NAME testing)
  forager_target_warnings(forager_testing)
endif()

# Spherical camera: its own EGL context, cube faces offscreen, one equirectangular image per
# robot (the resampling itself is forager::SphericalMap in forager_controller_core).
target_sources(forager_plugin PRIVATE src/egl_context.cc src/spherical_renderer.cc
                                     src/batched_faces.cc src/pixy_camera.cc)

# The live viewer (forager view): a GLFW window over the experiment, the keyboard operator and
# the operator timeline recorder. Its own library so that only it and the CLI link GLFW; the
# CLI links it and defines FORAGER_HAVE_VIEWER when it exists (cli/CMakeLists.txt).
if(FORAGER_BUILD_VIEWER)
  find_package(glfw3 3.3 REQUIRED)
  add_library(forager_viewer STATIC src/viewer.cc src/keyboard_operator.cc)
  target_include_directories(forager_viewer PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(forager_viewer
    PUBLIC forager_plugin
    PRIVATE glfw OpenGL::EGL OpenGL::OpenGL nlohmann_json::nlohmann_json opencv_imgproc
            opencv_imgcodecs)
  forager_target_warnings(forager_viewer)
endif()
