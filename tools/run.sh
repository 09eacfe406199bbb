#!/usr/bin/env bash
# The main job on the simulated robot: set up, build, then run the paper's
# load-x test (0.1 kg along X) in CSP with torque feedforward at 1 kHz, and
# write out/load-x/{run.csv,report.txt,report.json,torque.png}.
# Arguments go to `lindelta_ctrl run` and replace the defaults, e.g.
#   tools/run.sh --trajectory load-y --mode cst --out out/load-y-cst
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
"$root/tools/setup.sh"
ruckig_prefix=$(tools/ruckig/setup.sh build)  # Ruckig from PyPI, for the jerk-limited profiles
# Pinocchio from PyPI, for sim.engine: pinocchio (the simulated robot integrated
# by Pinocchio); without it the program still runs, and refuses that engine in one line.
pin_prefix=$(tools/pinocchio/setup.sh build) || { pin_prefix=""; echo "tools/run.sh: Pinocchio not installed: sim.engine: pinocchio unavailable" >&2; }
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DLINDELTA_RUCKIG_PREFIX="$ruckig_prefix" \
  -DLINDELTA_PINOCCHIO_PREFIX="$pin_prefix" >/dev/null
cmake --build build -j"$(nproc)" --target lindelta_ctrl
args=("$@")
has() { local a; for a in "${args[@]}"; do [ "$a" = "$1" ] && return 0; done; return 1; }
trajectory=load-x
for ((i = 0; i < ${#args[@]}; i++)); do [ "${args[i]}" = --trajectory ] && trajectory=${args[i + 1]:-load-x}; done
has --trajectory || args=(--trajectory "$trajectory" "${args[@]}")
# Its own default folder is replaced run after run; a folder you name must be new or empty (or --force).
has --out || args=(--out "out/$trajectory" --force "${args[@]}")
exec ./build/apps/lindelta_ctrl/lindelta_ctrl run "${args[@]}"
