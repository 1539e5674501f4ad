# The MuJoCo-side library: spherical camera (EGL offscreen), the experiment host (world rules,
# one controller per robot through the C ABI, beacons, event log) and its C entry point
# (include/forager/plugin.h).
add_library(forager_plugin SHARED
  src/mujoco_util.cc
  src/drive.cc
  src/experiment_rules.cc
  src/marker_sweep.cc
  src/scene_config.cc
  src/world.cc
  src/operator.cc
  src/plugin_abi.cc
  src/run_record.cc
)
target_include_directories(forager_plugin PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(forager_plugin
  PUBLIC mujoco::mujoco forager_controller_loader forager_controller_core
  PRIVATE nlohmann_json::nlohmann_json OpenGL::EGL OpenGL::OpenGL forager_build_info)
# run_record.cc: the results writer records the version and the build's provenance.
target_link_libraries(forager_plugin PUBLIC nlohmann_json::nlohmann_json)
target_compile_definitions(forager_plugin PRIVATE FORAGER_VERSION="${PROJECT_VERSION}")
forager_target_warnings(forager_plugin)

# Spherical camera: its own EGL context, cube faces offscreen, one equirectangular image per
# robot (the resampling itself is forager::SphericalMap in forager_controller_core).
target_sources(forager_plugin PRIVATE src/egl_context.cc src/spherical_renderer.cc)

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
