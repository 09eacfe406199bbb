#!/bin/sh
# A program given a bad config exits non-zero with one line on stderr that
# names the file and the problem, and nothing on stdout.
# usage: cli_rejects.sh PROGRAM CONFIG EXPECTED_FRAGMENT [ARGS...]
prog=$1 config=$2 expect=$3
shift 3
out=$(mktemp) err=$(mktemp)
trap 'rm -f "$out" "$err"' EXIT
"$prog" --config "$config" "$@" >"$out" 2>"$err"
rc=$?
fail() { echo "FAIL: $*"; echo "--- stdout"; cat "$out"; echo "--- stderr"; cat "$err"; exit 1; }
[ "$rc" -eq 3 ] || fail "exit status $rc, not 3 (config error)"
[ "$rc" -lt 128 ] || fail "killed by a signal (status $rc)"
[ "$(wc -l <"$err")" -eq 1 ] || fail "stderr is not one line"
[ ! -s "$out" ] || fail "stdout is not empty"
grep -qF -- "$config" "$err" || fail "message does not name $config"
grep -qF -- "$expect" "$err" || fail "message lacks '$expect'"
echo "ok: $(cat "$err")"
