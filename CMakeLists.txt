cmake_minimum_required(VERSION 3.22)
project(forager VERSION 0.1.0 LANGUAGES C CXX)

# Options (all prefixed FORAGER_). The robot build sets FORAGER_BUILD_PLUGIN=OFF and needs only
# the controller's and the bridge's dependencies: no MuJoCo, no EGL, no GLFW.
option(FORAGER_BUILD_PLUGIN "Build the MuJoCo-side library, the simulator CLI and its tests" ON)
option(FORAGER_BUILD_BRIDGE "Build the Bupimo serial bridge (forager-bupimo)" ON)
option(FORAGER_BUILD_VIEWER "Build the live GLFW viewer (needs FORAGER_BUILD_PLUGIN)" ON)
option(FORAGER_BUILD_TESTS "Build the GoogleTest suites" ON)
# libFuzzer targets (tests/fuzz), in a build folder of their own configured with clang; every
# first-party source compiled there gets coverage instrumentation, ASan and UBSan.
option(FORAGER_BUILD_FUZZ "Build the libFuzzer targets (needs clang; see tests/fuzz)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Everything runnable lands in build/bin, libraries in build/lib.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

if(FORAGER_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FORAGER_BUILD_FUZZ needs clang: configure with CC=clang CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(ForagerHelpers)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(APRILTAG REQUIRED IMPORTED_TARGET apriltag)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# GoogleTest: the suites, and forager::testing (plugin/), which is built whenever it is found.
if(FORAGER_BUILD_TESTS)
  find_package(GTest REQUIRED)
elseif(FORAGER_BUILD_PLUGIN)
  find_package(GTest QUIET)
endif()

add_subdirectory(controller)
if(FORAGER_BUILD_PLUGIN)
  find_package(mujoco REQUIRED)
  find_package(OpenGL REQUIRED COMPONENTS EGL OpenGL)
  add_subdirectory(plugin)
  add_subdirectory(cli)
endif()
if(FORAGER_BUILD_BRIDGE)
  add_subdirectory(bridge)
endif()

if(FORAGER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FORAGER_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

# --- Install rules and the CMake package of the simulation side (cmake/ForagerInstall.cmake).
if(FORAGER_BUILD_PLUGIN)
  include(ForagerInstall)
endif()

# --- Debian packages: `cpack -G DEB` makes one package from what the build installs.
# The robot build (-DFORAGER_BUILD_PLUGIN=OFF) makes forager-bupimo_<version>_<arch>.deb (issue
# 9): /usr/bin/forager-bupimo, /usr/lib/libforager_priority.so (found by
# ControllerLibrary::DefaultPath(), <exe>/../lib), /usr/include/forager/{controller_abi,
# robot_io}.h, /usr/share/forager-bupimo/{config,params,firmware}; scripts/package_robot.sh.
# The simulation build makes forager-sim_<version>_<arch>.deb: the install of
# cmake/ForagerInstall.cmake at /usr, which holds all of forager-bupimo's files too (a
# workstation replays recordings), hence Provides/Replaces/Conflicts; scripts/package_sim.sh.
# Depends: from dpkg-shlibdeps (dpkg-dev) in both.
set(CPACK_GENERATOR "DEB" CACHE STRING "CPack generators")
set(CPACK_PACKAGE_VENDOR "forager")
set(CPACK_PACKAGE_CONTACT "forager maintainers <forager@localhost>")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
if(FORAGER_BUILD_PLUGIN)
  set(CPACK_PACKAGE_NAME "forager-sim")
  set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
      "Priority-based human-swarm foraging in MuJoCo: simulator, scenes and in-loop test API")
  set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
      "forager runs the thesis' priority-based human-swarm foraging experiments in MuJoCo: the\nforager CLI (run, batch, report, view, ...), libforager_plugin.so, the scenes under\n/usr/share/forager/models, the default controller libforager_priority.so, the controller ABI\nand in-loop test API headers with a CMake package (find_package(forager)), and\nforager-bupimo for replaying robot recordings.")
  set(CPACK_DEBIAN_PACKAGE_PROVIDES "forager-bupimo")
  set(CPACK_DEBIAN_PACKAGE_REPLACES "forager-bupimo")
  set(CPACK_DEBIAN_PACKAGE_CONFLICTS "forager-bupimo")
  # Headless rendering on a machine without a GPU: Mesa's EGL and llvmpipe (glvnd loads them at
  # run time, so dpkg-shlibdeps cannot see them).
  set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libegl-mesa0, libgl1-mesa-dri")
  # Building against the installed package (find_package(forager)): the -dev packages.
  set(CPACK_DEBIAN_PACKAGE_SUGGESTS
      "cmake, g++, libmujoco-dev, libeigen3-dev, libgtest-dev, libopencv-dev, nlohmann-json3-dev")
  # libforager_plugin.so is the package's own: dpkg-shlibdeps looks for it here.
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS "${PROJECT_BINARY_DIR}/lib")
else()
  set(CPACK_PACKAGE_NAME "forager-bupimo")
  set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
      "Priority-based foraging controller and serial bridge for the Bupimo robot")
  set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
      "forager-bupimo runs the priority forager controller library (the same sources and C ABI as\nthe MuJoCo simulation) on a Bupimo: Raspberry Pi camera under a Bubblescope, Zumo 32U4 over\nserial, gripper servo on a PCA9685 HAT, Pixy over UART.")
endif()
if(CMAKE_CROSSCOMPILING AND FORAGER_ARM64_SYSROOT)
  # A cross build against an unpacked sysroot (scripts/cross_arm64.sh) has no dpkg database of
  # the arm64 libraries for dpkg-shlibdeps: declare what it computes for a native bookworm build.
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS OFF)
  set(CPACK_DEBIAN_PACKAGE_DEPENDS
      "libapriltag3 (>= 3.1.7), libc6 (>= 2.35), libgcc-s1 (>= 3.0), libopencv-core406 (>= 4.6.0+dfsg), libopencv-imgcodecs406 (>= 4.6.0+dfsg), libopencv-imgproc406 (>= 4.6.0+dfsg), libopencv-videoio406 (>= 4.6.0+dfsg), libstdc++6 (>= 11)")
endif()
if(NOT CPACK_DEBIAN_PACKAGE_ARCHITECTURE)
  if(CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
    set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE "arm64")
  else()
    find_program(FORAGER_DPKG dpkg)
    if(FORAGER_DPKG)
      execute_process(COMMAND ${FORAGER_DPKG} --print-architecture
                      OUTPUT_VARIABLE CPACK_DEBIAN_PACKAGE_ARCHITECTURE
                      OUTPUT_STRIP_TRAILING_WHITESPACE)
    endif()
  endif()
endif()
include(CPack)
