#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with clang in build-fuzz/ and runs each for
# FORAGER_FUZZ_SECONDS (default 20) through ctest (label fuzz). Extra arguments go to cmake.
# scripts/test.sh runs it when clang++ is installed (scripts/setup.sh installs it).
set -euo pipefail
cd "$(dirname "$0")/.."
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DFORAGER_BUILD_FUZZ=ON -DFORAGER_BUILD_TESTS=OFF -DFORAGER_BUILD_PLUGIN=OFF \
  -DFORAGER_BUILD_VIEWER=OFF -DFORAGER_FUZZ_SECONDS="${FORAGER_FUZZ_SECONDS:-20}" "$@"
cmake --build build-fuzz --target forager_fuzzers -j"$(nproc)"
ctest --test-dir build-fuzz -L fuzz --output-on-failure -j"$(nproc)"
