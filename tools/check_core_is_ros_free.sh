#!/usr/bin/env bash
# Fails when a ROS-free library includes a ROS header: every folder of src/ and include/<pkg>/
# except the ROS adapters (src/ros, src/nodelets, include/<pkg>/ros, include/<pkg>/nodelets).
# Writes a JUnit XML.
set -eo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-/dev/null}"
cd "$repo"
ros='#include\s*[<"](ros/|nodelet/|tf2_ros/|pluginlib/|rosbag/|interactive_markers/|[a-z_]+_msgs/|[a-z_]+_srvs/)'
files=$(find am_mapping/src am_mapping/include am_planning/src am_planning/include \
          -not -path '*/src/ros/*' -not -path '*/src/nodelets/*' -not -path '*/include/*/ros/*' \
          -not -path '*/include/*/nodelets/*' -type f \( -name '*.h' -o -name '*.hpp' -o -name '*.cpp' \))
bad=$(grep -lE "$ros" $files || true)
mkdir -p "$(dirname "$out")"
if [ -n "$bad" ]; then
  echo "core_is_ros_free: FAILED, ROS headers in core files:"; echo "$bad"
  printf '<testsuite name="core_is_ros_free" tests="1" failures="1"><testcase name="no_ros_headers_in_core"><failure message="ROS headers in core">%s</failure></testcase></testsuite>\n' "$bad" > "$out"
  exit 1
fi
echo "core_is_ros_free: ok ($(echo "$files" | wc -w) files)"
echo '<testsuite name="core_is_ros_free" tests="1" failures="0"><testcase name="no_ros_headers_in_core"/></testsuite>' > "$out"
