#!/usr/bin/env bash
# Installs Debian's ROS 1 packages and the pinned virtualenv, only what is missing.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"

mapfile -t wanted < <(grep -v '^\s*#' "$root/apt-packages.txt" | grep -v '^\s*$')
missing=()
for pkg in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed' || missing+=("$pkg")
done
if ((${#missing[@]})); then
  echo "[deps] installing Debian packages: ${missing[*]}"
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

venv="$root/.venv"
stamp="$venv/.requirements"
if [ ! -x "$venv/bin/python" ]; then
  echo "[deps] creating virtualenv $venv"
  /usr/bin/python3 -m venv --system-site-packages "$venv"
fi
if ! cmp -s "$root/requirements.txt" "$stamp"; then
  echo "[deps] installing pinned PyPI packages"
  # This machine's pip configuration names optional local indexes; their "is ignored" notes are noise.
  "$venv/bin/pip" install -q --disable-pip-version-check -r "$root/requirements.txt" \
    2> >(grep -v "^WARNING: Location 'file:" >&2)
  cp "$root/requirements.txt" "$stamp"
fi
