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

# The shared file pieces: SHA-256 (NIST vectors) and the one atomic writer.
forager_add_test(NAME controller_files_test SOURCES files_test.cc
                 LIBS forager_controller_core LABELS controller)
