#!/usr/bin/env bash
# A fault scripted into lindelta_simdrives --robot --faults on vcan0 stops
# `lindelta_ctrl run --bus vcan0`, whose report names the node and the cause:
#   emcy       node 2 faults with EMCY 0x2310 at its 2500th SYNC
#   heartbeat  node 3's heartbeat stops at its 2500th SYNC (PDOs go on)
# Exit status 6 (fault stop during the motion), a stop commanded to every
# drive. CST with lenient bus timing, as run_over_vcan.sh (qemu TCG).
set -euo pipefail
ctrl=$1 simdrives=$2 source=$3 out=$4 what=$5
case $what in
  emcy) fault='{cycle: 2500, node: 2, fault: emcy, code: 0x2310}' node=2 cause='EMCY' text='0x2310' ;;
  heartbeat) fault='{cycle: 2500, node: 3, fault: heartbeat_stop}' node=3 cause='heartbeat lost' text='heartbeat' ;;
  *) echo "fault_over_vcan: unknown case $what" >&2; exit 2 ;;
esac
rm -rf "$out" && mkdir -p "$out"
cp "$source/config/lindelta.urdf" "$out/"
# The guest stalls up to ~25 ms (no torque update meanwhile): the CST
# following-error supervision gets a window to match (4 mm / 10 ms failed
# about one run in three there, with or without --bus-log).
sed -e 's/^\(  heartbeat_timeout:\) *[0-9.]*/\1 1.0/' -e 's/^\(  pdo_timeout_cycles:\) *[0-9]*/\1 200/' \
  -e 's/^\(    window:\) *[0-9.]*/\1 0.02/' -e 's/^\(    time:\) *[0-9.]*/\1 0.05/' \
  "$source/config/lindelta.yaml" >"$out/lindelta.yaml"
grep -q 'heartbeat_timeout: 1.0' "$out/lindelta.yaml"
grep -q '^    window: 0.02 ' "$out/lindelta.yaml"
printf 'faults:\n  - %s\n' "$fault" >"$out/faults.yaml"
ip link show vcan0 >/dev/null 2>&1 || { echo "fault_over_vcan: no vcan0 here" >&2; exit 1; }
"$simdrives" --robot --config "$out/lindelta.yaml" --interface vcan0 --faults "$out/faults.yaml" \
  >"$out/simdrives.txt" 2>&1 &
sim=$!
trap 'kill $sim 2>/dev/null || true' EXIT
sleep 0.5
rc=0
"$ctrl" run --config "$out/lindelta.yaml" --bus vcan0 --trajectory spiral --mode cst \
  --no-plot --no-realtime --out "$out/run" --bus-log "$out/ctrl-bus.log" >"$out/ctrl.txt" 2>&1 || rc=$?
kill -TERM $sim; wait $sim || true
cat "$out/simdrives.txt"
tail -n 25 "$out/ctrl.txt"
[ "$rc" -eq 6 ] || { echo "fault_over_vcan: lindelta_ctrl exited $rc, not 6 (fault stop)"; exit 1; }
grep -q "lindelta_simdrives: fault t=.* node $node: " "$out/simdrives.txt"
python3 - "$out/run/report.json" "$node" "$cause" "$text" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
lc, node, cause, text = r["lifecycle"], int(sys.argv[2]), sys.argv[3], sys.argv[4]
print("outcome:", r["outcome"], "| cause:", lc["cause"], "node", lc["node"], "| final:",
      [(d["node"], d["final_state"], "standstill" if d["standstill"] else "moving") for d in lc["drives"]])
ok = not r["completed"] and lc["cause"] == cause and lc["node"] == node and text in r["outcome"]
ok = ok and all(d["ever_enabled"] and d["stopped"] for d in lc["drives"])
sys.exit(0 if ok else 1)
PY
