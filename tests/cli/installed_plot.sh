#!/usr/bin/env bash
# The installed lindelta_ctrl draws its plot with the script of its own data
# folder (PREFIX/share/lindelta), never the build machine's source tree: it
# works installed, and fails naming that folder once the script is removed.
# usage: installed_plot.sh BUILD_DIR WORK_DIR
set -euo pipefail
build=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
ctrl="$work/prefix/bin/lindelta_ctrl"
script="$work/prefix/share/lindelta/plot_torque.py"
test -x "$ctrl" && test -f "$script"
"$build/apps/lindelta_ctrl/lindelta_ctrl" --config "$(dirname "$0")/../../config/lindelta.yaml" run --no-pace \
  --no-realtime --no-plot --duration 0.2 --out "$work/run" >/dev/null
"$ctrl" plot "$work/run"
test -s "$work/run/torque.png"
rm "$work/run/torque.png" "$script"
rc=0
err=$("$ctrl" plot "$work/run" 2>&1) || rc=$?
echo "$err"
[ "$rc" -eq 9 ] || { echo "FAIL: status $rc, not 9"; exit 1; }
grep -qF "$script" <<<"$err" || { echo "FAIL: the message does not name $script"; exit 1; }
[ ! -e "$work/run/torque.png" ] || { echo "FAIL: drew the plot without its installed script"; exit 1; }
rm -rf "$work"
echo "ok: the installed program uses its own data folder"
