#!/usr/bin/env bash
# Installs the Debian 12 packages Choreo needs (DESIGN.md §8). Idempotent: packages already present
# are skipped, and apt is only asked when something is missing. Run as root (or with sudo on PATH).
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git clang-format
  libglm-dev libeigen3-dev nlohmann-json3-dev libsuitesparse-dev libceres-dev libmujoco-dev libmujoco-samples pybind11-dev python3-dev python3-numpy
  libgtest-dev libgmock-dev libbenchmark-dev libpng-dev
  libembree-dev ffmpeg
  libglfw3-dev libimgui-dev libstb-dev libgl-dev libegl-dev xvfb xauth libgl1-mesa-dri xdotool
  python3-matplotlib
  # parameter sweeps (choreo.sweep): Dask distributed runs the points, pandas holds the table;
  # what their Recommends add (bokeh's dashboard, scipy, ...) the sweeps never use
  python3-dask python3-distributed python3-pandas
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "install_deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
