<!-- One library per nodelet (src/nodelets/<nodelet>/). -->
<class_libraries>
<library path="lib/libam_planning_planning_nodelet">
  <class name="am_planning/PlanningNodelet" type="am_planning::PlanningNodelet" base_class_type="nodelet::Nodelet">
    <description>Plans coupled multirotor + arm trajectories to end-effector goals on a worker thread.</description>
  </class>
</library>
<library path="lib/libam_planning_goal_marker_nodelet">
  <class name="am_planning/GoalMarkerNodelet" type="am_planning::GoalMarkerNodelet" base_class_type="nodelet::Nodelet">
    <description>6-DoF interactive marker for the end-effector goal: menu / click plans, colour and text show the last outcome.</description>
  </class>
</library>
<library path="lib/libam_planning_bridge_nodelet">
  <class name="am_planning/BridgeNodelet" type="am_planning::BridgeNodelet" base_class_type="nodelet::Nodelet">
    <description>Streams the active coupled trajectory as mavros setpoints (setpoint_raw/local or setpoint_position/local) and short Dynamixel joint trajectories at a fixed rate on its own thread; holds before, after and on stale odometry.</description>
  </class>
</library>
<library path="lib/libam_planning_sim_nodelet">
  <class name="am_planning/SimulatorNodelet" type="am_planning::SimulatorNodelet" base_class_type="nodelet::Nodelet">
    <description>Stands in for PX4 + mavros + Dynamixel servos: multirotor dynamics under a cascaded controller, rate-limited servos; publishes mavros odometry/pose/state, joint states and TF.</description>
  </class>
</library>
<library path="lib/libam_planning_sensor_nodelet">
  <class name="am_planning/SensorNodelet" type="am_planning::SensorNodelet" base_class_type="nodelet::Nodelet">
    <description>Simulated onboard depth camera or 360-degree lidar: ray-casts the simulated world (scenario boxes, .bt voxels) with occlusion from the odometry pose and publishes PointCloud2 in the sensor frame.</description>
  </class>
</library>
</class_libraries>
