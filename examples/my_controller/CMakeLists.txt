# An out-of-tree forager controller and its in-loop tests, built against an installed forager:
#
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/forager/prefix   (not needed for /usr)
#   cmake --build build -j2
#   EGL_PLATFORM=surfaceless ctest --test-dir build --output-on-failure
cmake_minimum_required(VERSION 3.22)
project(my_controller VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(forager 0.1 CONFIG REQUIRED COMPONENTS testing)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
find_package(nlohmann_json 3 REQUIRED)
message(STATUS "forager ${forager_VERSION} from ${forager_DIR}, controller ABI "
               "${forager_CONTROLLER_ABI_VERSION}, scenes in ${forager_DATA_DIR}/models")

# The controller: a shared library that exports the nine functions of controller_abi.h and
# nothing else (hidden visibility; the functions are marked visible in the source).
add_library(nearest_beacon SHARED nearest_beacon.cc)
target_link_libraries(nearest_beacon PRIVATE forager::controller_abi opencv_core opencv_imgproc
                      nlohmann_json::nlohmann_json)
set_target_properties(nearest_beacon PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_options(nearest_beacon PRIVATE "LINKER:--no-undefined")
target_compile_options(nearest_beacon PRIVATE -Wall -Wextra)

# Its in-loop tests: the real simulation, through forager/testing.h.
enable_testing()
add_executable(nearest_beacon_test tests/nearest_beacon_test.cc)
target_link_libraries(nearest_beacon_test PRIVATE forager::testing GTest::gtest_main)
target_compile_definitions(nearest_beacon_test PRIVATE
  MY_CONTROLLER="$<TARGET_FILE:nearest_beacon>"
  MY_PARAMS="${PROJECT_SOURCE_DIR}/params.json")
add_dependencies(nearest_beacon_test nearest_beacon)
include(GoogleTest)
gtest_discover_tests(nearest_beacon_test
  PROPERTIES ENVIRONMENT "EGL_PLATFORM=surfaceless" TIMEOUT 600)
