#!/usr/bin/env bash
# Builds the four catkin packages into the workspace $WS (default .ws/, outside version control).
# Usage: tools/build.sh   (env: WS, BUILD_TYPE=Release, JOBS=2)
set -eo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
WS="${WS:-$repo/.ws}"
BUILD_TYPE="${BUILD_TYPE:-Release}"
JOBS="${JOBS:-2}"
export PYENV_VERSION=system   # Debian's catkin tools need the system python (PLATFORM.md pitfall 1)
[ -f /opt/ros/noetic/setup.bash ] && source /opt/ros/noetic/setup.bash

mkdir -p "$WS/src"
touch "$WS/CATKIN_IGNORE"  # never crawl the workspace itself as a source tree
for pkg in am_msgs am_mapping am_planning am_bringup; do
  ln -sfn "$repo/$pkg" "$WS/src/$pkg"
done
cd "$WS"
catkin_make -j"$JOBS" \
  -DCMAKE_BUILD_TYPE="$BUILD_TYPE" -DCATKIN_ENABLE_TESTING=ON \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 "$@"
