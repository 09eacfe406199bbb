#!/usr/bin/env bash
# The main job over a real kernel CAN bus: lindelta_simdrives --robot on vcan0
# (the simulated robot behind three CiA 402 drives, in another process) and
# `lindelta_ctrl run --bus vcan0` against it. Passes if the run completes:
# bring-up, PDO mapping, enable, the whole motion and disable over the kernel
# bus. Under qemu TCG the guest stalls for tens of ms at times, so the config
# gets lenient heartbeat and PDO timing, and torque agreement is reported,
# not asserted (timing there is not the machine's: see the vcan notes).
set -euo pipefail
ctrl=$1 simdrives=$2 source=$3 out=$4 mode=$5
rm -rf "$out" && mkdir -p "$out"
cp "$source/config/lindelta.urdf" "$out/"
# The guest stalls up to ~25 ms (no torque update meanwhile): the CST
# following-error supervision gets a window to match (4 mm / 10 ms failed
# about one run in three there, with or without --bus-log). In CSP a stalled
# guest makes the setpoints jump, so the drives' own window (0x6065) is
# widened to ~1.5 motor turns too (a following error there failed one CSP run
# in three at a host load of 7). This test checks the protocol and the stop.
sed -e 's/^\(  heartbeat_timeout:\) *[0-9.]*/\1 1.0/' -e 's/^\(  pdo_timeout_cycles:\) *[0-9]*/\1 200/' \
  -e 's/^\(    window:\) *[0-9.]*/\1 0.02/' -e 's/^\(    time:\) *[0-9.]*/\1 0.05/' \
  -e 's/^    # following_error_window: 20000 .*/    following_error_window: 1500000/' \
  "$source/config/lindelta.yaml" >"$out/lindelta.yaml"
grep -q '^    following_error_window: 1500000' "$out/lindelta.yaml"
grep -q 'heartbeat_timeout: 1.0' "$out/lindelta.yaml"
grep -q '^    window: 0.02 ' "$out/lindelta.yaml"
grep -q 'pdo_timeout_cycles: 200' "$out/lindelta.yaml"
ip link show vcan0 >/dev/null 2>&1 || { echo "run_over_vcan: no vcan0 here" >&2; exit 1; }
"$simdrives" --robot --config "$out/lindelta.yaml" --interface vcan0 --log "$out/bus.log" >"$out/simdrives.txt" 2>&1 &
sim=$!
trap 'kill $sim 2>/dev/null || true' EXIT
sleep 0.5
rc=0
"$ctrl" run --config "$out/lindelta.yaml" --bus vcan0 --trajectory spiral --mode "$mode" \
  --no-plot --no-realtime --out "$out/run" --bus-log "$out/ctrl-bus.log" || rc=$?
kill -TERM $sim; wait $sim || true
cat "$out/run/report.txt" || true
[ "$rc" -eq 0 ] || { echo "run_over_vcan: lindelta_ctrl exited $rc"; cat "$out/simdrives.txt"; exit 1; }
grep -q '"completed": true' "$out/run/report.json"
# The whole path ran: 2 s at 1 kHz of path rows in the record.
python3 - "$out/run/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
p = r["path"]
print("path samples:", p["samples"], "correlation measured/model:", p["correlation"], "rms diff:", p["rms_diff_Nm"])
ok = p["samples"] >= 1999
# The stop over a real bus ends as on the simulated one: every drive at
# standstill, then with the power off (the configured final state).
lc = r["lifecycle"]
if lc["final_state"] != "released":
    print("lifecycle ended", lc["final_state"], "not released"); ok = False
for d in lc["drives"]:
    print("node", d["node"], d["final_state"], "standstill" if d["standstill"] else "NOT at standstill")
    if not d["standstill"] or d["final_state"] not in ("switch on disabled", "ready to switch on"):
        ok = False
sys.exit(0 if ok else 1)
PY
# The candump log of the simulated drives holds the exchange.
test "$(grep -c ' 080#' "$out/bus.log")" -gt 1000
# The controller's own --bus-log over SocketCAN: one SYNC per cycle of its
# report, every drive's TPDOs received, wall-clock time, and can-utils reads it.
python3 - "$out/run/report.json" "$out/ctrl-bus.log" <<'PY'
import json, sys
cycles = json.load(open(sys.argv[1]))["cycles"]["count"]
ids, first = {}, None
for n, line in enumerate(open(sys.argv[2]), 1):
    t, iface, frame = line.split()
    assert t[0] == "(" and t[-1] == ")" and iface == "vcan0", f"line {n}: {line!r}"
    first = first or float(t[1:-1])
    cob = frame.split("#")[0]
    ids[cob] = ids.get(cob, 0) + 1
print("bus log:", sum(ids.values()), "frames,", ids.get("080", 0), "SYNC for", cycles, "cycles, TPDOs",
      [ids.get(f"18{i}", 0) for i in (1, 2, 3)], "RPDOs", [ids.get(f"20{i}", 0) for i in (1, 2, 3)])
ok = ids.get("080", 0) == cycles and all(ids.get(f"18{i}", 0) > 1000 and ids.get(f"20{i}", 0) > 1000 for i in (1, 2, 3))
sys.exit(0 if ok and first > 1e9 else 1)
PY
test "$(log2long <"$out/ctrl-bus.log" | wc -l)" -eq "$(wc -l <"$out/ctrl-bus.log")"
# ... and canplayer replays every line of it onto vcan0 (the drives are gone by now).
test "$(canplayer -v -t -I "$out/ctrl-bus.log" vcan0=vcan0 | wc -l)" -eq "$(wc -l <"$out/ctrl-bus.log")"
