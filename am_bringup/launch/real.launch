<launch>
  <!-- Real hardware: expects mavros (PX4) and dynamixel_workbench_controllers to be running.
       Planning (mapping + planning + goal marker) may run on a ground station and the bridge
       onboard, as separate ROS machines sharing one master:
         ground station: roslaunch am_bringup real.launch run_bridge:=false
         onboard:        roslaunch am_bringup real.launch run_planning:=false
       or both on one machine (default). The bridge always gets its own manager, so no solve
       and no map update can share its threads. Map: a scenario file or an OctoMap .bt. -->
  <arg name="config_dir" default="$(find am_bringup)/config"/>
  <!-- Any serial arm (issue 22): its URDF and its per-joint settings (stack.launch) -->
  <arg name="urdf_file" default=""/>
  <arg name="arm_config" default=""/>
  <arg name="rviz_dir" default="$(find am_bringup)/rviz"/>
  <arg name="scenario" default="s1"/>
  <!-- scenario:=none uses no scenario file: give the site's OctoMap, map_file:=/abs/path/site.bt -->
  <arg name="scenario_file" default="$(eval '' if arg('scenario') == 'none' else arg('config_dir') + '/scenarios/' + arg('scenario') + '.yaml')"/>
  <arg name="map_file" default=""/>
  <arg name="run_planning" default="true"/>
  <arg name="run_bridge" default="true"/>
  <arg name="gui" default="false"/>
  <arg name="frame_id" default="map"/>
  <arg name="mavros_ns" default="/mavros"/>
  <arg name="dynamixel_ns" default="/dynamixel_workbench"/>
  <arg name="odom_topic" default="$(arg mavros_ns)/local_position/odom"/>
  <arg name="joint_state_topic" default="$(arg dynamixel_ns)/joint_states"/>
  <arg name="manager" default="am_manager"/>
  <arg name="bridge_manager" default="am_bridge_manager"/>
  <!-- The bridge's geofence "[x, y, z]" (m); default: the map's bounds (see stack.launch). On
       a split setup give the onboard bridge the same scenario / map_file as the ground station. -->
  <arg name="geofence_min" default=""/>
  <arg name="geofence_max" default=""/>
  <!-- Flying into the unknown on the real sensor: camera | lidar (none: the given map). The
       map starts unknown within the scenario's bounds and is built from cloud_topic; plans
       commit only to observed free space (planning.yaml online/). No simulated sensor runs. -->
  <arg name="sensing" default="none"/>
  <arg name="record" default="false"/>  <!-- true: a rosbag of the flight into record_dir (stack.launch) -->
  <arg name="record_dir" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/am_flights')"/>
  <arg name="cloud_topic" default="/camera/depth/color/points"/>

  <include file="$(find am_bringup)/launch/stack.launch">
    <arg name="urdf_file" value="$(arg urdf_file)"/>
    <arg name="arm_config" value="$(arg arm_config)"/>
    <arg name="config_dir" value="$(arg config_dir)"/>
    <arg name="scenario_file" value="$(arg scenario_file)"/>
    <arg name="map_file" value="$(arg map_file)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="bridge_manager" value="$(arg bridge_manager)"/>
    <arg name="start_manager" value="$(arg run_planning)"/>
    <arg name="start_bridge_manager" value="$(arg run_bridge)"/>
    <arg name="run_planning" value="$(arg run_planning)"/>
    <arg name="run_bridge" value="$(arg run_bridge)"/>
    <arg name="run_simulator" value="false"/>
    <arg name="run_robot_state_publisher" value="$(arg run_bridge)"/>
    <arg name="frame_id" value="$(arg frame_id)"/>
    <arg name="mavros_ns" value="$(arg mavros_ns)"/>
    <arg name="dynamixel_ns" value="$(arg dynamixel_ns)"/>
    <arg name="odom_topic" value="$(arg odom_topic)"/>
    <arg name="joint_state_topic" value="$(arg joint_state_topic)"/>
    <arg name="geofence_min" value="$(arg geofence_min)"/>
    <arg name="geofence_max" value="$(arg geofence_max)"/>
    <arg name="sensing" value="$(arg sensing)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="record_dir" value="$(arg record_dir)"/>
    <arg name="cloud_topic" value="$(arg cloud_topic)"/>
  </include>

  <node if="$(eval arg('gui') and arg('run_planning'))" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_dir)/demo.rviz"/>
</launch>
