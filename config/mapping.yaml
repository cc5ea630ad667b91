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
# Point clouds (~cloud_in, transformed into frame_id with tf2)
max_range: 5.0                    # m; longer beams only clear free space up to this range
downsample_voxel: 0.0             # m, voxel-grid filter before insertion; 0 = resolution
max_cloud_points: 200000          # larger clouds are dropped with a warning (a 20,000-point cloud inserts in
                                  # ~0.1 s holding the map's write lock; planning waits for it). Clouds are
                                  # checked before reading (float32 x/y/z inside point_step, data long
                                  # enough); non-finite points are skipped with a warning
insert_period: 0.2                # s, insertion timer (callbacks only queue clouds)
markers_period: 1.0               # s, ~occupied_cells is refreshed at most this often (when changed)
tf_timeout: 0.2                   # s, wait for a cloud's transform
# Corridor (~compute_corridor)
search_method: jps                # jps | rrt_connect | informed_rrt_star
inflation_radius: 0.4             # m, path clearance from obstacles (robot radius + margin)
local_box_half_size: 2.0          # m, each polyhedron is clipped to this box around its segment
shrink_distance: 0.0              # m, faces pulled inwards after the decomposition
ompl_time_limit: 0.5              # s, for the OMPL planners
jps_time_limit: 1.0               # s, JPS gives up (TIMEOUT) after this long
jps_coarse_factor: 4              # 1 .. 16; grids of > 1e6 cells: JPS guided by a grid this many times coarser (1: exact search)
