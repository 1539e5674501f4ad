# The Bupimo bridge: forager-bupimo runs the controller library on the robot (serial Zumo 32U4,
# V4L2 camera, PCA9685 servo HAT, Pixy). Needs no MuJoCo and no EGL; loads the controller only
# through forager_controller_loader.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)

# The wire format and the Zumo firmware's logic: header-only, shared with the AVR sketch.
add_library(forager_zumo_protocol INTERFACE)
target_include_directories(forager_zumo_protocol INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)

# The testable parts: serial port, Zumo link, Pixy parser, PCA9685, config, robot I/O, loop.
add_library(forager_bridge STATIC
  src/bridge_config.cc
  src/bupimo_io.cc
  src/bupimo_loop.cc
  src/emergency_stop.cc
  src/pca9685.cc
  src/pixy.cc
  src/serial_port.cc
  src/zumo_link.cc)
target_link_libraries(forager_bridge
  PUBLIC forager_zumo_protocol forager_controller_loader forager_common opencv_core opencv_imgproc
         opencv_imgcodecs opencv_videoio nlohmann_json::nlohmann_json Threads::Threads)
forager_target_warnings(forager_bridge)

add_executable(forager-bupimo src/main.cc)
target_link_libraries(forager-bupimo PRIVATE forager_bridge forager_atomic_file CLI11::CLI11)
forager_target_warnings(forager-bupimo)

# Installed with the robot package (top-level CPack block): <prefix>/bin/forager-bupimo, and the
# example bridge config and doughnut calibration under <prefix>/share/forager-bupimo/config.
install(TARGETS forager-bupimo RUNTIME DESTINATION bin COMPONENT robot)
install(FILES config/bupimo.json config/calibration.json
        DESTINATION share/forager-bupimo/config COMPONENT robot)
# The Zumo sketch, with the two shared headers as real files where the source tree has a symlink.
install(FILES firmware/zumo_bridge/zumo_bridge.ino
        DESTINATION share/forager-bupimo/firmware/zumo_bridge COMPONENT robot)
install(FILES include/forager/zumo_protocol.h include/forager/zumo_firmware_core.h
        DESTINATION share/forager-bupimo/firmware/zumo_bridge/src/forager COMPONENT robot)
