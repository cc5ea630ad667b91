# Per-joint settings of planar3.urdf (3 joints) for the stack (issue 22):
#   roslaunch am_bringup headless.launch urdf_file:=$(rospack find am_bringup)/config/arms/planar3.urdf \
#       arm_config:=$(rospack find am_bringup)/config/arms/planar3.yaml scenario_file:=.../scenarios/arms/s2a_planar3.yaml
# Loaded over planning.yaml, bridge.yaml and simulator.yaml: each takes the keys it knows.
joint_names: [joint1, joint2, joint3]  # as the servos name them; here the URDF's joint names
limits:
  joint_rate_max: [0.2, 0.2, 0.2]  # rad/s per joint (planning and the bridge's envelope; capped by the URDF's velocity)
servos:
  max_rate: [3.0, 3.0, 3.0]  # rad/s per joint (the simulator's servos)
families:  # am_bench_families --arm planar3: the poses of the families' known motions
  carry_joints: [0.6, -0.9, 0.0]  # rad, the arm folded forward (the scenes' start joints)
  straight_arm: [1.0, -1.0, 0.0]  # th * this (th in [0.4, 0.8] rad): straight out along body +x (recesses)
