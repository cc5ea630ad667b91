<launch>
  <!-- The whole stack in simulation, no GUI: simulator + mapping + planning + goal marker +
       bridge in one nodelet manager. The base of the tests and of `make demo`.
         roslaunch am_bringup headless.launch scenario:=s2a -->
  <arg name="scenario" default="s1"/>
  <arg name="config_dir" default="$(find am_bringup)/config"/>
  <!-- Any serial arm (issue 22): its URDF and its per-joint settings (stack.launch) -->
  <arg name="urdf_file" default=""/>
  <arg name="arm_config" default=""/>
  <arg name="scenario_file" default="$(arg config_dir)/scenarios/$(arg scenario).yaml"/>
  <arg name="manager" default="am_manager"/>
  <arg name="frame_id" default="map"/>
  <arg name="mavros_ns" default="/mavros"/>
  <arg name="dynamixel_ns" default="/dynamixel_workbench"/>
  <arg name="run_simulator" default="true"/>
  <arg name="run_bridge" default="true"/>
  <!-- > 0: accelerated simulated time. The simulator drives /clock (its clock/time_scale,
       config/simulator.yaml) and every node runs on /use_sim_time; the soak uses it. -->
  <arg name="time_scale" default="0"/>
  <param if="$(eval float(time_scale) > 0)" name="/use_sim_time" value="true"/>
  <!-- s, planning's state_timeout (default: planning.yaml's 0.5 s) -->
  <arg name="planning_state_timeout" default=""/>
  <!-- none | camera | lidar: the simulated onboard sensor builds the map in flight (stack.launch) -->
  <arg name="sensing" default="none"/>
  <arg name="record" default="false"/>  <!-- true: a rosbag of the flight into record_dir (stack.launch) -->
  <arg name="record_dir" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/am_flights')"/>
  <arg name="world_file" default=""/>

  <include file="$(find am_bringup)/launch/stack.launch">
    <arg name="urdf_file" value="$(arg urdf_file)"/>
    <arg name="arm_config" value="$(arg arm_config)"/>
    <arg name="config_dir" value="$(arg config_dir)"/>
    <arg name="scenario_file" value="$(arg scenario_file)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="frame_id" value="$(arg frame_id)"/>
    <arg name="mavros_ns" value="$(arg mavros_ns)"/>
    <arg name="dynamixel_ns" value="$(arg dynamixel_ns)"/>
    <arg name="run_simulator" value="$(arg run_simulator)"/>
    <arg name="run_bridge" value="$(arg run_bridge)"/>
    <arg name="time_scale" value="$(arg time_scale)"/>
    <arg name="planning_state_timeout" value="$(arg planning_state_timeout)"/>
    <arg name="sensing" value="$(arg sensing)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="record_dir" value="$(arg record_dir)"/>
    <arg name="world_file" value="$(arg world_file)"/>
  </include>
</launch>
