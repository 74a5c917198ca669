#!/usr/bin/env bash
# Installs the Debian packages in scripts/apt-packages.txt that are missing, then configures and
# builds the project into build/ (binaries in build/bin/). Safe to run again: it does only what
# is missing. Set FABRIC_PRESET=ci for warnings as errors.
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${FABRIC_PRESET:-release}

mapfile -t wanted < <(grep -v '^\s*#' scripts/apt-packages.txt | sed '/^\s*$/d')
missing=()
for pkg in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

echo "setup: configuring (preset $preset)"
cmake --preset "$preset" > /dev/null
echo "setup: building"
cmake --build --preset "$preset" -j "$(nproc)"
