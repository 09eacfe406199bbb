#!/usr/bin/env bash
# lindelta_ctrl identify on the stored log (success: ID.yaml usable as --config,
# validation printed) and on bad logs: each refused with one line on stderr
# and its exit status, never a model.
set -u
ctrl=$1 src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
data=$src/tests/identify/data/sim-excitation

out=$("$ctrl" identify "$data" --config "$src/config/lindelta.yaml" --out "$tmp/id/ID.yaml" --validate "$data" --no-plot 2>"$tmp/err"); rc=$?
[ $rc -eq 0 ] || fail "identify on the stored log exited $rc: $(cat "$tmp/err")"
for want in "regressor: rank 16 of 16" "m_l2" "wrote $tmp/id/ID.yaml" "motor 3: model" "identify: "; do
  grep -qF "$want" <<<"$out" || fail "identify output lacks '$want'"
done
[ -f "$tmp/id/ID.urdf" ] && [ -f "$tmp/id/ID-validate.csv" ] || fail "ID.urdf or ID-validate.csv missing"
"$ctrl" plan --config "$tmp/id/ID.yaml" --trajectory load-x --out "$tmp/plan.csv" >/dev/null || fail "ID.yaml is not usable as --config"

# refuse: want status, want text, then the log made from the stored one by an awk program
refuse() {
  local status=$1 text=$2 prog=$3 dir=$tmp/bad$RANDOM
  mkdir -p "$dir"; awk -F, -v OFS=, "$prog" "$data/run.csv" > "$dir/run.csv"
  "$ctrl" identify "$dir" --config "$src/config/lindelta.yaml" --out "$tmp/x/ID.yaml" >/dev/null 2>"$tmp/err"; local rc=$?
  [ $rc -eq "$status" ] || fail "'$text': exit $rc (want $status): $(cat "$tmp/err")"
  grep -qF "$text" "$tmp/err" || fail "'$text' not in: $(cat "$tmp/err")"
  [ "$(wc -l < "$tmp/err")" -eq 1 ] || fail "more than one line: $(cat "$tmp/err")"
  [ ! -e "$tmp/x/ID.yaml" ] || fail "a model was written for '$text'"
}
refuse 5 "missing column tau_meas2" '{ $8 = (NR == 1 ? "torque2" : $8); print }'
refuse 5 "run.csv:101: d2 is not finite ('nan')" '{ if (NR == 101) $5 = "nan"; print }'
refuse 5 "too few samples" 'NR <= 150'
refuse 5 "regressor rank" '{ if (NR == 2) { a = $4; b = $5; c = $6 } if (NR > 1) { $4 = a; $5 = b; $6 = c } print }'
refuse 5 "no motion rows" '{ if (NR > 1) $3 = "hold"; print }'
"$ctrl" identify "$tmp/nowhere" --config "$src/config/lindelta.yaml" --out "$tmp/x/ID.yaml" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 9 ] && grep -qF "has no run.csv" "$tmp/err" || fail "missing run dir: exit $rc: $(cat "$tmp/err")"
echo "cli_identify: all checks passed"
