# The forager CLI: one executable, build/bin/forager, one file per subcommand in commands/.
file(GLOB FORAGER_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cc)
add_executable(forager main.cc files.cc options.cc ${FORAGER_CLI_COMMANDS})
target_include_directories(forager PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(forager PRIVATE FORAGER_VERSION="${PROJECT_VERSION}")
# Subcommand files may use any first-party library; link what exists.
foreach(lib forager_plugin forager_controller_core forager_controller_loader)
  if(TARGET ${lib})
    target_link_libraries(forager PRIVATE ${lib})
  endif()
endforeach()
target_link_libraries(forager PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
forager_target_warnings(forager)
# `forager detect` (commands/detect.cc) reads image files; the controller itself never does.
target_link_libraries(forager PRIVATE opencv_imgcodecs)
# `forager batch` and `forager report` (commands/batch.cc, commands/report.cc): their pure parts
# (run plan, seeds, shards, statistics) in a small library that the tests link directly.
add_library(forager_batch STATIC batch_plan.cc report_stats.cc)
target_include_directories(forager_batch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
forager_target_warnings(forager_batch)
target_link_libraries(forager PRIVATE forager_batch)
# `forager view` (commands/view.cc) runs the live viewer when it was built
# (FORAGER_BUILD_VIEWER=ON); otherwise the command is still there and says it is not available.
if(TARGET forager_viewer)
  target_link_libraries(forager PRIVATE forager_viewer)
  target_compile_definitions(forager PRIVATE FORAGER_HAVE_VIEWER=1)
endif()
