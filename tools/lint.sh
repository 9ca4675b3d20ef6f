#!/usr/bin/env bash
# Lint (ruff: rules, import order, format) and static types (mypy), as configured in pyproject.toml.
# Prints every finding, then `lint: clean` or `lint: N findings`; exit status is non-zero on any finding.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
# shellcheck disable=SC1091
source "$root/env.sh"
cd "$root"
findings=0

# check PATTERN COMMAND...: runs a checker, shows what it says and counts its lines matching PATTERN
# (one finding per line). A checker that fails without such a line could not run: one finding.
check() {
  local pattern=$1 output rc count
  shift
  output="$("$@" 2>&1)"
  rc=$?
  [ -z "$output" ] || printf '%s\n' "$output"
  count=$(printf '%s\n' "$output" | grep -cE "$pattern")
  if [ "$rc" -ne 0 ] && [ "$count" -eq 0 ]; then
    echo "'$*' failed with exit status $rc"
    count=1
  fi
  findings=$((findings + count))
  return $((count > 0))
}

echo "== lint (ruff)"
check '^[^ ]+:[0-9]+:[0-9]+: ' ruff check --quiet --output-format=concise .
check '^[^ ]+:[0-9]+:[0-9]+: ' ruff format --check --quiet --output-format=concise . ||
  echo "ruff format would change the files above: run 'ruff format .'"
echo "== types (mypy)"
check ': error: ' mypy

if [ $findings -eq 0 ]; then
  echo "lint: clean"
else
  echo "lint: $findings finding$([ $findings -eq 1 ] || echo s)"
  exit 1
fi
