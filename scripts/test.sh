#!/usr/bin/env bash
# Fresh-machine test command: set-up if needed, build, run every test through ctest, then the
# fuzzers (scripts/fuzz.sh) when clang is installed.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
export EGL_PLATFORM=surfaceless
ctest --test-dir build --output-on-failure -j"$(nproc)"
# The fuzzers (tests/fuzz), about 20 s each, from a build folder of their own, when clang is here.
if command -v clang++ >/dev/null 2>&1; then
  bash scripts/fuzz.sh
else
  echo "scripts/test.sh: no clang++, so the fuzzers did not run (scripts/setup.sh installs clang)" >&2
fi
