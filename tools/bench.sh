#!/usr/bin/env bash
# Runs every benchmark in bench/ (each starts what it measures and prints ratios, never pass/fail).
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
# shellcheck disable=SC1091
source "$root/env.sh"
cd "$root"
shopt -s nullglob
status=0
for bench in bench/*_bench.py; do
  echo "== $bench"
  python "$bench" || status=1
done
exit $status
