# Bridge nodelet (am_planning/BridgeNodelet): trajectory -> mavros + Dynamixel setpoints.
# Also needs robot/ (config/robot.yaml, loaded with ns="robot") and robot_description: the arm's joint limits.
# Units: metres, radians, seconds, Hz. Input ~trajectory (am_msgs/CoupledTrajectory; its
# header.stamp is when tau = 0 is flown); output ~status (std_msgs/String, latched):
# "tracking plan <id> (...)" or "hold: <reason>".
frame_id: map              # frame of trajectories and setpoints (trajectories in another frame are refused)
rate_hz: 50.0              # setpoint stream rate [10, 500]; PX4 leaves OFFBOARD below 2 Hz
setpoint_mode: raw         # raw: mavros_msgs/PositionTarget on topics/setpoint_raw (pos+vel+acc+yaw+yaw rate)
                           # position: geometry_msgs/PoseStamped on topics/setpoint_position (pos+yaw)
topics:
  odometry: /mavros/local_position/odom              # nav_msgs/Odometry (freshness, initial hold pose)
  joint_states: /dynamixel_workbench/joint_states    # sensor_msgs/JointState (initial arm hold pose)
  state: /mavros/state                               # mavros_msgs/State (FCU mode, see gate_on_offboard)
  setpoint_raw: /mavros/setpoint_raw/local
  setpoint_position: /mavros/setpoint_position/local
  joint_trajectory: /dynamixel_workbench/joint_trajectory  # trajectory_msgs/JointTrajectory, radians
gate_on_offboard: true     # once /mavros/state reports a mode: outside OFFBOARD the hold follows the odometry
                           # (engaging OFFBOARD keeps the vehicle where it is), a running trajectory is abandoned
                           # and new ones are refused; no state messages: no gating
joint_names: [joint1, joint2]  # the arm joints as the servos name them (trajectories naming others are refused)
arm_points: 2              # points per streamed short joint trajectory
arm_point_dt: 0.0          # s between them and from now to the first (0: 0.75 / rate_hz, i.e. the short trajectory
                           # lasts 1.5 periods: dynamixel_workbench, which drops trajectories arriving while one
                           # runs, then runs every other one with half a period of timing margin either way)
status_rate_hz: 2.0        # ~status repeat rate (also published on every change)
max_start_lag_s: 0.5       # s: refuse a trajectory whose start already lies further in the past
odom_timeout_s: 0.5        # s: older odometry is stale -> hold, abandon the trajectory, refuse new ones
joint_state_timeout_s: 0.5 # s: joint states older than this (once seen) are stale: the same (the arm holds too)
# Safety envelope (am_planning::TrajectoryGuard), independent of the planner. Every trajectory is
# checked whole (every check_dt and at its end) before its first setpoint, and refused whole, with
# the reason on ~status, when it is not finite, when the multirotor CoM or the end-effector leaves
# the geofence, when a limit below is exceeded by more than limits/tolerance, when a joint leaves
# robot/joint_min..joint_max, or when it does not start at the command streamed then. Every
# setpoint moving further from the previous one than these limits allow in one period is never
# sent (the trajectory is abandoned and the previous setpoint held). Required (no defaults):
# geofence_min / geofence_max: m, world frame; no default here: the launch files fill them from the
#   scenario's map bounds or the .bt's bounding box (rosrun am_mapping am_map_bounds).
limits:
  v_max: [1.5, 1.5, 1.5]           # m/s per world axis (planning.yaml limits)
  a_max: [1.0, 1.0, 1.0]           # m/s^2 per world axis
  yaw_rate_max: 0.1                # rad/s
  joint_rate_max: [0.2, 0.2]       # rad/s per joint
  tolerance: 0.05                  # fraction the limits may be exceeded by (the planner enforces them at samples)
max_start_offset_m: 0.2    # m: where a trajectory takes over it must be this close to the commanded position
                           # (and, from a hold, to the odometry position)
max_start_velocity_offset: 0.3   # m/s: ... and this close to the commanded velocity
max_start_yaw_offset: 0.1        # rad: ... to the commanded yaw
max_start_joint_offset: 0.1      # rad: ... to the commanded joint angles
# Optional, with these defaults:
joint_limit_tolerance: 0.001     # rad beyond robot/joint_min..joint_max still accepted
max_boundary_jump: 0.001         # largest jump at a segment boundary (m, m/s, m/s^2, rad, rad/s)
check_dt: 0.01                   # s, dense check period
max_duration_s: 300.0            # s, longer trajectories are refused
max_segments: 200
max_degree: 15
