# Simulator nodelet (am_planning/SimulatorNodelet): stands in for PX4 + mavros + Dynamixel.
# Also needs robot/ (config/robot.yaml, loaded with ns="robot"): masses, arm geometry, joint limits.
# Units: metres, radians, seconds, Hz. World frame ENU, body frame FLU.
frame_id: map
frames: {base: base_link}  # TF frame_id -> base; the arm's frames: robot_state_publisher (launch/robot_description.launch)
topics:   # the real mavros / dynamixel_workbench names, so hardware replaces it in the launch file only
  setpoint_raw: /mavros/setpoint_raw/local               # in: mavros_msgs/PositionTarget (FRAME_LOCAL_NED, ENU values)
  setpoint_position: /mavros/setpoint_position/local     # in: geometry_msgs/PoseStamped
  joint_trajectory: /dynamixel_workbench/joint_trajectory  # in: trajectory_msgs/JointTrajectory
  odometry: /mavros/local_position/odom                  # out: nav_msgs/Odometry, pose in map, twist in base_link
  pose: /mavros/local_position/pose                      # out: geometry_msgs/PoseStamped
  state: /mavros/state                                   # out: mavros_msgs/State (OFFBOARD while setpoints > 2 Hz)
  joint_states: /dynamixel_workbench/joint_states        # out: sensor_msgs/JointState
joint_names: [joint1, joint2]
physics_rate_hz: 100.0     # integration timer (fixed steps of dynamics/integration_step_s inside)
output_rate_hz: 50.0       # odometry, pose, joint states, TF
state_rate_hz: 5.0         # /mavros/state (and on every OFFBOARD change)
clock:
  time_scale: 0.0          # 0: physics on ROS time as it comes (wall clock, or a /clock from elsewhere).
                           # > 0 (needs /use_sim_time true; headless.launch time_scale:=K sets both): the
                           # simulator drives /clock, 1 / physics_rate_hz simulated s per physics tick, ticking
                           # up to K x faster than real time; every rate above stays in simulated time, and the
                           # bridge's stream follows /clock. A machine too slow for K slows simulated time down.
  max_setpoint_lead_s: 0.1 # with time_scale > 0: once setpoints arrive, the clock runs at most this far past the
                           # latest (lockstep with the bridge: a stalled stream pauses time, not the failsafe);
                           # must exceed the bridge's stream period (0.02 s)
initial:                   # scenario S1 start, hovering
  position: [-1.0, 0.0, 0.6]
  yaw: 0.0
  joints: [0.6, -0.9]
dynamics:
  integration_step_s: 0.005
  command_latency_s: 0.08        # setpoint transport + PX4 processing delay
  drag: 0.15                     # 1/s, linear drag, unknown to the controller
  attitude_time_constant_s: 0.15 # thrust-axis lag
  thrust_time_constant_s: 0.08
  max_tilt: 0.6                  # rad
  max_thrust_to_weight: 2.0
controller:                      # PX4-like cascade: position P -> velocity PI (+ vel/acc feed-forward)
  pos_gain: 1.0                  # 1/s
  vel_gain: 3.0                  # 1/s
  vel_integral_gain: 0.3         # 1/s^2
  max_velocity: 3.0              # m/s
  yaw_gain: 2.0                  # 1/s
  yaw_time_constant_s: 0.10
  max_yaw_rate: 1.5              # rad/s
offboard:
  min_rate_hz: 2.0               # setpoints must arrive strictly faster than this
  window_s: 1.0
servos:
  gain: 25.0                     # 1/s, position loop
  max_rate: [3.0, 3.0]           # rad/s per joint
  drop_while_moving: true        # as dynamixel_workbench (no MoveIt): trajectories arriving while one runs are dropped
