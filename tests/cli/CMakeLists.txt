# Tests of the forager CLI, run as a child process like a user would.
add_library(forager_test_process STATIC ../common/process.cc)
target_compile_definitions(forager_test_process PRIVATE FORAGER_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(forager_test_process PUBLIC GTest::gtest)

forager_add_test(NAME cli_run_bad_input_test SOURCES run_bad_input_test.cc
                 LIBS forager_test_process)
add_dependencies(cli_run_bad_input_test forager)

# The live viewer on its own Xvfb, keys sent with xdotool (needs FORAGER_BUILD_VIEWER).
if(TARGET forager_viewer)
  forager_add_test(NAME cli_view_test SOURCES view_test.cc
                   LIBS forager_test_process nlohmann_json::nlohmann_json opencv_imgcodecs
                   LABELS viewer TIMEOUT 600)
  add_dependencies(cli_view_test forager forager_priority)
endif()

forager_add_test(NAME cli_batch_test SOURCES batch_test.cc
                 LIBS forager_test_process forager_batch forager_controller_core
                      nlohmann_json::nlohmann_json)
add_dependencies(cli_batch_test forager forager_priority)

forager_add_test(NAME cli_report_test SOURCES report_test.cc
                 LIBS forager_test_process forager_batch forager_controller_core
                      nlohmann_json::nlohmann_json)
add_dependencies(cli_report_test forager)

# forager render / forager bench (the spherical camera's tools; EGL through Mesa is enough).
forager_add_test(NAME cli_camera_tools_test SOURCES camera_tools_test.cc
                 LIBS forager_test_process opencv_imgcodecs LABELS egl TIMEOUT 600)
add_dependencies(cli_camera_tools_test forager)

# Untrusted input (issue 17): hostile controller libraries through `forager run`, an image whose
# header is too large through `forager detect`.
forager_add_test(NAME cli_untrusted_input_test SOURCES untrusted_input_test.cc
                 LIBS forager_test_process nlohmann_json::nlohmann_json LABELS egl TIMEOUT 600)
add_dependencies(cli_untrusted_input_test forager forager_hostile_controllers)

# Results never lost, mixed or trusted blindly (issue 17): --out checks, staged replacement,
# write errors, batch resumes and options, corrupt and mixed reports, provenance, input ranges,
# SIGHUP, --from.
forager_add_test(NAME cli_results_test SOURCES results_test.cc
                 LIBS forager_test_process forager_controller_core nlohmann_json::nlohmann_json
                 TIMEOUT 600)
add_dependencies(cli_results_test forager forager_priority)
target_compile_definitions(cli_results_test PRIVATE FORAGER_CMAKE_COMMAND="${CMAKE_COMMAND}")
