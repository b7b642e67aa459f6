#!/usr/bin/env bash
# Installs the Debian 12 packages plumbline builds and tests with; installs only what is missing.
# One list, used by `make demo`, `make test` and CI; `--fuzz` adds clang and libFuzzer for
# `make fuzz` (not needed by CI).
set -euo pipefail
PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev libopencv-dev libassimp-dev libglfw3-dev libglm-dev libembree-dev libpcl-dev
  libceres-dev libsqlite3-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev
  libboost-math-dev libimgui-dev libstb-dev libepoxy-dev
  xvfb xauth libgl1-mesa-dri
  colmap ccache
  python3 clang-format
  libzip-dev libpugixml-dev libxml2-utils chromium
)
if [ "${1:-}" = "--fuzz" ]; then PACKAGES+=(clang libfuzzer-14-dev); fi
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
