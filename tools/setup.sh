#!/usr/bin/env bash
# Installs what the workspace needs on a fresh Debian 12 machine; a second run with nothing changed installs nothing.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="${TB_VENV:-$root/.venv}"

# The platform: Debian 12's own ROS 1 packages (ros_comm 1.15, catkin) and its Python 3.11. Elsewhere the package
# names in tools/apt-packages.txt do not exist (Ubuntu 20.04 + Noetic has ros-noetic-*, Python 3.8, which the code's
# syntax does not support): refuse in one line instead of half-installing.
os_release="${TB_OS_RELEASE:-/etc/os-release}"
os_id="$(. "$os_release" 2>/dev/null && echo "${ID:-?} ${VERSION_ID:-?}")"
if [ "$os_id" != "debian 12" ] && [ -z "${TB_ANY_PLATFORM:-}" ]; then
  echo "setup: tb_dql runs on Debian 12 (bookworm) with Debian's ROS 1 packages and Python >= 3.11; this is" \
    "'$os_id' ($(. "$os_release" 2>/dev/null && echo "${PRETTY_NAME:-unknown}")): not supported (README, Platform;" \
    "TB_ANY_PLATFORM=1 tries anyway)" >&2
  exit 2
fi

mapfile -t wanted < <(grep -vE '^\s*(#|$)' "$root/tools/apt-packages.txt")
missing=()
for pkg in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q '^install ok installed$' || missing+=("$pkg")
done
if ((${#missing[@]})); then
  echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ ! -x "$venv/bin/python" ]; then
  echo "setup: creating venv $venv"
  /usr/bin/python3 -m venv --system-site-packages "$venv"
fi
stamp="$venv/.requirements.sha256"
want_hash="$(sha256sum "$root/requirements.txt" | cut -d' ' -f1)"
if [ "$(cat "$stamp" 2>/dev/null)" != "$want_hash" ]; then
  echo "setup: installing Python requirements into $venv"
  "$venv/bin/python" -m pip install -q --disable-pip-version-check -r "$root/requirements.txt"
  echo "$want_hash" > "$stamp"
fi
