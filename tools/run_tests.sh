#!/usr/bin/env bash
# Runs the lint (tools/lint.sh: ruff and mypy), the unit and security tests (pytest, no ROS master) and the
# integration tests (each rostest file starts its own master); `unit` or `rostest` runs only those.
# The lint comes first so that the run ends with the tests' summaries. Exit status is non-zero on any
# lint finding, if any test failed or if no test ran at all.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
what="${1:-all}"
# shellcheck disable=SC1091
source "$root/env.sh"
cd "$root"
status=0

if [ "$what" = all ]; then
  bash "$root/tools/lint.sh" || status=1
fi

if [ "$what" = unit ] || [ "$what" = all ]; then
  echo "== unit and security tests (pytest)"
  python -m pytest plp_rosplan/test/unit plp_rosplan/test/security -q -p no:cacheprovider
  rc=$?
  if [ $rc -eq 5 ]; then echo "pytest collected no tests: that is a failure"; status=1
  elif [ $rc -ne 0 ]; then status=1; fi
fi

if [ "$what" = rostest ] || [ "$what" = all ]; then
  echo "== integration tests (rostest files, then multi-machine scripts)"
  # A rostest file passes only when rostest exits 0 and its summary says so; with --text rostest
  # exits 0 even when a test failed, so it is not used.
  rostest_passes() {
    rostest "$1" >"$2" 2>&1 && grep -q 'RESULT: SUCCESS' "$2"
  }
  canary="plp_rosplan/test/harness/failing_on_purpose.test"
  if rostest_passes "$canary" "$PLP_ROSPLAN_WS/rostest-failing_on_purpose.log"; then
    echo "  FAIL $canary was counted as passed: this harness would miss every failing rostest"
    exit 1
  fi
  passed=0; failed=0
  shopt -s nullglob
  files=(plp_rosplan/test/rostest/*.test)
  [ ${#files[@]} -gt 0 ] || echo "no rostest files in plp_rosplan/test/rostest"
  for file in "${files[@]}"; do
    name="$(basename "$file")"
    log="$PLP_ROSPLAN_WS/rostest-${name%.test}.log"
    if rostest_passes "$file" "$log"; then
      passed=$((passed + 1)); echo "  PASS $name"
    else
      failed=$((failed + 1)); echo "  FAIL $name (log: $log)"
      grep -E 'FAIL|ERROR|Error|assert' "$log" | head -n 20 | sed 's/^/      /'
    fi
  done
  # scripts that start their own master and several roslaunch sessions (exit 77: skipped here)
  skipped=0
  for script in plp_rosplan/test/machines/*.py; do
    name="$(basename "$script")"
    log="$PLP_ROSPLAN_WS/machines-${name%.py}.log"
    python "$script" >"$log" 2>&1
    rc=$?
    if [ $rc -eq 0 ]; then passed=$((passed + 1)); echo "  PASS $name"
    elif [ $rc -eq 77 ]; then skipped=$((skipped + 1)); echo "  SKIP $name: $(tail -n 1 "$log")"
    else failed=$((failed + 1)); echo "  FAIL $name (log: $log)"; grep -E 'FAIL' "$log" | head -n 20 | sed 's/^/      /'; fi
  done
  echo "integration: $passed passed, $failed failed, $skipped skipped"
  [ $failed -eq 0 ] || status=1
fi
exit $status
