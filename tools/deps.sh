#!/usr/bin/env bash
# Installs every system dependency of am_planner. Idempotent: when all is present it takes
# seconds and needs neither root nor the network.
#  - Ubuntu 20.04 + ROS Noetic (/opt/ros/noetic): the rosdep keys of the four package.xml
#    files, plus the tools of the off-screen RViz tests.
#  - Debian 12: Debian's own ROS 1 packages (the list below).
# Installing needs root: run as root, or as a user with passwordless sudo (`sudo -n`: never a
# password prompt, so CI and scripts stop at once with a message instead of hanging).
# Tested by tools/test_deps.py with stub commands; it points these at its fakes:
#   AM_OS_RELEASE (default /etc/os-release), AM_ROS_ROOT (default /opt/ros) and rosdep's
#   own ROSDEP_SOURCE_PATH (default /etc/ros/rosdep/sources.list.d).
set -eo pipefail
cd "$(dirname "$0")/.."

os_release="${AM_OS_RELEASE:-/etc/os-release}"
ros_root="${AM_ROS_ROOT:-/opt/ros}"
[ -r "$os_release" ] || { echo "deps: cannot read $os_release (which OS is this?)" >&2; exit 1; }
os_field() { (. "$os_release"; eval "echo \"\${$1:-}\""); }
os_id="$(os_field ID)"
os_like="$(os_field ID_LIKE)"
os_version="$(os_field VERSION_ID)"
os_codename="$(os_field UBUNTU_CODENAME)"
[ -n "$os_codename" ] || os_codename="$(os_field VERSION_CODENAME)"

# The packages among "$@" that dpkg does not list as installed, one per line (one query).
missing_of() {
  [ $# -gt 0 ] || return 0
  local installed
  installed="$(dpkg-query -W -f='${Package} ${Status}\n' "$@" 2>/dev/null | awk '/ install ok installed$/ {print $1}' || true)"
  local p
  for p in "$@"; do
    grep -qxF "$p" <<< "$installed" || echo "$p"
  done
}

# Sets SUDO (empty as root, else `sudo -n`); stops with a message when neither works.
SUDO=()
need_root() {
  if [ "$(id -u)" -eq 0 ]; then return 0; fi
  if sudo -n true 2>/dev/null; then SUDO=(sudo -n); return 0; fi
  echo "deps: missing: $*" >&2
  echo "deps: installing needs root, and 'sudo -n' (no password prompt) was refused." >&2
  echo "deps: run 'make deps' as root or with passwordless sudo, or install the packages above yourself." >&2
  exit 1
}

# apt-get install, after one `apt-get update` per run (minimal images ship no package lists).
apt_updated=false
apt_install() {
  if ! $apt_updated; then
    "${SUDO[@]}" apt-get update -qq
    apt_updated=true
  fi
  echo "deps: installing $*"
  "${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "$@"
}

if [ "$os_id" = ubuntu ] || [[ " $os_like " == *" ubuntu "* ]]; then
  # ---- Ubuntu 20.04 + ROS Noetic: rosdep ----
  if [ "$os_codename" != focal ]; then
    echo "deps: Ubuntu $os_version ($os_codename): am_planner needs ROS Noetic, which exists for Ubuntu 20.04 (focal) only" >&2
    exit 1
  fi
  if [ -n "${ROS_DISTRO:-}" ] && [ "$ROS_DISTRO" != noetic ]; then
    echo "deps: ROS_DISTRO=$ROS_DISTRO: am_planner is a ROS 1 Noetic stack" >&2
    exit 1
  fi
  if [ ! -d "$ros_root/noetic" ]; then
    echo "deps: no ROS Noetic in $ros_root/noetic: install ros-noetic-ros-base first (http://wiki.ros.org/noetic/Installation/Ubuntu)" >&2
    exit 1
  fi
  # shellcheck disable=SC1090,SC1091
  if [ -f "$ros_root/noetic/setup.bash" ]; then source "$ros_root/noetic/setup.bash"; fi
  export ROS_DISTRO=noetic ROS_PYTHON_VERSION=3
  tools=(python3-rosdep xvfb xauth mesa-utils imagemagick x11-utils)  # rosdep itself; RViz harness
  rosdep_args=(--rosdistro noetic --from-paths am_msgs am_mapping am_planning am_bringup --ignore-src)
  mapfile -t missing < <(missing_of "${tools[@]}")
  if [ ${#missing[@]} -eq 0 ] && rosdep check "${rosdep_args[@]}" > /dev/null 2>&1; then
    echo "deps: all present (the rosdep keys of the 4 packages, and ${tools[*]})"
    exit 0
  fi
  if [ ${#missing[@]} -gt 0 ]; then need_root "${missing[@]}"; else need_root "rosdep keys (see: rosdep check ${rosdep_args[*]})"; fi
  [ ${#missing[@]} -eq 0 ] || apt_install "${missing[@]}"
  sources_dir="${ROSDEP_SOURCE_PATH%%:*}"
  sources_dir="${sources_dir:-/etc/ros/rosdep/sources.list.d}"
  if ! compgen -G "$sources_dir/*.list" > /dev/null; then
    "${SUDO[@]}" rosdep init
  fi
  # Noetic is end-of-life in rosdistro: since rosdep 0.14 a plain `rosdep update` skips it,
  # and then no Noetic key resolves. As the user, not root (rosdep's cache is per user).
  rosdep update --rosdistro noetic
  # Every key must resolve (no `-r`): an unresolved key stops here, naming the key.
  keys="$(rosdep keys "${rosdep_args[@]}")"
  # shellcheck disable=SC2086
  resolved="$(rosdep resolve --rosdistro noetic $keys)"
  # `rosdep resolve` prints '#<installer>' then that key's packages; all of ours are apt's.
  other="$(awk '/^#ROSDEP\[/ {next} /^#/ {inst = substr($0, 2); next} inst != "apt" && NF {print inst ": " $0}' <<< "$resolved")"
  if [ -n "$other" ]; then
    echo "deps: keys that need another installer than apt (use rosdep install): $other" >&2
    exit 1
  fi
  mapfile -t pkgs < <(awk '/^#/ {next} {for (i = 1; i <= NF; ++i) print $i}' <<< "$resolved" | sort -u)
  mapfile -t missing < <(missing_of "${pkgs[@]}")
  [ ${#missing[@]} -eq 0 ] || apt_install "${missing[@]}"
  rosdep check "${rosdep_args[@]}"
  exit 0
fi

if [ "$os_id" != debian ]; then
  echo "deps: $os_id $os_version is not supported: use Ubuntu 20.04 with ROS Noetic, or Debian 12" >&2
  exit 1
fi

# ---- Debian 12: Debian's own ROS 1 packages ----
PKGS=(
  # build tools
  cmake g++ make catkin python3-catkin-pkg
  # ROS 1 as packaged by Debian
  ros-core-dev ros-viz-dev rviz librviz-dev libnodelet-dev libnodeletlib-dev rosbash
  libtf2-ros-dev libtf2-eigen-dev libtf2-geometry-msgs-dev libtf2-sensor-msgs-dev
  libinteractive-markers-dev ros-visualization-msgs python3-rostest librostest-dev
  libactionlib-dev libactionlib-msgs-dev python3-actionlib python3-actionlib-msgs
  python3-geometry-msgs python3-visualization-msgs python3-tf2-msgs python3-tf2-ros tf2-tools
  python3-nav-msgs python3-sensor-msgs python3-std-srvs python3-trajectory-msgs
  ros-robot-state-publisher liburdf-dev liburdfdom-dev libconsole-bridge-dev
  # live tuning (dynamic_reconfigure: the .cfg generator and dynparam)
  libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure
  # recorded flights (record:=true, flight_report)
  python3-rosbag
  # numerics, maps, search
  libeigen3-dev libnlopt-dev libnlopt-cxx-dev liboctomap-dev libompl-dev libyaml-cpp-dev libgtest-dev
  python3-yaml
  # make bench: the renderer's figures (tools/bench/)
  python3-matplotlib python3-numpy
  # off-screen RViz
  xvfb xauth mesa-utils imagemagick x11-utils
)
mapfile -t missing < <(missing_of "${PKGS[@]}")
if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#PKGS[@]} system packages present"
  exit 0
fi
need_root "${missing[@]}"
apt_install "${missing[@]}"
