# Tests of plugin/.

forager_add_test(NAME plugin_operator_test SOURCES operator_test.cc LIBS forager_plugin)

# Spherical camera through EGL (Mesa's surfaceless llvmpipe is enough: no GPU needed).
forager_add_test(NAME spherical_renderer_test SOURCES spherical_renderer_test.cc
                 LIBS forager_plugin LABELS plugin egl TIMEOUT 600)

# In-loop: real controller library, physics and rendering on the project's scenes.
forager_add_test(NAME plugin_closed_loop_test SOURCES closed_loop_test.cc ../common/process.cc
                 LIBS forager_plugin TIMEOUT 1200)
add_dependencies(plugin_closed_loop_test forager forager_priority)
forager_add_test(NAME plugin_world_rules_test SOURCES world_rules_test.cc LIBS forager_plugin)
add_dependencies(plugin_world_rules_test forager_priority)

# The live viewer's keyboard operator and timeline recorder (no display needed).
if(TARGET forager_viewer)
  forager_add_test(NAME plugin_keyboard_operator_test SOURCES keyboard_operator_test.cc
                   LIBS forager_viewer)
endif()

# The Bupimo in the loop (issue 9): doughnut camera, AprilTag wall markers, one forager.
forager_add_test(NAME plugin_bupimo_loop_test SOURCES bupimo_loop_test.cc ../common/process.cc
                 LIBS forager_plugin opencv_imgcodecs LABELS plugin egl TIMEOUT 600)
add_dependencies(plugin_bupimo_loop_test forager forager_priority)
