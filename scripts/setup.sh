#!/usr/bin/env bash
# Installs every system dependency of the stack from Debian 12's own packages.
# Idempotent: asks apt only for what is missing, and is silent when all is there.
set -eo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH

# One package per line; what each is for is in doc/dependencies.md.
PACKAGES=(
  build-essential cmake ros-base-dev rosbash tf2-tools
  librviz-dev rviz qtbase5-dev
  libtf2-ros-dev libtf2-geometry-msgs-dev libtf2-eigen-dev
  libpcl-ros-dev libpcl-conversions-dev liboctomap-dev libsuitesparse-dev libeigen3-dev
  libcv-bridge-dev python3-cv-bridge libopencv-dev opencv-data
  libimage-transport-dev liblaser-geometry-dev libdiagnostic-updater-dev libcamera-calibration-parsers-dev
  libboost-dev python3-opencv
  libactionlib-dev python3-actionlib
  libgeographiclib-dev python3-geographiclib libtinyxml2-dev libsqlite3-dev libyaml-cpp-dev
  libgtest-dev python3-rostest python3-rosbag python3-nav-msgs python3-visualization-msgs python3-diagnostic-msgs
  python3-std-srvs python3-nodelet python3-tf2-ros python3-pytest python3-nose
  python3-yaml python3-numpy python3-matplotlib python3-venv python3-sklearn
  xvfb xauth x11-apps imagemagick
  clang libclang-rt-14-dev
)

missing=()
for p in "${PACKAGES[@]}"; do
  # dpkg-query prints "install ok installed" only for a fully installed package.
  if [ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null)" != "install ok installed" ]; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${#missing[@]} missing Debian packages: ${missing[*]}"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "setup: done"
