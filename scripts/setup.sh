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
  libpcl-conversions-dev liboctomap-dev libsuitesparse-dev libeigen3-dev
  libcv-bridge-dev libopencv-dev opencv-data libglpk-dev libsqlite3-dev
  libimage-transport-dev libdiagnostic-updater-dev libcamera-calibration-parsers-dev libstd-srvs-dev
  libboost-dev python3-opencv
  liburdfdom-dev liburdfdom-tools ros-robot-state-publisher
  libactionlib-dev python3-actionlib
  python3-geographiclib libyaml-cpp-dev
  libgtest-dev python3-rostest python3-rosbag python3-nav-msgs python3-visualization-msgs python3-diagnostic-msgs
  python3-std-srvs python3-nodelet python3-tf2-ros python3-pytest python3-nose
  python3-yaml python3-numpy python3-matplotlib python3-venv python3-sklearn
  python3-scipy python3-pandas python3-seaborn python3-natsort python3-numexpr python3-argcomplete python3-colorama
  python3-pygments python3-packaging python3-pil python3-gpxpy python3-lxml
  python3-aiohttp python3-xmlschema python3-requests python3-sensor-msgs
  mosquitto python3-paho-mqtt iproute2 python3-psutil
  chromium chromium-driver python3-selenium python3-gdal openssl
  python3-flake8 clang-format
  xvfb xauth x11-apps imagemagick
  clang libclang-rt-14-dev
)

venv() {
  # What only PyPI has, in .venv beside Debian's packages (--system-site-packages): evo computes the report's
  # trajectory errors, simplekml writes its KML. Pinned; the benches add their peers to the same venv.
  local root py
  root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
  py="$root/.venv/bin/python"
  [ -x "$py" ] || /usr/bin/python3 -m venv --system-site-packages "$root/.venv"
  if ! "$py" -c "import evo, simplekml" 2>/dev/null; then
    echo "setup: installing evo and simplekml into .venv (PyPI)"
    "$root/.venv/bin/pip" install -q evo==1.38.1 simplekml==1.3.6
  fi
}

tools() {
  # Toxiproxy (a TCP fault proxy: latency, bandwidth), for bench/radio_faults only: the kernel here has no netem.
  # Built from the Go module proxy into .tools/bin; without Go the bench runs its other faults and says so.
  local root go
  root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
  [ -x "$root/.tools/bin/toxiproxy-server" ] && return 0
  go="$(command -v go || true)"
  [ -z "$go" ] && [ -x /usr/local/go/bin/go ] && go=/usr/local/go/bin/go
  if [ -z "$go" ]; then
    echo "setup: no Go toolchain: Toxiproxy not built (bench/radio_faults runs without latency and bandwidth faults)"
    return 0
  fi
  echo "setup: building Toxiproxy v2.11.0 into .tools/bin (Go module proxy)"
  mkdir -p "$root/.tools/bin"
  if GOBIN="$root/.tools/bin" GOFLAGS=-mod=mod "$go" install github.com/Shopify/toxiproxy/v2/cmd/server@v2.11.0; then
    mv "$root/.tools/bin/server" "$root/.tools/bin/toxiproxy-server"
  else
    echo "setup: Toxiproxy did not build (bench/radio_faults runs without latency and bandwidth faults)"
  fi
}

missing=()
for p in "${PACKAGES[@]}"; do
  # dpkg-query prints "install ok installed" only for a fully installed package.
  if [ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null)" != "install ok installed" ]; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  venv
  tools
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${#missing[@]} missing Debian packages: ${missing[*]}"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
venv
tools
echo "setup: done"
