#!/usr/bin/env bash
# Installs every build, test and tool dependency of clfnav from Debian 12's
# archive. Idempotent: packages already present are not touched, and apt is
# only contacted when something is missing. Run as root (or with sudo).
set -euo pipefail

packages=(
  cmake ninja-build g++ clang pkg-config ccache fonts-dejavu-core
  libeigen3-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  libyaml-cpp-dev libnanoflann-dev libpng-dev libcairo2-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  ffmpeg libsodium-dev dpkg-dev file lintian git help2man
  pybind11-dev python3-dev python3-numpy python3-pytest
  libroscpp-dev libnav-msgs-dev libgeometry-msgs-dev libvisualization-msgs-dev librosbag-dev
  catkin python3-rosmaster python3-roslaunch python3-rosbag python3-rostopic rosout
  python3-geometry-msgs python3-nav-msgs python3-std-msgs
  libtf2-ros-dev libtf2-geometry-msgs-dev python3-tf2-ros libactionlib-dev python3-actionlib
  libmove-base-msgs-dev python3-move-base-msgs python3-visualization-msgs rviz xvfb libgl1-mesa-dri
  imagemagick
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
echo "install_deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
