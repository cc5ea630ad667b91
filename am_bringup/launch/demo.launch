<launch>
  <!-- The demo: the simulated aerial manipulator, the whole stack in one nodelet manager and
       RViz with the interactive end-effector goal (right-click it to plan).
         roslaunch am_bringup demo.launch [scenario:=s2a] [gui:=false] [send_goal:=true] -->
  <arg name="scenario" default="s1"/>
  <arg name="config_dir" default="$(find am_bringup)/config"/>
  <!-- Any serial arm (issue 22): its URDF and its per-joint settings (stack.launch) -->
  <arg name="urdf_file" default=""/>
  <arg name="arm_config" default=""/>
  <arg name="rviz_dir" default="$(find am_bringup)/rviz"/>
  <arg name="scenario_file" default="$(arg config_dir)/scenarios/$(arg scenario).yaml"/>
  <arg name="manager" default="am_manager"/>
  <arg name="frame_id" default="map"/>
  <arg name="mavros_ns" default="/mavros"/>
  <arg name="dynamixel_ns" default="/dynamixel_workbench"/>
  <arg name="gui" default="true"/>
  <!-- none | camera | lidar: the simulated onboard sensor builds the map in flight (stack.launch) -->
  <arg name="sensing" default="none"/>
  <arg name="record" default="false"/>  <!-- true: a rosbag of the flight into record_dir (stack.launch) -->
  <arg name="record_dir" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/am_flights')"/>
  <arg name="world_file" default=""/>
  <arg name="rviz_config" default="$(arg rviz_dir)/demo.rviz"/>
  <!-- Send the scenario's goal once everything is up and print the outcome. -->
  <arg name="send_goal" default="false"/>

  <include file="$(find am_bringup)/launch/headless.launch">
    <arg name="urdf_file" value="$(arg urdf_file)"/>
    <arg name="arm_config" value="$(arg arm_config)"/>
    <arg name="config_dir" value="$(arg config_dir)"/>
    <arg name="scenario_file" value="$(arg scenario_file)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="frame_id" value="$(arg frame_id)"/>
    <arg name="mavros_ns" value="$(arg mavros_ns)"/>
    <arg name="dynamixel_ns" value="$(arg dynamixel_ns)"/>
    <arg name="sensing" value="$(arg sensing)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="record_dir" value="$(arg record_dir)"/>
    <arg name="world_file" value="$(arg world_file)"/>
  </include>

  <node if="$(arg gui)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
  <node if="$(arg send_goal)" pkg="am_bringup" type="send_scenario_goal.py" name="send_scenario_goal" output="screen"
        args="--scenario $(arg scenario_file) --wait --odom-topic $(arg mavros_ns)/local_position/odom --joints-topic $(arg dynamixel_ns)/joint_states"/>
</launch>
