# Tests of models/: the scenes compile, step cleanly and hold the thesis' numbers, and the
# committed files are what models/generate.py writes.

forager_add_test(NAME models_scenes_test SOURCES scenes_test.cc LIBS forager_plugin nlohmann_json::nlohmann_json
                 LABELS models)

find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  # The committed scene files equal the generator's output.
  add_test(NAME models_generate_check
           COMMAND ${Python3_EXECUTABLE} models/generate.py --check
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # The check really fails, naming the file, when a file differs (here: all are missing).
  add_test(NAME models_generate_check_names_stale_files
           COMMAND ${Python3_EXECUTABLE} models/generate.py --check
                   --out ${CMAKE_CURRENT_BINARY_DIR}/no_such_dir
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(models_generate_check_names_stale_files PROPERTIES
                       WILL_FAIL TRUE)
  set_tests_properties(models_generate_check models_generate_check_names_stale_files
                       PROPERTIES LABELS models)
  # Scenes from the command line (generate.py scene) load and run in the real forager, robots
  # apart and priorities as asked; bad combinations are refused by name.
  if(TARGET forager)
    add_test(NAME models_scene_cli_test
             COMMAND ${Python3_EXECUTABLE} tests/models/scene_cli_test.py $<TARGET_FILE:forager>
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(models_scene_cli_test PROPERTIES LABELS "models;egl" TIMEOUT 600
                         ENVIRONMENT "EGL_PLATFORM=surfaceless")
  endif()
else()
  message(WARNING "python3 not found: the models generator check is not registered")
endif()
