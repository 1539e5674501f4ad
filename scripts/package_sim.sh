#!/usr/bin/env bash
# The simulation package (issue 19): builds forager-sim_<version>_<arch>.deb with CPack from the
# main build, shows its control fields and files, unpacks it into a scratch root and uses it
# there, from a folder that holds no scenes:
#   - the installed `forager run` on the installed thesis HSI scene for 2 simulated seconds, with
#     the installed default controller;
#   - the installed copy of examples/my_controller built against the unpacked package
#     (find_package(forager) with CMAKE_PREFIX_PATH=<root>/usr) and its in-loop tests;
#   - the example's controller on the installed forager-bupimo's replay of a two-tick recording.
#
#   scripts/package_sim.sh [BUILD_DIR]        (default build; FORAGER_PACKAGE_NO_BUILD=1: do not
#                                              build first, as ctest package_sim_test runs it)
#
# Needs the build's -dev packages (scripts/setup.sh) and dpkg-dev (dpkg-shlibdeps computes
# Depends:). Output: BUILD_DIR/forager-sim_*_<arch>.deb.
set -euo pipefail
cd "$(dirname "$0")/.."
src="$(pwd)"
build="$(cd "${1:-build}" && pwd)"
jobs="${FORAGER_JOBS:-2}"
export EGL_PLATFORM="${EGL_PLATFORM:-surfaceless}"
unset FORAGER_CONTROLLER
fail() { echo "package_sim: $*" >&2; exit 1; }

grep -q "^FORAGER_BUILD_PLUGIN:BOOL=ON" "$build/CMakeCache.txt" ||
  fail "$build is not a simulation build (FORAGER_BUILD_PLUGIN=ON)"
if [[ "${FORAGER_PACKAGE_NO_BUILD:-0}" != 1 ]]; then
  cmake --build "$build" -j"$jobs" --target forager forager_plugin forager_priority \
        forager_testing forager-bupimo
fi

tmp="$(mktemp -d "${TMPDIR:-/tmp}/forager-sim.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
(cd "$tmp" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$tmp/out" \
   > "$tmp/cpack.log" 2>&1) || { cat "$tmp/cpack.log"; fail "cpack failed"; }
deb="$(ls "$tmp"/out/forager-sim_*.deb)"
cp "$deb" "$build/"
deb="$build/$(basename "$deb")"
echo "== $deb"
dpkg-deb -I "$deb"
dpkg-deb -c "$deb" | awk '{print $6}' | grep -v '/$' | sed 's|^\./||' > "$tmp/files.txt"
echo "$(wc -l < "$tmp/files.txt") files, among them:"
grep -E 'bin/|\.so$|\.a$|cmake/|thesis_.*\.xml$' "$tmp/files.txt"
depends="$(dpkg-deb -f "$deb" Depends)"
[[ "$depends" == *libmujoco* && "$depends" == *libopencv* && "$depends" == *libegl* ]] ||
  fail "Depends: lacks MuJoCo, OpenCV or EGL: $depends"

root="$tmp/root"
dpkg -x "$deb" "$root"
usr="$root/usr"
cd "$tmp"  # no models/ here: the installed files must be found through the install itself

echo "== installed forager run thesis_hsi.xml"
set +e
"$usr/bin/forager" run thesis_hsi.xml --max-time 2 --out "$tmp/run" --quiet
rc=$?
set -e
[[ $rc == 3 ]] || fail "forager run exited $rc (3: stopped by --max-time)"
python3 - "$usr" "$tmp/run/run.json" <<'PY'
import json, sys
usr, path = sys.argv[1], sys.argv[2]
r = json.load(open(path))
assert r["scene"] == usr + "/share/forager/models/thesis_hsi.xml", r["scene"]
assert r["software"]["controller_path"] == usr + "/lib/libforager_priority.so", r["software"]
assert r["settings"]["params"] == usr + "/share/forager/models/params/simbot.json", r["settings"]
print("package_sim: installed forager ran %s with %s (%s, %d robots, %.1f s simulated)" % (
    r["scene"], r["software"]["controller_path"], r["status"], len(r["settings"]["robots"]),
    r["sim_time_s"]))
PY

echo "== the installed example, built against the package"
example="$usr/share/forager/examples/my_controller"
cmake -S "$example" -B "$tmp/example" -DCMAKE_PREFIX_PATH="$usr" -DCMAKE_BUILD_TYPE=Release \
      > "$tmp/configure.log" || { cat "$tmp/configure.log"; exit 1; }
grep "forager 0" "$tmp/configure.log"
cmake --build "$tmp/example" -j"$jobs" > "$tmp/build.log" 2>&1 || { cat "$tmp/build.log"; exit 1; }
plugin="$(ldd "$tmp/example/nearest_beacon_test" | awk '/libforager_plugin/ {print $3}')"
[[ "$plugin" == "$usr/lib/libforager_plugin.so" ]] || fail "the example's tests link $plugin"
ctest --test-dir "$tmp/example" --output-on-failure

echo "== the example's controller on the installed forager-bupimo --replay"
rec="$tmp/rec"
python3 "$src/scripts/synthetic_recording.py" "$rec"
"$usr/bin/forager-bupimo" --replay "$rec" --fast --controller "$tmp/example/libnearest_beacon.so" \
    --config "$usr/share/forager-bupimo/config/bupimo.json" --out "$tmp/replay"
grep -q '"controller_name": "nearest_beacon"' "$tmp/replay/run.json" ||
  { cat "$tmp/replay/run.json"; fail "the replay ran another controller"; }
grep -q "experiment_start" "$tmp/replay/events.csv" || fail "the replay logged no events"
rows="$(wc -l < "$tmp/replay/events.csv")"
echo "package_sim: forager-bupimo --replay ran nearest_beacon: $rows rows in events.csv"
echo "package_sim: OK $deb"
