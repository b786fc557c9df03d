#!/usr/bin/env bash
# Installs the system packages that greenwater's build and tests need (Debian/Ubuntu).
# Idempotent: skips apt-get when everything is already there.
set -euo pipefail

# libembree-dev is optional (an alternative engine for 3D closest points); the build uses it when present.
packages=(build-essential cmake ninja-build libeigen3-dev libgtest-dev libembree-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup_system.sh: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
echo "setup_system.sh: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
