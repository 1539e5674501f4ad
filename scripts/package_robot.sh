#!/usr/bin/env bash
# The robot package (issue 9): configure the robot build (no MuJoCo, no EGL, no viewer, no tests),
# build forager-bupimo and libforager_priority.so, make the .deb with CPack, show its control
# fields and files, unpack it into a scratch root and check that the installed forager-bupimo
# runs (--help) and, on a two-tick synthetic recording, finds the installed controller library
# through its default path (<prefix>/bin/../lib/libforager_priority.so).
#
#   scripts/package_robot.sh [BUILD_DIR]        (default build-robot)
#   BUILD_DIR may already hold a configured build (scripts/cross_arm64.sh passes build-arm64 with
#   FORAGER_PACKAGE_NO_RUN=1: a foreign-architecture package is listed but not run).
#
# Needs cmake, g++, dpkg-dev (dpkg-shlibdeps computes Depends:) and the robot build's -dev
# packages (scripts/setup.sh, bridge/README.md). Output: BUILD_DIR/forager-bupimo_*_<arch>.deb.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build-robot}"
jobs="${FORAGER_JOBS:-2}"

if [[ ! -f "$build/CMakeCache.txt" ]]; then
  cmake -S . -B "$build" -DFORAGER_BUILD_PLUGIN=OFF -DFORAGER_BUILD_VIEWER=OFF \
        -DFORAGER_BUILD_TESTS=OFF -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$build" -j"$jobs" --target forager-bupimo forager_priority
(cd "$build" && cpack -G DEB)

deb="$(ls -t "$build"/forager-bupimo_*.deb | head -n1)"
echo "== $deb"
dpkg-deb -I "$deb"
dpkg-deb -c "$deb"
depends="$(dpkg-deb -f "$deb" Depends)"
[[ -n "$depends" ]] || { echo "package_robot: no Depends: in $deb" >&2; exit 1; }

if [[ "${FORAGER_PACKAGE_NO_RUN:-0}" == 1 ]]; then
  echo "package_robot: $deb built (not run: FORAGER_PACKAGE_NO_RUN=1)"
  exit 0
fi

root="$(mktemp -d)"
trap 'rm -rf "$root"' EXIT
dpkg -x "$deb" "$root"
"$root/usr/bin/forager-bupimo" --help > /dev/null
echo "package_robot: installed forager-bupimo --help OK"

# A two-tick recording (grey 64x48 PNGs written without any image library) replayed by the
# installed binary with no --controller: it must load $root/usr/lib/libforager_priority.so.
rec="$root/rec"
python3 scripts/synthetic_recording.py "$rec"
env -u FORAGER_CONTROLLER "$root/usr/bin/forager-bupimo" --replay "$rec" --fast \
    --config "$root/usr/share/forager-bupimo/config/bupimo.json" --out "$root/out"
grep -q "$root/usr/bin/../lib/libforager_priority.so\|$root/usr/lib/libforager_priority.so" \
    "$root/out/run.json" || { echo "package_robot: run.json names another controller:" >&2;
                              cat "$root/out/run.json" >&2; exit 1; }
echo "package_robot: installed forager-bupimo replayed with the installed controller library"
echo "package_robot: OK $deb"
