#!/usr/bin/env bash
# A whole calibration campaign with lindelta_ctrl on the simulated machine as
# built (config/calib: the drawing's model, a machine with its own geometry and
# encoder zeros, a tracker 1.7 m away, turned, 10 µm noise): design poses, run
# --trajectory calibration (the tracker writes meas.csv), calibrate with
# --validate on held-out uniform poses, run load-x again with CAL.yaml. Then
# what the command refuses: one line on stderr, its exit status, no CAL.yaml.
# usage: cli_campaign.sh LINDELTA_CTRL SOURCE_DIR [ENGINE]; ENGINE pinocchio:
# the machine as built integrated by Pinocchio (sim.engine), not by lindelta.
set -u
ctrl=$1 src=$2 engine=${3:-lindelta}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
M=$src/config/calib/model.yaml
if [ "$engine" != lindelta ]; then
  cp -r "$src/config" "$tmp/cfg"  # the whole folder: calib/ names ../lindelta.urdf
  sed -i "s/^sim:$/sim:\n  engine: $engine/" "$tmp/cfg/calib/model.yaml"
  grep -q "^  engine: $engine" "$tmp/cfg/calib/model.yaml" || fail "could not set sim.engine: $engine"
  M=$tmp/cfg/calib/model.yaml
fi
echo "engine: $engine"
sim=(--no-pace --no-plot --no-realtime)

out=$("$ctrl" calibrate --config "$M" --poses 24 --out "$tmp/poses.csv" 2>"$tmp/err") || fail "calibrate --poses: $(cat "$tmp/err")"
grep -qF "poses: 24 designed for identifiability" <<<"$out" || fail "calibrate --poses output: $out"
[ "$(wc -l < "$tmp/poses.csv")" -eq 25 ] && [ "$(head -1 "$tmp/poses.csv")" = "x,y,z" ] || fail "poses.csv: $(head -2 "$tmp/poses.csv")"
"$ctrl" calibrate --config "$M" --poses 40 --uniform --seed 3 --out "$tmp/held.csv" >/dev/null || fail "calibrate --poses --uniform"

"$ctrl" run --config "$M" --trajectory calibration --poses-file "$tmp/poses.csv" --hold 0.4 "${sim[@]}" --out "$tmp/cal" >"$tmp/out" 2>&1 \
  || fail "calibration run: $(tail -3 "$tmp/out")"
grep -qF "tracker: 24 poses measured -> $tmp/cal/meas.csv" "$tmp/out" || fail "calibration run: $(grep tracker "$tmp/out")"
# holds.csv: what the controller read at each pose (a real campaign adds its measured x,y,z): the tracker's readings.
grep -qF "holds: 24 of 24 poses held -> $tmp/cal/holds.csv" "$tmp/out" || fail "calibration run: $(grep holds "$tmp/out")"
paste -d, <(cut -d, -f5-7 "$tmp/cal/holds.csv") <(cut -d, -f1-3 "$tmp/cal/meas.csv") | awk -F, 'NR > 1 {
  for (i = 1; i <= 3; ++i) { e = $i - $(i + 3); if (e < 0) e = -e; if (e > 1e-8) bad = 1 } } END { exit bad }' \
  || fail "holds.csv and meas.csv read other slider positions"
"$ctrl" run --config "$M" --trajectory calibration --poses-file "$tmp/held.csv" --hold 0.4 "${sim[@]}" --out "$tmp/held" >"$tmp/out" 2>&1 \
  || fail "held-out run: $(tail -3 "$tmp/out")"

out=$("$ctrl" calibrate "$tmp/cal/meas.csv" --config "$M" --out "$tmp/c/CAL.yaml" --validate "$tmp/held/meas.csv" 2>"$tmp/err") \
  || fail "calibrate: $(cat "$tmp/err")"
for want in "rank 18 (any poses: at most 18)" "identifiable alone: l_1, l_2, l_3" "f0_1x − 0.6157 home_1 − b_1x" \
            "not from these poses: none" "wrote $tmp/c/CAL.yaml" "axes[2].home_offset"; do
  grep -qF -- "$want" <<<"$out" || fail "calibrate output lacks '$want': $out"
done
# Held-out poses, commanded vs the machine's true position: millimetres before, micrometres after.
read -r before after < <(grep -F "against the exact positions" <<<"$out" | sed -E 's/.*drawing RMS ([0-9.]+) mm.*calibrated RMS ([0-9.]+) mm.*/\1 \2/')
awk -v b="$before" -v a="$after" 'BEGIN { exit !(b > 2 && a < 0.03) }' || fail "held-out exact error $before -> $after mm"
echo "held-out (40 uniform poses, 24-pose calibration): $before mm -> $after mm RMS"

# Run again: load-x on the machine as built, with the drawing and with CAL.yaml.
"$ctrl" run --config "$M" --trajectory load-x "${sim[@]}" --out "$tmp/lx0" >/dev/null 2>&1 || fail "load-x with the model"
"$ctrl" run --config "$tmp/c/CAL.yaml" --trajectory load-x "${sim[@]}" --out "$tmp/lx1" >/dev/null 2>&1 || fail "load-x with CAL.yaml"
/usr/bin/python3 - "$tmp/lx0/report.json" "$tmp/lx1/report.json" <<'PY' || fail "load-x torque agreement did not improve"
import json, sys
b, a = (json.load(open(p))["path"]["rms_diff_Nm"] for p in sys.argv[1:3])
print("load-x rms(measured - model) per motor: %s -> %s N.m" % (["%.5f" % v for v in b], ["%.5f" % v for v in a]))
sys.exit(0 if max(a) < 0.004 and a[1] < 0.5 * b[1] and a[2] < 0.5 * b[2] else 1)
PY

# Refusals: want status, want text, then the command's arguments.
refuse() {
  local status=$1 text=$2; shift 2
  "$ctrl" "$@" >/dev/null 2>"$tmp/err"; local rc=$?
  [ $rc -eq "$status" ] || fail "'$text': exit $rc (want $status): $(cat "$tmp/err")"
  grep -qF -- "$text" "$tmp/err" || fail "'$text' not in: $(cat "$tmp/err")"
  [ "$(wc -l < "$tmp/err")" -eq 1 ] || fail "more than one line: $(cat "$tmp/err")"
  [ ! -e "$tmp/x/CAL.yaml" ] || fail "a setup was written for '$text'"
}
awk -F, -v OFS=, 'NR == 8 { $4 = "nan" } { print }' "$tmp/cal/meas.csv" > "$tmp/nan.csv"
refuse 5 "nan.csv:8: x is not a finite number ('nan')" calibrate "$tmp/nan.csv" --config "$M" --out "$tmp/x/CAL.yaml"
cut -d, -f1-5 "$tmp/cal/meas.csv" > "$tmp/noz.csv"
refuse 5 "noz.csv:1: no column z" calibrate "$tmp/noz.csv" --config "$M" --out "$tmp/x/CAL.yaml"
head -2 "$tmp/cal/meas.csv" > "$tmp/one.csv"
refuse 5 "one.csv: 1 pose (from row $tmp/one.csv:2)" calibrate "$tmp/one.csv" --config "$M" --out "$tmp/x/CAL.yaml"
refuse 5 "not the robot's base frame; use --frame external" calibrate "$tmp/cal/meas.csv" --config "$M" --frame base --out "$tmp/x/CAL.yaml"
refuse 9 "calibrate: no such file '$tmp/nowhere.csv'" calibrate "$tmp/nowhere.csv" --config "$M" --out "$tmp/x/CAL.yaml"
refuse 2 "calibrate --poses writes poses to measure" calibrate "$tmp/cal/meas.csv" --poses 10 --config "$M" --out "$tmp/x/CAL.yaml"
refuse 2 "--uniform is for --poses" calibrate "$tmp/cal/meas.csv" --uniform --config "$M" --out "$tmp/x/CAL.yaml"
refuse 2 "--poses is for --trajectory calibration" run --config "$M" --trajectory load-x --poses 10 --out "$tmp/r"
refuse 2 "--poses and --poses-file: give one" run --config "$M" --trajectory calibration --poses 10 --poses-file "$tmp/poses.csv" --out "$tmp/r"
refuse 5 "--trajectory calibration: $tmp/nan.csv:8: x is not a finite number" \
  run --config "$M" --trajectory calibration --poses-file "$tmp/nan.csv" "${sim[@]}" --out "$tmp/r2"
"$ctrl" plan --config "$tmp/c/CAL.yaml" --trajectory load-x --out "$tmp/plan.csv" >/dev/null || fail "CAL.yaml is not usable as --config"
echo "cli_campaign: all checks passed"
