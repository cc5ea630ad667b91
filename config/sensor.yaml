# The simulated onboard sensor (am_planning/SensorNodelet, am_planning/sim/depth_sensor.h),
# run by the launch files with sensing:=camera or sensing:=lidar. It ray-casts the simulated
# world (world_scenario's boxes and/or world_file's .bt, set by the launch file) from the
# odometry pose with occlusion, and publishes ~cloud (PointCloud2 in <model>/frame).
# The mounts are also the URDF's fixed joints base_link -> <model>/frame
# (am_bringup/scripts/robot_urdf.py reads this file), so TF and the sensor agree.
# Units: metres, degrees (fields of view), Hz, seconds.
model: camera            # camera | lidar (the launch argument `sensing`)
odom_timeout_s: 0.5      # s; no frame is taken from odometry older than this
noise_seed: 1            # seed of the range noise (frames are deterministic for a seed)

# A forward depth camera, RealSense D435-class.
camera:
  frame: camera_link
  mount: {xyz: [0.12, 0.0, 0.02], rpy: [0.0, 0.0, 0.0]}   # m, rad: pose in base_link (x forward). Level: pitched
                         # 20 deg down, 1 of 19 random worlds succeeded against 3 of 19 level (am_bench_online)
  h_fov_deg: 87.0        # deg, horizontal field of view (rectilinear image)
  v_fov_deg: 58.0        # deg, vertical field of view
  h_rays: 160            # image columns
  v_rays: 120            # image rows
  min_range: 0.3         # m, nearer surfaces return nothing
  max_range: 5.0         # m, farther surfaces return nothing
  rate_hz: 15.0          # Hz
  range_noise_std: 0.0   # m, Gaussian noise on each range (0: none)
  no_return_range: 6.0   # m (> max_range, or 0 = off): a ray that meets nothing is returned this far along it, so the map clears it as free up to max_range

# A 360-degree lidar, Livox Mid-360-class, on top of the body, tilted forward by 0.5 rad (29 deg):
# its beams then reach 36 deg below the horizon ahead (the arm hangs up to 0.59 m below the CoM,
# level the lowest beam, -7 deg, sees that deep only 5 m away) and 81 deg up behind. Level: 8 of 19
# worlds reached, tilted 12 of 19 (am_bench_online --worlds 16 --families 1 --sensor lidar).
lidar:
  frame: lidar_link
  mount: {xyz: [0.0, 0.0, 0.08], rpy: [0.0, 0.5, 0.0]}
  h_fov_deg: 360.0       # deg, azimuth span
  v_min_deg: -7.0        # deg, lowest beam
  v_max_deg: 52.0        # deg, highest beam
  h_rays: 360            # rays per beam
  v_rays: 16             # beams
  min_range: 0.1
  max_range: 10.0
  rate_hz: 10.0
  range_noise_std: 0.0
  no_return_range: 11.0
