#!/usr/bin/env bash
# The longest functions of src/ and apps/, measured by lizard (PyPI, pinned,
# installed into BUILD_DIR/lizard-venv): every function longer than LIMIT
# lines (default 80), longest first. Exit status 1 if there is one.
#
#   tools/function_lengths.sh [BUILD_DIR] [LIMIT]
set -uo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/pypi-venv.sh"
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
limit=${2:-80}
version=1.24.3
mkdir -p "$build" || exit 1
venv=$(cd "$build" && pwd)/lizard-venv
if ! [ -f "$venv/.lindelta-lizard-$version" ]; then
  pypi_install lizard "$venv" "lizard==$version" || exit 1
  touch "$venv/.lindelta-lizard-$version"
fi
cd "$root"
# lizard -w: "FILE:LINE: warning: NAME has ... N length, ..." for every function over a threshold.
over() { "$venv/bin/lizard" -w -L "$1" -C 100000 -a 100000 -T nloc=100000 src apps 2>/dev/null |
         sed -n 's/^\(.*:[0-9]*\): warning: \(.*\) has .* \([0-9]*\) length.*/\3\t\1\t\2/p' | sort -rn; }
echo "longest functions in src/ and apps/ (lines):"
over 60 | head -n 5 | sed 's/^/  /'
rows=$(over "$limit")
if [ -n "$rows" ]; then
  echo "over $limit lines:"
  echo "$rows" | sed 's/^/  /'
  exit 1
fi
echo "none over $limit lines"
