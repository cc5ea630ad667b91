# Sourced (not run) by tools/run_tests.sh and tools/demo.sh: sets repo and WS (default
# <repo>/.ws) and the ROS environment of a run, with ROS's logs and home inside $WS.
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WS="${WS:-$repo/.ws}"
export PYENV_VERSION=system   # Debian's catkin tools need the system python (PLATFORM.md pitfall 1)
export ROS_HOME="$WS/ros_home" ROS_LOG_DIR="$WS/ros_home/log"
mkdir -p "$ROS_LOG_DIR"
if [ -f /opt/ros/noetic/setup.bash ]; then source /opt/ros/noetic/setup.bash; fi
