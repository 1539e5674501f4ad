#!/usr/bin/env bash
# ctest install_example_test (issue 19): installs this build into a temporary prefix, builds
# examples/my_controller against that prefix from a clean build folder, runs its in-loop tests,
# and runs the installed forager on an installed scene, with the default controller and with the
# example's, alone and in a batch, from a folder that holds no scenes.
#
#   tests/package/example_against_install.sh BUILD_DIR [SOURCE_DIR]
#
# Reuses BUILD_DIR's artefacts (cmake --install); builds only the example's two sources.
set -euo pipefail
build="$(cd "$1" && pwd)"
src="$(cd "${2:-$(dirname "$0")/../..}" && pwd)"
jobs="${FORAGER_JOBS:-2}"
export EGL_PLATFORM="${EGL_PLATFORM:-surfaceless}"
unset FORAGER_CONTROLLER

tmp="$(mktemp -d "${TMPDIR:-/tmp}/forager-install.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
prefix="$tmp/prefix"
fail() { echo "install_example_test: $*" >&2; exit 1; }

echo "== cmake --install $build --prefix $prefix"
cmake --install "$build" --prefix "$prefix" > "$tmp/install.log"
for f in bin/forager bin/forager-bupimo lib/libforager_plugin.so lib/libforager_priority.so \
         lib/libforager_testing.a include/forager/controller_abi.h include/forager/testing.h \
         lib/cmake/forager/forager-config.cmake lib/cmake/forager/forager-config-version.cmake \
         lib/cmake/forager/forager-targets.cmake share/forager/models/thesis_hsi.xml \
         share/forager/models/params/simbot.json share/forager/models/operator/scripted.json \
         share/forager/models/textures/nest_marker.png share/forager/models/testing/split.xml \
         share/forager/examples/my_controller/CMakeLists.txt; do
  [[ -e "$prefix/$f" ]] || fail "the install lacks $f"
done
echo "installed $(find "$prefix" -type f | wc -l) files"

echo "== the example, against $prefix, from a clean build folder"
cmake -S "$src/examples/my_controller" -B "$tmp/example" -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_BUILD_TYPE=Release > "$tmp/configure.log" || { cat "$tmp/configure.log"; exit 1; }
grep "forager 0" "$tmp/configure.log"
grep -q "forager_DIR:PATH=$prefix/lib/cmake/forager" "$tmp/example/CMakeCache.txt" ||
  fail "the example found another forager: $(grep forager_DIR "$tmp/example/CMakeCache.txt")"
cmake --build "$tmp/example" -j"$jobs" > "$tmp/build.log" 2>&1 || { cat "$tmp/build.log"; exit 1; }
# The test program runs on the installed library, not on the build tree's.
plugin="$(ldd "$tmp/example/nearest_beacon_test" | awk '/libforager_plugin/ {print $3}')"
[[ "$plugin" == "$prefix/lib/libforager_plugin.so" ]] || fail "the test links $plugin"
(cd "$tmp" && ctest --test-dir "$tmp/example" --output-on-failure)

echo "== the installed forager, from a folder without scenes"
cd "$tmp"
set +e
"$prefix/bin/forager" run thesis_hsi.xml --max-time 2 --out "$tmp/run_default" --quiet
rc=$?
mine="$tmp/example/libnearest_beacon.so"
"$prefix/bin/forager" run testing/single_forager.xml --controller "$mine" \
    --params "$src/examples/my_controller/params.json" --max-time 5 --out "$tmp/run_mine" --quiet
rc2=$?
FORAGER_CONTROLLER="$mine" "$prefix/bin/forager" batch \
    --scene "$prefix/share/forager/models/testing/single_forager.xml" --runs 1 --jobs 1 \
    --max-time 5 --out "$tmp/batch" > "$tmp/batch.log" 2>&1
rc3=$?
set -e
[[ $rc == 3 && $rc2 == 3 ]] || fail "forager run exited $rc and $rc2 (3: stopped by --max-time)"
[[ $rc3 == 3 ]] || { cat "$tmp/batch.log"; fail "forager batch exited $rc3 (3: incomplete runs)"; }
python3 - "$prefix" "$tmp" <<'PY'
import json, sys
prefix, tmp = sys.argv[1], sys.argv[2]
def run(path):
    with open(path) as f:
        return json.load(f)
d = run(tmp + "/run_default/run.json")
assert d["scene"] == prefix + "/share/forager/models/thesis_hsi.xml", d["scene"]
assert d["software"]["controller_path"] == prefix + "/lib/libforager_priority.so", d["software"]
assert d["settings"]["params"] == prefix + "/share/forager/models/params/simbot.json", d["settings"]
for name in ("run_mine", "batch/single_forager/run_0"):
    r = run("%s/%s/run.json" % (tmp, name))
    assert r["software"]["controller"] == "nearest_beacon", (name, r["software"])
    assert r["status"] == "incomplete", (name, r["status"])
print("installed forager run: scene %s, controller %s" % (d["scene"],
                                                         d["software"]["controller_path"]))
print("forager run --controller and FORAGER_CONTROLLER=... forager batch ran nearest_beacon")
PY
echo "install_example_test: OK"
