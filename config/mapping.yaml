# Mapping nodelet (am_mapping/MappingNodelet). Units: metres, seconds.
# Map source, in this order: `scenario` (its map: section; `map_file`, if also set, is
# merged in), else `map_file` (its bounding box becomes the bounds), else an empty map
# of `bounds_min`..`bounds_max` at `resolution` filled from ~cloud_in.
frame_id: map                     # frame of the map and every output (required)
bounds_min: [-2.5, -3.5, -0.5]    # m, empty-map bounds
bounds_max: [2.5, 3.5, 3.0]       # m
resolution: 0.1                   # m, empty-map voxel edge
map_file: ""                      # absolute path of a .bt to load at start
scenario: ""                      # absolute path of a scenario .yaml (boxes)
# Space map_file never observed (no node in the .bt): free = the planner may fly through it
# (routes stay open where the sensor never looked, at the risk of an unseen obstacle);
# occupied = only observed free space is used (safe; refuses routes through unobserved gaps).
unknown_space: free               # free | occupied
shared_map_name: am_map           # in-process SharedMap the planning nodelet reads
# Point clouds (~cloud_in, transformed into frame_id with tf2). Each cloud is checked before
# anything of it reaches the map; a refused one is dropped with a warning naming the reason
# (throttled per reason: once, then at most every 5 s) and counted in ~sensor_status.
max_range: 5.0                    # m; longer beams only clear free space up to this range
downsample_voxel: 0.0             # m, voxel-grid filter before insertion; 0 = resolution
max_cloud_points: 1000000         # points; larger clouds are refused from width x height before a point is read
                                  # (bounded time). A 640 x 480 organised depth frame (307,200, NaNs included) is
                                  # taken and downsampled to the map resolution. Clouds are checked before reading
                                  # (float32 x/y/z inside point_step, data long enough); non-finite points are skipped
                                  # with a warning, a cloud of only non-finite points is refused
max_cloud_age: 1.0                # s; clouds stamped longer ago than this (ROS time) are refused
max_cloud_future: 0.2             # s; clouds stamped further ahead than this are refused
insert_period: 0.2                # s, insertion timer (callbacks only queue clouds, at most 4)
markers_period: 1.0               # s, ~occupied_cells and ~frontier are refreshed at most this often (when changed)
frontier_color: [1.0, 1.0, 0.6, 0.8]  # r, g, b, a (0..1) of the ~frontier cubes (half a voxel edge): pale
                                  # yellow, unlike the saturated height colours of ~occupied_cells
tf_timeout: 0.2                   # s, wait for a cloud's transform (and for each self-filter frame's)
# Flying into the unknown (the launch files set these with sensing:=camera|lidar).
# Free bubble: on the first odometry with a finite pose (odom_topic, nav_msgs/Odometry in
# frame_id), every never-observed voxel whose centre is within free_bubble_radius of the body
# position is marked observed free, once (occupied voxels stay occupied; a later hit still makes
# a voxel occupied), so that the first plan from rest can commit. 0 disables it. The start pose
# must really be clear by that much: a sensor that cannot see there (the lidar sees nothing below
# -7 deg) never corrects a bubble that holds an obstacle (am_bench_online caps it at the clearance).
odom_topic: /mavros/local_position/odom
free_bubble_radius: 0.0           # m; stack.launch sets 1.0 with sensing: the robot at rest with any arm pose
                                  # (end effector <= shoulder_offset + link1_length + link2_length = 0.59 m
                                  # from the CoM, rotor discs 0.345 + 0.12 m) + half a voxel diagonal (0.09 m at
                                  # 0.1 m, so every voxel the hull touches is free) + 0.3 m for the first corridor
                                  # polyhedron and the stopping tail of the first committed plan
expect_clouds: false              # true: a cloud_in is expected: ~sensor_status (am_msgs/SensorStatus) at 2 Hz
sensor_timeout: 2.0               # s; no cloud inserted for this long -> ~sensor_status TIMEOUT (none arriving) or
                                  # DROPPING (clouds arrive but are refused)
publish_snapshots: false          # true: latched ~map_snapshot (am_msgs/MapSnapshot) after every change of the map,
                                  # for audits (tests turn it on: the whole map is serialised each time)
# Robot self-filter: points on the body or the arm never enter the map. Each body is a shape in
# a TF frame of the URDF (am_bringup/scripts/robot_urdf.py from config/robot.yaml; the arm's
# frames move with the joint states through robot_state_publisher), grown by margin (m) all
# round; its frames are looked up in TF at the cloud's stamp, and a cloud whose body frame is
# missing there is dropped with the reason. An empty list disables the filter; a bad entry
# stops the nodelet. Shapes (m, in the body's frame):
#   sphere:  centre [x, y, z] (default 0), radius
#   box:     centre (default 0), rpy [roll, pitch, yaw] (rad, default 0), half_extents [x, y, z]
#   capsule: a, b (segment ends), radius
# The sizes cover config/robot.yaml's robot with room for the real parts: body plate 0.18 x
# 0.18 x 0.06 m; rotor arms to the rotor-tip vertices at 0.345 m; 9.5-inch propellers (0.12 m
# radius) around each vertex; the shoulder 0.09 m below the CoM (shoulder_offset); link 1
# 0.23 m and link 2 0.27 m (link1_length, link2_length) as 0.03 m-radius capsules (servo bodies
# included); a 0.04 m tool at the end effector. margin 0.05 m: depth noise at close range, the
# arm's motion between a joint state and the cloud's stamp (0.2 rad/s x 0.05 s x 0.5 m = 5 mm)
# and a parts' tolerance.
self_filter:
  bodies:
    - {name: body, frame: base_link, shape: box, centre: [0.0, 0.0, 0.0], half_extents: [0.09, 0.09, 0.03], margin: 0.05}
    - {name: rotor_arm_0, frame: base_link, shape: capsule, a: [0.0, 0.0, 0.0], b: [0.345, 0.0, 0.0], radius: 0.015, margin: 0.05}
    - {name: rotor_arm_1, frame: base_link, shape: capsule, a: [0.0, 0.0, 0.0], b: [-0.345, 0.0, 0.0], radius: 0.015, margin: 0.05}
    - {name: rotor_arm_2, frame: base_link, shape: capsule, a: [0.0, 0.0, 0.0], b: [0.0, 0.345, 0.0], radius: 0.015, margin: 0.05}
    - {name: rotor_arm_3, frame: base_link, shape: capsule, a: [0.0, 0.0, 0.0], b: [0.0, -0.345, 0.0], radius: 0.015, margin: 0.05}
    - {name: prop_0, frame: rotor_0, shape: box, half_extents: [0.12, 0.12, 0.02], margin: 0.05}
    - {name: prop_1, frame: rotor_1, shape: box, half_extents: [0.12, 0.12, 0.02], margin: 0.05}
    - {name: prop_2, frame: rotor_2, shape: box, half_extents: [0.12, 0.12, 0.02], margin: 0.05}
    - {name: prop_3, frame: rotor_3, shape: box, half_extents: [0.12, 0.12, 0.02], margin: 0.05}
    - {name: shoulder, frame: shoulder_mount, shape: capsule, a: [0.0, 0.0, 0.0], b: [0.0, 0.0, 0.09], radius: 0.03, margin: 0.05}
    - {name: upper_arm, frame: shoulder_link, shape: capsule, a: [0.0, 0.0, 0.0], b: [0.23, 0.0, 0.0], radius: 0.03, margin: 0.05}
    - {name: forearm, frame: elbow_link, shape: capsule, a: [0.0, 0.0, 0.0], b: [0.27, 0.0, 0.0], radius: 0.03, margin: 0.05}
    - {name: end_effector, frame: end_effector, shape: sphere, radius: 0.04, margin: 0.05}
# Corridor (~compute_corridor)
search_method: jps                # jps | rrt_connect | informed_rrt_star
inflation_radius: 0.4             # m, path clearance from obstacles (robot radius + margin)
local_box_half_size: 2.0          # m, each polyhedron is clipped to this box around its segment
shrink_distance: 0.0              # m, faces pulled inwards after the decomposition
ompl_time_limit: 0.5              # s, for the OMPL planners
jps_time_limit: 1.0               # s, JPS gives up (TIMEOUT) after this long
jps_coarse_factor: 4              # 1 .. 16; grids of > 1e6 cells: JPS guided by a grid this many times coarser (1: exact search)
jps_jump_tables: false            # straight-jump tables on grids of >= 2^18 cells: ~2x faster searches, 12 bytes a cell and
                                  # ~0.13 s per map revision (geb079); for a large prior map that does not change
