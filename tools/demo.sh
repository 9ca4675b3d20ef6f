#!/usr/bin/env bash
# The main job: the service robot brings a cup of coffee to the office desk (demo.launch), from the
# PLP files in plps/ to a delivered cup. Exit status 0 only when the coffee was delivered.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seed="${SEED:-39}"
# ROBOTS=2: two robots, two cups (plps_fleet/); STALL=1 makes robot1's cup detector time out once
robots="${ROBOTS:-1}"
# DASHBOARD=1: the live mission page at http://127.0.0.1:${DASHBOARD_PORT:-8765}/ (and out/demo/dashboard.png)
dashboard="$([ "${DASHBOARD:-0}" = 1 ] && echo true || echo false)"
out="${DEMO_OUT:-$root/out/demo}"
# shellcheck disable=SC1091
source "$root/env.sh"
roslaunch plp_rosplan demo.launch seed:="$seed" out_dir:="$out" robots:="$robots" stall_robot1:="${STALL:-0}" \
  dashboard:="$dashboard" dashboard_port:="${DASHBOARD_PORT:-8765}" \
  timeout:="$([ "$robots" = 1 ] && echo 150 || echo 400)" 2>&1 \
  | grep --line-buffered -v -E '^(\[plp_demo-[0-9]+\]|process has died|log file:|Initiating shutdown|\[(rosout|master)-?[0-9]*\] killing|shutting down processing monitor|\.\.\. shutting down|.*REQUIRED process)' \
  || true
grep -qx "coffee delivered" "$out/summary.txt"
