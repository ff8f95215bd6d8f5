#!/usr/bin/env bash
# Installs the Debian 12 packages frustra needs, when any is missing (apt-get,
# with sudo when not root). Run by demo.sh and test.sh; with arguments, installs
# those packages instead (bench/vs_mitsuba.sh asks for what it needs).
set -euo pipefail
FRUSTRA_PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libcgal-dev libgmp-dev libmpfr-dev libglm-dev libopenexr-dev libimath-dev
  libtinygltf-dev nlohmann-json3-dev libstb-dev libboost-dev libtbb-dev
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libfmt-dev libtinyobjloader-dev
  clang libclang-rt-14-dev parallel
)
[ $# -eq 0 ] || FRUSTRA_PACKAGES=("$@")
missing=()
for p in "${FRUSTRA_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "frustra: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
