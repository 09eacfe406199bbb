#!/usr/bin/env bash
# Installs the already-built lindelta into a scratch prefix, then builds and
# runs projects that use it the ways a user would; any failure is this
# script's exit status (ctest sees it):
#  1. find_package(lindelta): every layer (lindelta::lindelta);
#  2. find_package(lindelta COMPONENTS model): Eigen only — no fmt, urdfdom
#     or yaml-cpp found by its configure nor on its link line;
#  3. a project with a Ruckig of its own that links lindelta::trajectory too:
#     one Ruckig in the link, and both give the same profile;
#  4. add_subdirectory(lindelta) with one layer, given its own Ruckig: no pip
#     runs; and with none at all the configure fails saying what to do
#     (LINDELTA_AUTO_SETUP is off for a subdirectory).
set -euo pipefail
build=$1 source=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "check_consumer.sh: $*" >&2; exit 1; }
# Runs a built consumer: its exit status and its torque line both decide.
run_consumer() {
  local out rc=0
  out=$("$1") || rc=$?
  echo "$out"
  [ "$rc" -eq 0 ] || fail "$1 exited with status $rc"
  grep -Eq '^(model only: )?tau = [-0-9.]+ [-0-9.]+ [-0-9.]+$' <<<"$out" || fail "$1 printed no torque line"
}
cmake --install "$build" --prefix "$work/prefix" >/dev/null
# Our warning flags are for our own targets: the package must not carry them.
if grep -q lindelta_warnings "$work"/prefix/lib*/cmake/lindelta/*.cmake; then fail "lindelta_warnings is exported by the installed package"; fi
# The wheel this build took Ruckig from.
ruckig=$(sed -n 's/^LINDELTA_RUCKIG_PREFIX:PATH=//p' "$build/CMakeCache.txt")
[ -n "$ruckig" ] || ruckig=$(ls -d "$build"/ruckig-venv/lib/python3*/site-packages 2>/dev/null | head -n 1)
[ -f "$ruckig/lib64/libruckig.a" ] || fail "no Ruckig wheel found for $build"

echo "1. find_package(lindelta), every layer"
cmake -S "$source/tests/consumer/project" -B "$work/installed" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/installed" >/dev/null
run_consumer "$work/installed/consumer"

echo "2. find_package(lindelta COMPONENTS model)"
cmake -S "$source/tests/consumer/model_only" -B "$work/model" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/model" >/dev/null
for pkg in fmt urdfdom yaml-cpp ruckig; do
  if grep -q "^${pkg}_DIR:PATH=/" "$work/model/CMakeCache.txt"; then fail "COMPONENTS model looked for $pkg"; fi
done
link=$(ninja -C "$work/model" -t commands model_only | tail -n 1)
echo "   link: $link"
for lib in fmt urdf yaml ruckig lindelta_trajectory lindelta_config; do
  case "$link" in *"$lib"*) fail "the link line of a COMPONENTS model consumer names $lib";; esac
done
run_consumer "$work/model/model_only"

echo "3. a Ruckig of the consumer's own beside lindelta::trajectory"
mkdir -p "$work/own-ruckig"  # the consumer's own build of it: the wheel's archive, without the cloud client
cp "$ruckig/lib64/libruckig.a" "$work/own-ruckig/"
ar d "$work/own-ruckig/libruckig.a" cloud_client.cpp.o
cmake -S "$source/tests/consumer/own_ruckig" -B "$work/ruckig" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DOWN_RUCKIG_LIB="$work/own-ruckig/libruckig.a" -DOWN_RUCKIG_INCLUDE="$ruckig/include" >/dev/null
cmake --build "$work/ruckig" >/dev/null
link=$(ninja -C "$work/ruckig" -t commands own_ruckig | tail -n 1)
case "$link" in *"$work/own-ruckig/libruckig.a"*) ;; *) fail "own_ruckig does not link its own Ruckig: $link";; esac
case "$link" in *lindelta/ruckig*) fail "own_ruckig links lindelta's Ruckig beside its own: $link";; esac
if nm -C "$work/prefix"/lib*/liblindelta_trajectory.a 2>/dev/null | grep -q ' T ruckig::'; then
  fail "liblindelta_trajectory.a defines Ruckig's symbols itself"
fi
"$work/ruckig/own_ruckig"

echo "4. add_subdirectory(lindelta), one layer"
cmake -S "$source/tests/consumer/project" -B "$work/subdir" -G Ninja -DLINDELTA_SOURCE="$source" \
  -DLINDELTA_BUILD_TESTS=OFF -DLINDELTA_BUILD_BENCH=OFF -DLINDELTA_BUILD_APPS=OFF -DLINDELTA_BUILD_EXAMPLES=OFF \
  -DLINDELTA_RUCKIG_PREFIX="$ruckig" >"$work/subdir.log"
# A set-up script leaves its venv in the build folder (a hint naming one in the log is fine).
if ls -d "$work/subdir"/*-venv >/dev/null 2>&1; then fail "add_subdirectory ran a set-up script: $(ls -d "$work/subdir"/*-venv)"; fi
cmake --build "$work/subdir" --target consumer >/dev/null
run_consumer "$work/subdir/consumer"
# Without any Ruckig: a clear error, no pip.
if cmake -S "$source/tests/consumer/project" -B "$work/noruckig" -G Ninja -DLINDELTA_SOURCE="$source" \
     -DLINDELTA_BUILD_TESTS=OFF -DLINDELTA_BUILD_BENCH=OFF -DLINDELTA_BUILD_APPS=OFF -DLINDELTA_BUILD_EXAMPLES=OFF \
     >"$work/noruckig.log" 2>&1; then
  fail "a subdirectory build without Ruckig configured"
fi
grep -q "lindelta needs Ruckig" "$work/noruckig.log" || fail "no Ruckig: not the expected message: $(tail -n 5 "$work/noruckig.log")"
if grep -q "running tools/ruckig/setup.sh" "$work/noruckig.log"; then fail "a subdirectory build ran pip"; fi
echo "check_consumer.sh: all consumers built and ran"
