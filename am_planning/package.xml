<?xml version="1.0"?>
<package format="2">
  <name>am_planning</name>
  <version>0.1.0</version>
  <description>Coupled multirotor + arm trajectory planning (dynamic robot polyhedron, flat-output polynomials, NLopt SLSQP): a ROS-free core library, the am_plan tool, and the planning, bridge and simulator nodelets.</description>
  <maintainer email="dev@am-planner.org">am_planner developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>am_msgs</depend>
  <depend>am_mapping</depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>trajectory_msgs</depend>
  <depend>interactive_markers</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>eigen</depend>
  <!-- rosdep keys of Noetic/focal (there is no 'nlopt' key): the C library and nlopt.hpp -->
  <depend>libnlopt-dev</depend>
  <depend>libnlopt-cxx-dev</depend>
  <depend>octomap</depend>
  <depend>yaml-cpp</depend>
  <!-- the arm chain from a URDF (ROS-free core: urdfdom, console_bridge) -->
  <depend>liburdfdom-dev</depend>
  <depend>libconsole-bridge-dev</depend>
  <test_depend>rostest</test_depend>
  <test_depend>urdf</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
