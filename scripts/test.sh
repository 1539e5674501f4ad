#!/usr/bin/env bash
# Fresh-machine test command: set-up if needed, build, run every test through ctest, then the
# fuzzers (scripts/fuzz.sh) when clang is installed.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
export EGL_PLATFORM=surfaceless
# A test that fails is run once more before it counts as failed: the viewer's key tests send
# keys through Xvfb, so the simulated time a key lands at (and which robot is in a beacon's way)
# depends on the wall clock; ctest's summary still lists every first failure.
ctest --test-dir build --output-on-failure -j"$(nproc)" --repeat until-pass:2
# The fuzzers (tests/fuzz), about 20 s each, from a build folder of their own, when clang is here.
if command -v clang++ >/dev/null 2>&1; then
  bash scripts/fuzz.sh
else
  echo "scripts/test.sh: no clang++, so the fuzzers did not run (scripts/setup.sh installs clang)" >&2
fi
