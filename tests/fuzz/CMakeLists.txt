# libFuzzer targets (issue 17), built with -DFORAGER_BUILD_FUZZ=ON in a build folder of their own
# configured with clang (scripts/test.sh: build-fuzz/). Each one compiles the sources it fuzzes
# with the fuzzer's coverage instrumentation, AddressSanitizer and UndefinedBehaviorSanitizer
# (the top-level CMakeLists.txt adds the flags), and runs as a ctest case labelled `fuzz` for
# FORAGER_FUZZ_SECONDS on a working copy of its committed seed corpus (corpus/<target>/).
#
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DFORAGER_BUILD_FUZZ=ON ...
#   cmake --build build-fuzz --target forager_fuzzers && ctest --test-dir build-fuzz -L fuzz
#
# A finding is written to build-fuzz/tests/fuzz/findings/<target>-crash-<sha1> (ctest fails);
# rerun it with `build-fuzz/tests/fuzz/<target> FILE`, fix it, add a regression test to the
# GoogleTest suites and the file to the seed corpus.
set(FORAGER_FUZZ_SECONDS 20 CACHE STRING "How long ctest runs each fuzzer, seconds")

include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
check_cxx_source_compiles(
  "#include <cstdint>\n#include <cstddef>\nextern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }"
  FORAGER_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_FLAGS)
if(NOT FORAGER_HAVE_LIBFUZZER)
  message(FATAL_ERROR "FORAGER_BUILD_FUZZ: ${CMAKE_CXX_COMPILER} cannot link -fsanitize=fuzzer "
                      "(Debian: apt-get install clang libclang-rt-14-dev)")
endif()
if(NOT TARGET mujoco::mujoco)
  find_package(mujoco REQUIRED)
endif()

set(SRC ${PROJECT_SOURCE_DIR})
add_custom_target(forager_fuzzers)
set(FORAGER_FUZZ_FINDINGS ${CMAKE_CURRENT_BINARY_DIR}/findings)
file(MAKE_DIRECTORY ${FORAGER_FUZZ_FINDINGS})

# forager_add_fuzzer(NAME name SOURCES ... [LIBS ...] [INCLUDES ...])
function(forager_add_fuzzer)
  cmake_parse_arguments(F "" "NAME" "SOURCES;LIBS;INCLUDES" ${ARGN})
  add_executable(${F_NAME} ${F_SOURCES})
  target_include_directories(${F_NAME} PRIVATE ${F_INCLUDES})
  target_link_libraries(${F_NAME} PRIVATE ${F_LIBS})
  target_link_options(${F_NAME} PRIVATE -fsanitize=fuzzer)
  add_dependencies(forager_fuzzers ${F_NAME})
  # A working corpus in the build folder (libFuzzer adds what it finds there), the committed
  # seeds read alongside.
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${F_NAME})
  file(MAKE_DIRECTORY ${work})
  add_test(NAME ${F_NAME}
           COMMAND ${F_NAME} -max_total_time=${FORAGER_FUZZ_SECONDS} -timeout=10
                   -rss_limit_mb=2048 -print_final_stats=1
                   -artifact_prefix=${FORAGER_FUZZ_FINDINGS}/${F_NAME}-
                   ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${F_NAME})
  set_tests_properties(${F_NAME} PROPERTIES LABELS fuzz
                       TIMEOUT 300 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1;UBSAN_OPTIONS=print_stacktrace=1")
endfunction()

# The Zumo's side of the wire format (header-only, as the AVR sketch compiles it).
forager_add_fuzzer(NAME fuzz_zumo_firmware SOURCES fuzz_zumo_firmware.cc
                   INCLUDES ${SRC}/bridge/include)
# The Pi's side: ZumoLink's receive path.
forager_add_fuzzer(NAME fuzz_zumo_host
                   SOURCES fuzz_zumo_host.cc ${SRC}/bridge/src/zumo_link.cc
                           ${SRC}/bridge/src/serial_port.cc ${SRC}/bridge/src/emergency_stop.cc
                   INCLUDES ${SRC}/bridge/include ${SRC}/controller/include)
# The Pixy UART block parser.
forager_add_fuzzer(NAME fuzz_pixy
                   SOURCES fuzz_pixy.cc ${SRC}/bridge/src/pixy.cc ${SRC}/bridge/src/serial_port.cc
                   INCLUDES ${SRC}/bridge/include ${SRC}/controller/include)
# The events.csv reader and the metrics.
forager_add_fuzzer(NAME fuzz_events_csv
                   SOURCES fuzz_events_csv.cc ${SRC}/controller/src/metrics.cc
                           ${SRC}/controller/src/events.cc
                   LIBS forager_common forager_atomic_file)
# The scene's <custom> reader on a compiled model.
forager_add_fuzzer(NAME fuzz_scene_custom
                   SOURCES fuzz_scene_custom.cc ${SRC}/plugin/src/scene_config.cc
                           ${SRC}/plugin/src/experiment_rules.cc ${SRC}/plugin/src/drive.cc
                           ${SRC}/plugin/src/mujoco_util.cc
                           ${SRC}/controller/src/spherical_map.cc ${SRC}/controller/src/profile.cc
                   INCLUDES ${SRC}/plugin/include ${SRC}/controller/include
                   LIBS mujoco::mujoco Eigen3::Eigen)
