#!/usr/bin/env bash
# Installs the Debian 12 packages rolldem needs, only those missing. Uses sudo when not root.
set -euo pipefail
packages=(cmake g++ make libbox2d-dev libeigen3-dev libcli11-dev googletest libgtest-dev python3 python3-matplotlib)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}" >&2
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi
