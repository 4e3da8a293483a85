#!/usr/bin/env bash
# catkin_make the workspace in Release. BUILD_TYPE=Debug (or another) is honoured but warned about.
set -eo pipefail
source "$(dirname "$0")/env.sh"
BUILD_TYPE=${BUILD_TYPE:-Release}
if [ "$BUILD_TYPE" != "Release" ]; then
  echo "=================================================================="
  echo "WARNING: building with CMAKE_BUILD_TYPE=$BUILD_TYPE, not Release."
  echo "Timings and real-time behaviour of this build are not representative."
  echo "=================================================================="
fi
cd "$WS"
# Without this folder the first configure caches an empty PYTHONPATH and Python tests cannot import our messages.
mkdir -p devel/lib/python3/dist-packages
JOBS=${JOBS:-$(nproc)}
catkin_make -DCMAKE_BUILD_TYPE="$BUILD_TYPE" -DCATKIN_ENABLE_TESTING=ON -j"$JOBS" "$@" 2>&1 \
  | sed -u -E '/^make\[[0-9]+\]: (Entering|Leaving) directory/d' 
