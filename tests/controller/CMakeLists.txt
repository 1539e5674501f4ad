# Tests of controller/.

forager_add_test(NAME spherical_map_test SOURCES spherical_map_test.cc
                 LIBS forager_controller_core LABELS controller)

# Vision: colour blobs, regions, profiles, parameters, AprilTag 16h5, golden images.
forager_add_test(NAME controller_vision_test SOURCES vision_test.cc vision_params_test.cc
                 vision_golden_test.cc LIBS forager_controller_core ${OpenCV_LIBS}
                 LABELS controller)
forager_add_test(NAME controller_apriltag_test SOURCES apriltag_test.cc
                 LIBS forager_controller_core ${OpenCV_LIBS} LABELS controller)

# Behaviours (Algorithms 5.1-5.4), parameters, metrics, and the controller library behind the
# C ABI.
forager_add_test(NAME controller_forager_test SOURCES forager_test.cc
                 LIBS forager_controller_core LABELS controller)
forager_add_test(NAME controller_params_test SOURCES params_test.cc
                 LIBS forager_controller_core LABELS controller)
forager_add_test(NAME controller_metrics_test SOURCES metrics_test.cc
                 LIBS forager_controller_core LABELS controller)
# Loads build/lib/libforager_priority.so through controller_abi.h and the loader alone.
forager_add_test(NAME controller_abi_test SOURCES abi_priority_test.cc
                 LIBS forager_controller_loader LABELS controller)
add_dependencies(controller_abi_test forager_priority)

# Hostile controller libraries (issue 17, item 11): one C source, one library per broken
# promise, in build/tests/hostile/libhostile_<name>.so. Loaded through the real loader by
# controller_loader_test here and by the CLI's and the bridge's tests.
set(FORAGER_HOSTILE_CONTROLLERS null_name bad_event_name unterminated_error null_last_error
    step_fails nan_speed detail next_abi)
foreach(name ${FORAGER_HOSTILE_CONTROLLERS})
  add_library(hostile_${name} SHARED hostile/hostile_controller.c)
  string(TOUPPER ${name} upper)
  target_compile_definitions(hostile_${name} PRIVATE HOSTILE_${upper})
  target_link_libraries(hostile_${name} PRIVATE forager_controller_abi m)
  set_target_properties(hostile_${name} PROPERTIES
    C_VISIBILITY_PRESET hidden LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/hostile)
  list(APPEND FORAGER_HOSTILE_TARGETS hostile_${name})
endforeach()
add_custom_target(forager_hostile_controllers DEPENDS ${FORAGER_HOSTILE_TARGETS})

forager_add_test(NAME controller_loader_test SOURCES controller_loader_test.cc
                 LIBS forager_controller_loader LABELS controller)
add_dependencies(controller_loader_test forager_hostile_controllers forager_priority)

# What the parts share (forager_common): CSV, the settings reader, file reads, image headers.
forager_add_test(NAME controller_common_test
                 SOURCES csv_test.cc json_reader_test.cc image_header_test.cc
                 LIBS forager_common LABELS controller)

# The shared file pieces: SHA-256 (NIST vectors) and the one atomic writer.
forager_add_test(NAME controller_files_test SOURCES files_test.cc
                 LIBS forager_controller_core LABELS controller)
