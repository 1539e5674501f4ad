# Tests of plugin/.

forager_add_test(NAME plugin_operator_test SOURCES operator_test.cc LIBS forager_plugin)

# Spherical camera through EGL (Mesa's surfaceless llvmpipe is enough: no GPU needed).
forager_add_test(NAME spherical_renderer_test SOURCES spherical_renderer_test.cc
                 LIBS forager_plugin LABELS plugin egl TIMEOUT 600)

# In-loop: real controller library, physics and rendering on the project's scenes, through the
# public test API (forager_testing, include/forager/testing.h), which has its own tests too.
forager_add_test(NAME plugin_closed_loop_test SOURCES closed_loop_test.cc ../common/process.cc
                 LIBS forager_testing TIMEOUT 1200)
add_dependencies(plugin_closed_loop_test forager forager_priority)
forager_add_test(NAME plugin_world_rules_test SOURCES world_rules_test.cc LIBS forager_testing)
add_dependencies(plugin_world_rules_test forager_priority)
forager_add_test(NAME plugin_testing_api_test SOURCES testing_api_test.cc ../common/process.cc
                 LIBS forager_testing)
add_dependencies(plugin_testing_api_test forager_priority)
forager_add_test(NAME plugin_beacon_contacts_test SOURCES beacon_contacts_test.cc
                 LIBS forager_testing)
add_dependencies(plugin_beacon_contacts_test forager_priority)

# The live viewer's keyboard operator and timeline recorder (no display needed).
if(TARGET forager_viewer)
  forager_add_test(NAME plugin_keyboard_operator_test SOURCES keyboard_operator_test.cc
                   LIBS forager_viewer)
  forager_add_test(NAME plugin_keyboard_operator_loop_test
                   SOURCES keyboard_operator_loop_test.cc ../common/process.cc
                   LIBS forager_viewer forager_testing)
  add_dependencies(plugin_keyboard_operator_loop_test forager_priority)
endif()

# The Bupimo in the loop (issue 9): doughnut camera, AprilTag wall markers, one forager.
forager_add_test(NAME plugin_bupimo_loop_test SOURCES bupimo_loop_test.cc ../common/process.cc
                 LIBS forager_testing opencv_imgcodecs LABELS plugin egl TIMEOUT 600)
add_dependencies(plugin_bupimo_loop_test forager forager_priority)

# The C entry point (plugin.h) through a host program written as an outside user would: C,
# mujoco.h and plugin.h only, both ways of attaching (issue 17).
add_executable(plugin_c_host plugin_c_host.c)
target_link_libraries(plugin_c_host PRIVATE forager_plugin mujoco::mujoco m)
set_target_properties(plugin_c_host PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
target_compile_options(plugin_c_host PRIVATE -Wall -Wextra -Wpedantic)
add_dependencies(plugin_c_host forager_priority)
add_test(NAME plugin_c_host COMMAND plugin_c_host WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(plugin_c_host PROPERTIES LABELS "plugin;egl" TIMEOUT 300
                     ENVIRONMENT "EGL_PLATFORM=surfaceless")

# The scene's <custom> reader on what its fuzzer found (tests/fuzz/fuzz_scene_custom.cc).
forager_add_test(NAME plugin_scene_config_test SOURCES scene_config_test.cc LIBS forager_plugin)

# The thesis' sighting ranges through the renderer and the vision (forager bench --mode markers).
forager_add_test(NAME plugin_marker_sweep_test SOURCES marker_sweep_test.cc LIBS forager_plugin
                 LABELS plugin egl)

# Geometric perception against the rendered camera on states of real thesis runs.
forager_add_test(NAME plugin_geometric_sensor_test SOURCES geometric_sensor_test.cc
                 ../common/process.cc LIBS forager_testing TIMEOUT 900)
add_dependencies(plugin_geometric_sensor_test forager_priority)

# The Bupimo's Pixy camera in simulation (forager/pixy_camera.h).
forager_add_test(NAME plugin_pixy_camera_test SOURCES pixy_camera_test.cc
                 LIBS forager_plugin opencv_imgcodecs LABELS plugin egl)
