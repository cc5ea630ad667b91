<?xml version="1.0"?>
<package format="2">
  <name>am_bringup</name>
  <version>0.1.0</version>
  <description>Launch files, per-nodelet YAML configuration and RViz configs of the am_planner stack (simulation, headless and real hardware).</description>
  <maintainer email="dev@am-planner.org">am_planner developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>am_msgs</exec_depend>
  <exec_depend>am_mapping</exec_depend>
  <exec_depend>am_planning</exec_depend>
  <exec_depend>nodelet</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <!-- robot_description (scripts/robot_urdf.py) and the arm's TF -->
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <!-- rosrun in stack.launch (scenario_start.py) -->
  <exec_depend>rosbash</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <!-- send_scenario_goal.py (wait mode) reads odometry and joint states -->
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- make bench: tools/bench/render.py figures -->
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <!-- record:=true and flight_report (rosbag), rosrun dynamic_reconfigure dynparam -->
  <exec_depend>rosbag</exec_depend>
  <exec_depend>dynamic_reconfigure</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosgraph</test_depend>
  <test_depend>actionlib</test_depend>
  <!-- off-screen RViz tests (test/rviz_harness.py) -->
  <test_depend>xvfb</test_depend>
  <test_depend>imagemagick</test_depend>
</package>
