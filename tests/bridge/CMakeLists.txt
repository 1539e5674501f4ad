# Tests of bridge/. No hardware: pseudo-terminals stand in for the Zumo's serial port, a thread
# running the firmware core for the Zumo, OpenCV-drawn PNGs for the camera.
forager_add_test(NAME zumo_protocol_test SOURCES zumo_protocol_test.cc
                 LIBS forager_zumo_protocol LABELS bridge)
forager_add_test(NAME zumo_firmware_core_test SOURCES zumo_firmware_core_test.cc
                 LIBS forager_zumo_protocol LABELS bridge)

# The Arduino sketch itself, against host stand-ins of the Arduino and Zumo32U4 APIs.
forager_add_test(NAME zumo_sketch_test SOURCES zumo_sketch_test.cc
                 LIBS forager_zumo_protocol LABELS bridge)
target_include_directories(zumo_sketch_test PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/fake_arduino ${PROJECT_SOURCE_DIR}/bridge/firmware/zumo_bridge)
set_source_files_properties(zumo_sketch_test.cc PROPERTIES
  OBJECT_DEPENDS ${PROJECT_SOURCE_DIR}/bridge/firmware/zumo_bridge/zumo_bridge.ino)

# Ptys, a fake Zumo thread, recordings, child processes.
add_library(forager_bridge_test_util STATIC bridge_test_util.cc)
target_link_libraries(forager_bridge_test_util PUBLIC forager_zumo_protocol forager_common GTest::gtest
                      opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads)
forager_target_warnings(forager_bridge_test_util)

forager_add_test(NAME bridge_serial_link_test SOURCES serial_link_test.cc
                 LIBS forager_bridge forager_bridge_test_util LABELS bridge)
forager_add_test(NAME bridge_pixy_test SOURCES pixy_test.cc LIBS forager_bridge LABELS bridge)
forager_add_test(NAME bridge_pca9685_test SOURCES pca9685_test.cc LIBS forager_bridge
                 LABELS bridge)
forager_add_test(NAME bridge_config_test SOURCES bridge_config_test.cc
                 LIBS forager_bridge forager_bridge_test_util LABELS bridge)

# Replay, recording, SIGTERM and the loop, against the real controller library of this build.
forager_add_test(NAME bridge_replay_test SOURCES bupimo_replay_test.cc
                 LIBS forager_bridge forager_bridge_test_util forager_controller_core
                 LABELS bridge)
add_dependencies(bridge_replay_test forager-bupimo forager_hostile_controllers)
if(TARGET forager_priority)
  add_dependencies(bridge_replay_test forager_priority)
endif()

# The shared firmware headers compile for the ATmega32U4 (C++11, avr-libc, no C++ library) when
# avr-g++ is installed (Debian: gcc-avr avr-libc, which scripts/setup.sh installs).
find_program(FORAGER_AVR_GXX avr-g++)
if(FORAGER_AVR_GXX)
  add_test(NAME zumo_firmware_avr_compile
           COMMAND ${FORAGER_AVR_GXX} -std=gnu++11 -mmcu=atmega32u4 -Os -Wall -Wextra -Werror
                   -fno-exceptions -fno-rtti -I${PROJECT_SOURCE_DIR}/bridge/firmware/zumo_bridge
                   ${CMAKE_CURRENT_SOURCE_DIR}/avr_compile_check.cc -o
                   ${CMAKE_CURRENT_BINARY_DIR}/avr_compile_check.elf)
  set_tests_properties(zumo_firmware_avr_compile PROPERTIES LABELS bridge)
endif()

# Issue 9: the simulation's loader and forager-bupimo's replay load the same controller file
# (same checksum) and give the same commands on the same recorded observations.
forager_add_test(NAME bridge_same_controller_test SOURCES same_controller_test.cc
                 LIBS forager_bridge forager_bridge_test_util LABELS bridge)
add_dependencies(bridge_same_controller_test forager-bupimo)
if(TARGET forager_priority)
  add_dependencies(bridge_same_controller_test forager_priority)
endif()
