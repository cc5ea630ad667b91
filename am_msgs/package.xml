<?xml version="1.0"?>
<package format="2">
  <name>am_msgs</name>
  <version>0.1.0</version>
  <description>Messages, services and the ExecuteEeGoal action of the am_planner aerial-manipulator stack: corridors, coupled trajectories, plan results.</description>
  <maintainer email="dev@am-planner.org">am_planner developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>actionlib_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
