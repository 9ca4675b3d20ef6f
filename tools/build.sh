#!/usr/bin/env bash
# Builds the catkin workspace (its src/ links to this package and the two ROSPlan message packages)
# and writes env.sh. CMake is re-run only when the set of message files changes.
# The workspace lives outside the repository: inside it, rosrun would find every script twice (once
# through the workspace's link back to the package) and warn about a file-system loop.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
ws="${PLP_ROSPLAN_WS:-${XDG_CACHE_HOME:-$HOME/.cache}/plp_rosplan/ws-$(printf %s "$root" | md5sum | cut -c1-8)}"
mkdir -p "$ws/src"
# Links to packages that moved or went away would break catkin's package search.
find "$ws/src" -maxdepth 1 -xtype l -delete
ln -sfn "$root/plp_rosplan" "$ws/src/plp_rosplan"
for pkg in rosplan_dispatch_msgs rosplan_knowledge_msgs; do
  ln -sfn "$root/rosplan_msgs/$pkg" "$ws/src/$pkg"
done
# ROSPlan's package names (launch files, executables, the C++ action-interface base).
for pkg in "$root"/rosplan_packages/rosplan_*/; do
  ln -sfn "${pkg%/}" "$ws/src/$(basename "$pkg")"
done
# Packages the tests run, written as other people's code (they import nothing of plp_rosplan): a module
# server, and C++ and Python action interfaces written as ROSPlan users write them.
for pkg in "$root"/plp_rosplan/test/packages/*/; do
  ln -sfn "${pkg%/}" "$ws/src/$(basename "$pkg")"
done

interface_list="$(cd "$root" && { find plp_rosplan/msg plp_rosplan/srv plp_rosplan/action plp_rosplan/scripts rosplan_msgs \
  plp_rosplan/test/packages plp_rosplan/CMakeLists.txt -type f \
  2>/dev/null || true
  find rosplan_packages \( -name CMakeLists.txt -o -name package.xml -o -name '*.cmake' \) 2>/dev/null || true; } \
  | sort | md5sum)"
force=()
if [ "$(cat "$ws/.interfaces" 2>/dev/null)" != "$interface_list" ]; then force=(--force-cmake); fi

log="$ws/build.log"
if ! (cd "$ws" && catkin_make "${force[@]}" -DPYTHON_EXECUTABLE=/usr/bin/python3 \
      -DCATKIN_ENABLE_TESTING=OFF >"$log" 2>&1); then
  tail -n 40 "$log"
  echo "[build] catkin_make failed; full log: $log" >&2
  exit 1
fi
echo "$interface_list" >"$ws/.interfaces"

# Every ROS node is its own Python process: without byte code on disk each one compiles our modules
# and the generated messages again (about 0.4 s of CPU a node), and the environment may forbid
# Python to write it on import (PYTHONDONTWRITEBYTECODE).
/usr/bin/python3 -m compileall -q -j 0 "$root/plp_rosplan/src" "$ws/devel/lib/python3/dist-packages" >/dev/null

cat >"$root/env.sh" <<ENV
# Made by 'make build'. 'source env.sh' gives ROS 1, the built workspace and the virtualenv.
# catkin's setup script reads unset variables, so 'set -u' callers are let through it.
case \$- in *u*) _plp_nounset=1; set +u ;; esac
_CATKIN_SETUP_DIR="$ws/devel" . "$ws/devel/setup.sh"
VIRTUAL_ENV_DISABLE_PROMPT=1 . "$root/.venv/bin/activate"
export PLP_ROSPLAN_WS="$ws"
export ROS_HOME="\${ROS_HOME:-$ws/ros_home}"
if [ -n "\${_plp_nounset:-}" ]; then set -u; fi
unset _plp_nounset
ENV
echo "[build] workspace ready; source $root/env.sh"
