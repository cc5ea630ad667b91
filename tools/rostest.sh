#!/usr/bin/env bash
# Runs one of the system rostests by hand: tools/rostest.sh test/<name>.test [args...]
# (test/ is am_bringup's test folder through a symlink, so rostest is told the package.)
set -eo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
WS="${WS:-$repo/.ws}"
export PYENV_VERSION=system ROS_HOME="${ROS_HOME:-$WS/ros_home}"
source "$WS/devel/setup.bash"
file="$(realpath "$1")"; shift
exec rostest --pkgdir="$WS/src/am_bringup" --package=am_bringup "$file" "$@"
