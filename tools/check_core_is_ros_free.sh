#!/usr/bin/env bash
# Fails when a ROS-free core library (src/core, src/io, src/tools and the headers under
# include/<pkg>/ except include/<pkg>/ros/) includes a ROS header. Writes a JUnit XML.
set -eo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-/dev/null}"
cd "$repo"
ros='#include\s*[<"](ros/|nodelet/|tf2_ros/|pluginlib/|rosbag/|interactive_markers/|[a-z_]+_msgs/|[a-z_]+_srvs/)'
files=$(find am_mapping am_planning \( -path '*/src/core/*' -o -path '*/src/io/*' -o -path '*/src/tools/*' \
          -o \( -path '*/include/*' -a -not -path '*/include/*/ros/*' \) \) -type f \( -name '*.h' -o -name '*.hpp' -o -name '*.cpp' \))
bad=$(grep -lE "$ros" $files || true)
mkdir -p "$(dirname "$out")"
if [ -n "$bad" ]; then
  echo "core_is_ros_free: FAILED, ROS headers in core files:"; echo "$bad"
  printf '<testsuite name="core_is_ros_free" tests="1" failures="1"><testcase name="no_ros_headers_in_core"><failure message="ROS headers in core">%s</failure></testcase></testsuite>\n' "$bad" > "$out"
  exit 1
fi
echo "core_is_ros_free: ok ($(echo "$files" | wc -w) files)"
echo '<testsuite name="core_is_ros_free" tests="1" failures="0"><testcase name="no_ros_headers_in_core"/></testsuite>' > "$out"
