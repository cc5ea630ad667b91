<launch>
  <!-- The am_planner nodelets, shared by demo.launch, headless.launch and real.launch.
       Mapping, planning and the goal marker share one manager (the planner reads the map in
       process); the bridge and the simulator join it unless bridge_manager names another. -->
  <arg name="config_dir" default="$(find am_bringup)/config"/>
  <arg name="scenario" default="s1"/>
  <arg name="scenario_file" default="$(arg config_dir)/scenarios/$(arg scenario).yaml"/>
  <!-- Map: the scenario's boxes, and/or an OctoMap .bt (scenario_file empty + map_file:=/abs/x.bt for a .bt alone). -->
  <arg name="map_file" default=""/>
  <arg name="manager" default="am_manager"/>
  <arg name="bridge_manager" default="$(arg manager)"/>
  <arg name="start_manager" default="true"/>
  <arg name="start_bridge_manager" default="false"/>
  <arg name="run_planning" default="true"/>   <!-- mapping + planning + goal marker -->
  <arg name="run_bridge" default="true"/>
  <arg name="run_simulator" default="false"/>
  <arg name="simulator_manager" default="$(arg manager)"/>
  <arg name="time_scale" default="0"/>  <!-- simulator clock/time_scale (needs /use_sim_time; headless.launch sets it) -->
  <!-- s, overrides planning.yaml's state_timeout when set (the soak scales it with time_scale) -->
  <arg name="planning_state_timeout" default=""/>
  <!-- false: the stack outlives a dead mapping / planning loader (the split-manager fault test) -->
  <arg name="planning_required" default="true"/>
  <arg name="frame_id" default="map"/>
  <!-- Flying into the unknown with the simulated onboard sensor (config/sensor.yaml): none (the
       map is given: the scenario's boxes and/or map_file), camera or lidar (with run_simulator:
       the scenario's geometry, or world_file's .bt, becomes the simulated world that only the
       sensor nodelet sees; the mapping nodelet starts from an empty map of the scenario's bounds
       and builds it from the sensor's clouds). -->
  <arg name="sensing" default="none"/>
  <arg name="world_file" default=""/>
  <!-- Recorded flights: record:=true records a rosbag of the flight topics (goals, results,
       trajectories, setpoints, odometry, joint states, map updates; scripts/flight_topics.py)
       into record_dir, one bag per launch; `rosrun am_bringup flight_report BAG` reports it. -->
  <arg name="record" default="false"/>
  <arg name="record_dir" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/am_flights')"/>
  <!-- the PointCloud2 the mapping nodelet builds the map from with sensing (real robot: the
       camera's or lidar's driver topic; simulation: the simulated sensor's) -->
  <arg name="cloud_topic" default="/sensor/cloud"/>
  <!-- m, the mapping nodelet's max_range: must equal sensor.yaml's <model>/max_range -->
  <arg name="sensor_max_range" default="$(eval 10.0 if sensing == 'lidar' else 5.0)"/>
  <!-- m, the mapping nodelet's free bubble at the start pose with a sensor (0 with sensing none) -->
  <arg name="free_bubble_radius" default="1.0"/>
  <!-- Interfaces of the lab (REFERENCE.md section 5). -->
  <arg name="mavros_ns" default="/mavros"/>
  <arg name="dynamixel_ns" default="/dynamixel_workbench"/>
  <arg name="odom_topic" default="$(arg mavros_ns)/local_position/odom"/>
  <arg name="joint_state_topic" default="$(arg dynamixel_ns)/joint_states"/>
  <!-- robot_description (URDF from robot.yaml) always; robot_state_publisher (arm TF from the
       joint states) once per robot: real.launch runs it where the bridge runs. -->
  <arg name="run_robot_state_publisher" default="true"/>
  <!-- Any serial arm (issue 22): urdf_file:=ARM.urdf becomes robot_description, whose chain
       base_link -> end_effector every nodelet plans, streams and simulates; arm_config:=ARM.yaml
       gives the per-joint settings for its N joints (joint_names, limits/joint_rate_max,
       servos/max_rate) and the self-filter bodies on its frames (config/arms/*.yaml), loaded
       over mapping.yaml, planning.yaml, bridge.yaml and simulator.yaml. Empty: the shipped
       2-DoF robot. -->
  <arg name="urdf_file" default=""/>
  <arg name="arm_config" default=""/>

  <include file="$(find am_bringup)/launch/robot_description.launch">
    <arg name="config_dir" value="$(arg config_dir)"/>
    <arg name="joint_state_topic" value="$(arg joint_state_topic)"/>
    <arg name="run_robot_state_publisher" value="$(arg run_robot_state_publisher)"/>
    <arg name="urdf_file" value="$(arg urdf_file)"/>
  </include>
  <!-- The bridge's geofence, "[x, y, z]" in m (frame_id): by default the bounds of the map the
       mapping nodelet builds (the scenario's map bounds, else the .bt's bounding box, else
       mapping.yaml's empty-map bounds), computed by am_map_bounds. Give both to fly a smaller box. -->
  <arg name="geofence_min" default=""/>
  <arg name="geofence_max" default=""/>
  <arg name="map_bounds_cmd" default="rosrun am_mapping am_map_bounds --scenario '$(arg scenario_file)' --map-file '$(arg map_file)' --mapping-config '$(arg config_dir)/mapping.yaml'"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen">
    <param name="num_worker_threads" value="4"/>
  </node>
  <node if="$(arg start_bridge_manager)" pkg="nodelet" type="nodelet" name="$(arg bridge_manager)" args="manager" output="screen"/>

  <group if="$(arg run_planning)">
    <node pkg="nodelet" type="nodelet" name="mapping" args="load am_mapping/MappingNodelet $(arg manager)" output="screen" required="$(arg planning_required)">
      <rosparam command="load" file="$(arg config_dir)/mapping.yaml"/>
      <rosparam if="$(eval arm_config != '')" command="load" file="$(arg arm_config)"/>  <!-- self_filter/bodies -->
      <param name="frame_id" value="$(arg frame_id)"/>
      <param if="$(eval sensing == 'none')" name="scenario" value="$(arg scenario_file)"/>
      <param if="$(eval sensing == 'none')" name="map_file" value="$(arg map_file)"/>
      <!-- With a sensor: no geometry given, an empty map of the scenario's bounds from its clouds. -->
      <param unless="$(eval sensing == 'none')" name="bounds_min" type="yaml" command="rosrun am_mapping am_map_bounds --scenario '$(arg scenario_file)' --map-file '$(arg world_file)' --mapping-config '$(arg config_dir)/mapping.yaml' min"/>
      <param unless="$(eval sensing == 'none')" name="bounds_max" type="yaml" command="rosrun am_mapping am_map_bounds --scenario '$(arg scenario_file)' --map-file '$(arg world_file)' --mapping-config '$(arg config_dir)/mapping.yaml' max"/>
      <param unless="$(eval sensing == 'none')" name="max_range" type="double" value="$(arg sensor_max_range)"/>
      <param name="odom_topic" value="$(arg odom_topic)"/>
      <!-- With a sensor: the known-free bubble at the start pose (m) and ~sensor_status. 1.0 m holds
           the robot at rest whatever its arm pose (the end effector is at most shoulder_offset +
           link1_length + link2_length = 0.59 m from the CoM, the rotor discs 0.345 + 0.12 m) plus
           half a voxel diagonal (0.09 m at 0.1 m), so every voxel the hull touches is free, plus
           0.3 m for the first corridor polyhedron and the stopping tail of the first committed plan. -->
      <param unless="$(eval sensing == 'none')" name="free_bubble_radius" type="double" value="$(arg free_bubble_radius)"/>
      <param unless="$(eval sensing == 'none')" name="expect_clouds" type="bool" value="true"/>
      <remap unless="$(eval sensing == 'none')" from="mapping/cloud_in" to="$(arg cloud_topic)"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="planning" args="load am_planning/PlanningNodelet $(arg manager)" output="screen" required="$(arg planning_required)">
      <rosparam command="load" file="$(arg config_dir)/robot.yaml" ns="robot"/>
      <rosparam command="load" file="$(arg config_dir)/planning.yaml"/>
      <rosparam if="$(eval arm_config != '')" command="load" file="$(arg arm_config)"/>
      <param name="frame_id" value="$(arg frame_id)"/>
      <param name="odom_topic" value="$(arg odom_topic)"/>
      <param name="joint_state_topic" value="$(arg joint_state_topic)"/>
      <param unless="$(eval planning_state_timeout == '')" name="state_timeout" type="double" value="$(arg planning_state_timeout)"/>
      <!-- With a sensor: plans commit only to observed free space (planning.yaml online/). -->
      <param name="online/enabled" value="$(eval sensing != 'none')"/>
      <!-- The sensor's mount and view (sensor.yaml, also on a real robot): turns to look. -->
      <rosparam unless="$(eval sensing == 'none')" command="load" file="$(arg config_dir)/sensor.yaml" ns="online/sensor"/>
      <param unless="$(eval sensing == 'none')" name="online/sensor/model" value="$(arg sensing)"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="goal_marker" args="load am_planning/GoalMarkerNodelet $(arg manager)" output="screen">
      <param name="frame_id" value="$(arg frame_id)"/>
      <!-- Starts at the scenario's goal, if there is a scenario. -->
      <rosparam if="$(eval scenario_file != '')" command="load" file="$(arg scenario_file)" ns="scenario"/>
      <remap from="goal_marker/ee_goal_full" to="planning/ee_goal_full"/>
      <remap from="goal_marker/result" to="planning/result"/>
    </node>
  </group>

  <node if="$(arg run_bridge)" pkg="nodelet" type="nodelet" name="bridge" args="load am_planning/BridgeNodelet $(arg bridge_manager)" output="screen" required="true">
    <rosparam command="load" file="$(arg config_dir)/robot.yaml" ns="robot"/>
    <rosparam command="load" file="$(arg config_dir)/bridge.yaml"/>
    <rosparam if="$(eval arm_config != '')" command="load" file="$(arg arm_config)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
    <param name="topics/odometry" value="$(arg odom_topic)"/>
    <param name="topics/joint_states" value="$(arg joint_state_topic)"/>
    <param name="topics/setpoint_raw" value="$(arg mavros_ns)/setpoint_raw/local"/>
    <param name="topics/setpoint_position" value="$(arg mavros_ns)/setpoint_position/local"/>
    <param name="topics/joint_trajectory" value="$(arg dynamixel_ns)/joint_trajectory"/>
    <param if="$(eval geofence_min == '')" name="geofence_min" type="yaml" command="$(arg map_bounds_cmd) min"/>
    <param if="$(eval geofence_max == '')" name="geofence_max" type="yaml" command="$(arg map_bounds_cmd) max"/>
    <param unless="$(eval geofence_min == '')" name="geofence_min" type="yaml" value="$(arg geofence_min)"/>
    <param unless="$(eval geofence_max == '')" name="geofence_max" type="yaml" value="$(arg geofence_max)"/>
    <remap from="bridge/trajectory" to="planning/trajectory"/>
  </node>

  <node if="$(arg run_simulator)" pkg="nodelet" type="nodelet" name="simulator" args="load am_planning/SimulatorNodelet $(arg simulator_manager)" output="screen" required="true">
    <rosparam command="load" file="$(arg config_dir)/robot.yaml" ns="robot"/>
    <rosparam command="load" file="$(arg config_dir)/simulator.yaml"/>
    <rosparam if="$(eval arm_config != '')" command="load" file="$(arg arm_config)"/>
    <!-- The simulated robot starts at the scenario's start state (read from the scenario file). -->
    <param name="initial/position" type="yaml" command="rosrun am_bringup scenario_start.py $(arg scenario_file) position"/>
    <param name="initial/yaw" type="yaml" command="rosrun am_bringup scenario_start.py $(arg scenario_file) yaw"/>
    <param name="initial/joints" type="yaml" command="rosrun am_bringup scenario_start.py $(arg scenario_file) joints"/>
    <param name="frame_id" value="$(arg frame_id)"/>
    <param name="clock/time_scale" type="double" value="$(arg time_scale)"/>
    <param name="topics/odometry" value="$(arg odom_topic)"/>
    <param name="topics/pose" value="$(arg mavros_ns)/local_position/pose"/>
    <param name="topics/state" value="$(arg mavros_ns)/state"/>
    <param name="topics/joint_states" value="$(arg joint_state_topic)"/>
    <param name="topics/setpoint_raw" value="$(arg mavros_ns)/setpoint_raw/local"/>
    <param name="topics/setpoint_position" value="$(arg mavros_ns)/setpoint_position/local"/>
    <param name="topics/joint_trajectory" value="$(arg dynamixel_ns)/joint_trajectory"/>
  </node>
  <group if="$(arg run_simulator)">
    <node unless="$(eval sensing == 'none')" pkg="nodelet" type="nodelet" name="sensor" args="load am_planning/SensorNodelet $(arg simulator_manager)" output="screen" required="true">
      <rosparam command="load" file="$(arg config_dir)/sensor.yaml"/>
      <param name="model" value="$(arg sensing)"/>
      <param name="frame_id" value="$(arg frame_id)"/>
      <param name="odom_topic" value="$(arg odom_topic)"/>
      <param name="world_scenario" value="$(arg scenario_file)"/>
      <param name="world_file" value="$(arg world_file)"/>
    </node>
  </group>

  <node if="$(arg record)" pkg="am_bringup" type="record_flight" name="flight_recorder" output="screen"
        args="$(arg record_dir) --mavros-ns $(arg mavros_ns) --dynamixel-ns $(arg dynamixel_ns)"/>
</launch>
