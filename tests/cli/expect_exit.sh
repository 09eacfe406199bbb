#!/bin/sh
# A command's exit status and its output, both checked (ctest's
# PASS_REGULAR_EXPRESSION alone ignores the status).
# usage: expect_exit.sh STATUS REGEX COMMAND [ARGS...]
#   STATUS  the exit status the command must end with (0 for success)
#   REGEX   an extended regular expression its stdout + stderr must match
#           (across lines: the output is joined into one line first)
# On a non-zero STATUS the command must also print exactly one line on stderr.
want=$1 regex=$2
shift 2
cmd="$*"
out=$(mktemp) err=$(mktemp)
trap 'rm -f "$out" "$err"' EXIT
"$@" >"$out" 2>"$err"
rc=$?
fail() { echo "FAIL: $*"; echo "--- command: $cmd"; echo "--- stdout"; cat "$out"; echo "--- stderr"; cat "$err"; exit 1; }
[ "$rc" -lt 128 ] || fail "killed by a signal (status $rc): $*"
[ "$rc" -eq "$want" ] || fail "exit status $rc, not $want"
if [ "$want" -ne 0 ]; then
  [ "$(wc -l <"$err")" -eq 1 ] || fail "stderr is not one line"
fi
cat "$out" "$err" | tr '\n' ' ' | grep -Eq -- "$regex" || fail "output does not match '$regex'"
cat "$out" "$err"
echo "ok: status $rc, output matches '$regex'"
