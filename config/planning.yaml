# Planning nodelet (am_planning/PlanningNodelet). Units: metres, radians, seconds.
# The robot model (robot/...) comes from config/robot.yaml, loaded by the launch files into
# the nodelet's robot/ namespace. Required keys have no default: a missing or mistyped one
# stops the nodelet with a message naming it.
frame_id: map                      # required; world frame (ENU) of goals, trajectories, markers
shared_map_name: am_map            # in-process map published by the mapping nodelet of the same manager

# State. The odometry twist is in the body frame (mavros): it is rotated into the world frame.
odom_topic: /mavros/local_position/odom
joint_state_topic: /dynamixel_workbench/joint_states
bridge_plan_topic: /bridge/active_plan   # std_msgs/UInt32: the plan the bridge flies; a replan starts from a
                                   # reference only while the bridge reports that plan ("" = not checked)
bridge_envelope_topic: /bridge/envelope   # am_msgs/Envelope: plans keep to the tighter of limits/ and the
                                         # bridge's live envelope (dynamic_reconfigure); empty: limits/ only
joint_names: [joint1, joint2]      # the two arm joints as the servos name them (bridge.yaml, simulator.yaml)
state_timeout: 0.5                 # s; older odometry / joint states -> PlanResult NO_STATE

# Replanning while flying: the new trajectory starts at (solve start + replan_lead_time), from
# the active trajectory's reference state at that time, so the command stays continuous.
replan_lead_time: 0.4              # s
late_tolerance: 0.1                # s; a replan in flight that ends later than its start + this is rejected (TIME_LIMIT)
reference_tolerance: 1.0           # m; farther from the reference than this -> plan from the measured state at rest
max_queued_goals: 8

# With a sensor (issue 18; the launch files set online/enabled with sensing:=camera|lidar): every
# plan is optimistic (unknown space free) and only its committed part flies: the plan up to a
# commit time plus a stop to rest within the limits, the whole swept hull in observed free space.
# Each committed trajectory is also published on ~committed with the map revision it was checked on.
online:
  enabled: false
  replan_period: 0.2               # s, replans while a goal flies (>= 5 Hz), and at once when a map change meets the plan
  lead_time: 0.3                   # s, a replan starts from the committed reference this far ahead (or 1.5 x the
                                   # recent solve times, if larger)
  stall_timeout: 10.0              # s at rest without committed progress -> PlanResult NO_PROGRESS
  approach_timeout: 40.0           # s with no committed stop 5 cm nearer the goal (it wanders) -> NO_PROGRESS too
  progress: 0.05                   # m, a commit whose stop point moves by more than this counts as progress
  goal_occupied_confirmations: 2   # consecutive replans that find the goal occupied -> PlanResult GOAL_OCCUPIED
  near_unknown_radius: 1.0         # m; the optimistic plan takes unknown space within this of its start as occupied (so
                                   # what gets committed keeps to observed space), free beyond; retried all free on failure
  near_keep_goal: 1.0              # m; ... except within this of the goal (0 radius: unknown free everywhere)
                                   # On a view of the map that shares its tree (the copy it once took cost replan p95
                                   # 138 ms); am_bench_online --worlds 40 --families 0: camera 11 -> 16 of 37 reached,
                                   # lidar 26 -> 28; lidar, 20 worlds, idle: replan p95 32 ms (35.6 ms at 0)
  max_solve_time: 0.06             # s, wall-clock cap of all the planner calls of a replan in flight together (a late
                                   # one is skipped: the robot flies its committed trajectory meanwhile)
  rest_max_solve_time: 1.0         # s, the cap when a replan starts at rest (nothing is lost waiting; a way out of a
                                   # dead end needs a full solve, often over 0.1 s: with that cap the robot stalled)
  heading_weight: 0.0              # draws the optimistic plan's yaw to its direction of travel (the camera sees where it
                                   # goes): weight of sum over waypoints of (1 - cos(yaw - bearing)); 0: off. Off: at
                                   # yaw_rate_max 0.1 rad/s the yaw barely moves within a commit (5: the same 3 of 19
                                   # camera worlds, replan p95 100 ms); for a robot that turns faster
  look_turns: 3                    # at rest, the plan blocked by an unknown cell the sensor does not see: turn in place
                                   # (yaw only, hull known free) to face it; at most this many turns between moves (0: off)
  keep_route: 0.3                  # m; the previous route, still valid, is kept unless a new plan's committed stop is this
                                   # much nearer the goal (or the old one no longer moves the robot); < 0: off.
                                   # am_bench_online --families 0 --worlds 40, seeds 1 and 41 (with max_solve_time 0.06):
                                   # reached camera 49 -> 50, lidar 63 -> 63 of 75; replan p95 camera 43 / 50 -> 38 / 42 ms,
                                   # lidar 39 / 61 -> 46 / 54 ms; --scenario s1.yaml: the camera's plan no longer flips
                                   # from side to side over the wall every replan (it reached the goal once in three runs)
  plan_margin: 0.11                # m; a plan whose first contact is an occupied cell (the commitment keeps commit_margin
                                   # from it, the planner only its safety_margin) is planned again with this margin
                                   # to the corridor faces, taken when it commits further; 0: off
  look_min_turn: 0.2               # rad, smaller turns are not made
  # online/sensor/: the sensor's mount and view, sensor.yaml's `sensing` model (the launch files load it, also
  # for a real sensor). At rest, a plan that first meets unknown space at a cell out of view turns first to the
  # nearest yaw that shows it (a look) instead of moving there unseen (am_bench_online --worlds 40 --families 0:
  # camera 5 -> 11 of 37 reached, lidar 19 -> 26)
  look_view_margin: 0.17           # rad; a cell less than this inside the view's edge counts as out of view
  plan_keeps_commit_margin: true   # plan first on the map with occupied cells grown by commit_margin (not near the goal)
                                   # A map (grown, or unknown near the start occupied) whose plan failed is skipped
                                   # for 0.4 s, doubling to 3.2 s (the same gap fails at the cap again and again):
                                   # am_bench_online --worlds 40 --families 0: replan p95 camera 81 -> 43 ms,
                                   # lidar 88 -> 39 ms (with the sweeps' strides, commit_dt); 25 / 32 of 37 reached
  look_back_max: 1.2               # m; at rest, a cell that no turn shows (below the camera's view: the arm hangs
                                   # 0.59 m below the body) is looked at from a pose up to this far (a straight move,
                                   # its hull known free; once per cell; counts as a look_turns turn); 0: off
  arrive_tolerance: 0.02           # m; a commit whose stop leaves the end-effector this near the goal (and within
  arrive_direction_tolerance: 0.035  # rad of a fixed direction, or inside a range) ends the replans: it reaches the goal
                                   # within the action's tolerances though the plan's last cm lie beyond observed space
  commit_dt: 0.02                  # s, swept-hull samples of the commitment check (up to 4 x apart where no hull
                                   # vertex moves more than commit_margin / 2 between two: turns, slow starts)
  commit_margin: 0.10              # m, every not-known-free voxel grown by this: one voxel, because a cell observed
                                   # free can still hold a surface in the part no ray crossed (>= v_max commit_dt / 2)
  commit_escape: 2.0               # s; a start nearer than commit_margin to a cell not known free (taken off or stopped
                                   # beside an obstacle) may take this long to get the margin back, never a quarter of
                                   # the margin nearer than it starts (it must keep half of it); 0: such a start never moves
  commit_step: 0.1                 # s, commit times tried back from the first contact with unknown space
  sensor_status_topic: /mapping/sensor_status   # am_msgs/SensorStatus; TIMEOUT ends the goal (SENSOR_TIMEOUT)

# Action server ~execute_ee_goal (am_msgs/ExecuteEeGoal). All required. After the arrival time
# it waits until the robot has settled, then measures the end-effector (odometry + joint states
# through the forward kinematics): SUCCEEDED within the tolerances, else ABORTED with the numbers.
action:
  feedback_rate: 10.0              # Hz, feedback and preempt/cancel checks
  settle_window: 0.5               # s; settled = the end-effector moved less than settle_motion over this long
  settle_motion: 0.005             # m
  settle_timeout: 5.0              # s after the arrival time; then measured as it is
  position_tolerance: 0.05         # m, measured final end-effector position error
  direction_tolerance_deg: 5.0     # deg, measured final approach direction error
  # Cancel = a stop plan from the reference state to the end-effector position at the braking
  # point, stop_distance_factor x |v|^2/(2 a_max) ahead (>= 1; 1.5 stops a smooth deceleration
  # without overshoot), planned with these weights but this weight on T (so it brakes near a_max).
  stop_distance_factor: 1.5
  stop_time_weight: 1000.0
  stop_attempts: 3                 # stop plans tried, attempt i (from 0) at (i + 1) x stop_distance_factor

# ~ee_goal (geometry_msgs/PoseStamped): "fixed" = approach direction is the pose's x axis,
# "none" = position only. ~ee_goal_full (am_msgs/EeGoal) and ~plan_to_ee_pose carry their own mode.
ee_goal_direction: fixed

# Planner (am_planning::PlannerConfig). Paper limits and weights (REFERENCE.md section 3).
envelope: polyhedron               # required; polyhedron | sphere (default for ~ee_goal)
limits:                            # required
  v_max: [1.5, 1.5, 1.5]           # m/s per axis
  a_max: [1.0, 1.0, 1.0]           # m/s^2 per axis
  yaw_rate_max: 0.1                # rad/s
  joint_rate_max: [0.2, 0.2]       # rad/s per joint
weights:                           # required; cost (20a): l1 jerk^2, l2 yaw_rate^2, l3 joint_rate^2, l4 T
  jerk: 10.0
  yaw_rate: 10.0
  joint_rate: 10.0
  time: 1.0
sphere_radius: 0.60                # m, baseline envelope
safety_margin: 0.0                 # m, extra clearance of the hull to every corridor face
position_degree: 5
yaw_degree: 3
joint_degree: 3
max_iterations: 500                # SLSQP evaluations per solve
max_solve_time_s: 2.0              # s, wall-clock cap of one planning call
max_extra_segments: 3              # retries with more segments when infeasible
window_segments: 4                 # corridors longer than this are solved in windows of this many segments (0: one NLP)
window_commit: 2                   # segments each window keeps (1 .. window_segments - 1); the rest is look-ahead
corridor:
  method: jps                      # jps | rrt_connect | informed_rrt_star
  inflation_radius: 0.40           # m
  local_box_half_size: 2.0         # m
  shrink_distance: 0.0             # m
  ompl_time_limit_s: 0.5           # s
  jps_time_limit_s: 1.0            # s, JPS gives up (TIMEOUT) after this long
  jps_coarse_factor: 4             # 1 .. 16; grids of > 1e6 cells: JPS guided by a grid this many times coarser (1: exact search)
  jps_jump_tables: false           # as in mapping.yaml

# RViz markers (~markers, ~corridor_markers, ~robot_markers). Colours are [r, g, b, a] in [0, 1];
# the corridor and trajectory colours are distinctive on purpose: the off-screen RViz test
# looks for them in the screenshot (test/rviz_demo_test.py reads them from here). They are
# pastel (no channel near 0), so neither the fully saturated height colours of the map voxels
# nor the grey grid can be mistaken for them.
visualization:
  path_samples: 300
  hull_instants: 7                 # robot polyhedron drawn at this many instants, 0 .. T
  robot_rate: 10.0                 # Hz, live robot from odometry + joint states
  line_width: 0.04                 # m
  trajectory_color: [1.0, 0.7, 0.4, 1.0]   # multirotor path: light orange (255, 179, 102)
  ee_path_color: [1.0, 0.0, 1.0, 1.0]      # end-effector path and goal: magenta
  hull_color: [0.3, 0.45, 1.0, 0.25]       # robot polyhedron (edges opaque)
  corridor_color: [0.55, 1.0, 0.85, 1.0]   # corridor edges: pale aqua (140, 255, 217)
  corridor_face_alpha: 0.06                # corridor faces: corridor_color at this alpha
  arm_color: [0.95, 0.95, 0.95, 1.0]       # arm at start and at goal
  robot_color: [0.9, 0.15, 0.15, 1.0]      # live robot (red)
