#!/usr/bin/env bash
# lindelta_simdrives refuses a bad fault script before it touches a CAN
# interface (so this runs on any host): exit 3 and one line "file:line: key: what".
set -euo pipefail
simdrives=$1 source=$2 dir=$3
mkdir -p "$dir"
expect() {  # expect STATUS TEXT ARGS...: the program exits STATUS and says TEXT on stderr
  local status=$1 text=$2 rc=0; shift 2
  "$simdrives" --config "$source/config/lindelta.yaml" "$@" >"$dir/out.txt" 2>"$dir/err.txt" || rc=$?
  [ "$rc" -eq "$status" ] || { echo "exit $rc, not $status, for $*:"; cat "$dir/err.txt"; exit 1; }
  grep -qF -- "$text" "$dir/err.txt" || { echo "no '$text' for $*:"; cat "$dir/err.txt"; exit 1; }
}
printf 'faults:\n  - {at: 1, node: 2, fault: silence}\n  - {at: 2, node: 5, fault: silence}\n' >"$dir/node.yaml"
expect 3 "lindelta_simdrives: $dir/node.yaml:3: faults[1].node: 5 is none of the simulated drives (1, 2, 3)" --faults "$dir/node.yaml"
printf 'faults:\n  - {cycle: 10, node: 2, fault: emcy}\n' >"$dir/code.yaml"
expect 3 "$dir/code.yaml:2: faults[0].code: missing (required)" --faults "$dir/code.yaml"
printf 'faults:\n  - {cycle: 10, node: 2, fault: melt}\n' >"$dir/kind.yaml"
expect 3 "$dir/kind.yaml:2: faults[0].fault: unknown fault 'melt'" --faults "$dir/kind.yaml"
expect 3 "$dir/none.yaml" --faults "$dir/none.yaml"
expect 2 "--faults needs a value" --faults
"$simdrives" --help | grep -q -- "--faults FILE"
echo "lindelta_simdrives refuses bad fault scripts"
