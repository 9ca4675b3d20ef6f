#!/usr/bin/env bash
# Lint (ruff: rules, import order, format) and static types (mypy), as configured in pyproject.toml.
# Exit status is non-zero on any finding.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
# shellcheck disable=SC1091
source "$root/env.sh"
cd "$root"
status=0
echo "== lint (ruff)"
ruff check --quiet . || status=1
ruff format --check --quiet . || { echo "ruff format would change the files above: run 'ruff format .'"; status=1; }
echo "== types (mypy)"
mypy || status=1
exit $status
