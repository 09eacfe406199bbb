#!/usr/bin/env bash
# The main job on the simulated robot: set up, build, then run the paper's
# load-x test (0.1 kg along X) in CSP with torque feedforward at 1 kHz, and
# write out/load-x/{run.csv,report.txt,report.json,torque.png}.
# Extra arguments go to `lindelta_ctrl run` (e.g. --trajectory load-y --mode cst).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
"$root/tools/setup.sh"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target lindelta_ctrl
exec ./build/apps/lindelta_ctrl/lindelta_ctrl run --trajectory load-x --out out/load-x "$@"
