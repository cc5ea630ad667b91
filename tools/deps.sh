#!/usr/bin/env bash
# Installs every system dependency of am_planner. Idempotent: seconds when all is present.
#  - Ubuntu + ROS Noetic (/opt/ros/noetic): rosdep, from the keys in the package.xml files.
#  - Debian 12: Debian's own ROS 1 packages (see shared/PLATFORM.md).
set -eo pipefail
cd "$(dirname "$0")/.."

SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"

if [ -d /opt/ros/noetic ]; then
  # shellcheck disable=SC1091
  source /opt/ros/noetic/setup.bash
  rosdep install --from-paths am_msgs am_mapping am_planning am_bringup --ignore-src -y -r
  exec $SUDO apt-get install -y --no-install-recommends xvfb xauth mesa-utils imagemagick
fi

PKGS=(
  # build tools
  cmake g++ make catkin python3-catkin-pkg
  # ROS 1 as packaged by Debian
  ros-core-dev ros-viz-dev rviz librviz-dev libnodelet-dev libnodeletlib-dev rosbash
  libtf2-ros-dev libtf2-eigen-dev libtf2-geometry-msgs-dev libtf2-sensor-msgs-dev
  libinteractive-markers-dev ros-visualization-msgs python3-rostest librostest-dev
  python3-geometry-msgs python3-visualization-msgs python3-tf2-msgs python3-tf2-ros tf2-tools
  python3-nav-msgs python3-sensor-msgs python3-std-srvs python3-trajectory-msgs
  # numerics, maps, search
  libeigen3-dev libnlopt-dev libnlopt-cxx-dev liboctomap-dev libompl-dev libyaml-cpp-dev libgtest-dev
  python3-yaml
  # make bench: the renderer's figures (tools/bench/)
  python3-matplotlib python3-numpy
  # off-screen RViz
  xvfb xauth mesa-utils imagemagick x11-utils
)

missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#PKGS[@]} system packages present"
  exit 0
fi
echo "deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
