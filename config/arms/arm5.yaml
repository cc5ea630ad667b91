# Per-joint settings of arm5.urdf (5 joints) for the stack (issue 22):
#   roslaunch am_bringup headless.launch urdf_file:=$(rospack find am_bringup)/config/arms/arm5.urdf \
#       arm_config:=$(rospack find am_bringup)/config/arms/arm5.yaml scenario_file:=.../scenarios/arms/s2a_arm5.yaml
# Loaded over planning.yaml, bridge.yaml and simulator.yaml: each takes the keys it knows.
joint_names: [yaw, joint1, joint2, wrist_roll, wrist_pitch]  # as the servos name them; here the URDF's joint names
limits:
  joint_rate_max: [0.2, 0.2, 0.2, 0.2, 0.2]  # rad/s per joint (planning and the bridge's envelope; capped by the URDF's velocity)
servos:
  max_rate: [3.0, 3.0, 3.0, 3.0, 3.0]  # rad/s per joint (the simulator's servos)
families:  # am_bench_families --arm arm5: the poses of the families' known motions
  carry_joints: [0.0, 0.6, -0.9, 0.0, 0.0]  # rad, the arm folded forward (the scenes' start joints)
  straight_arm: [0.0, 1.0, -1.0, 0.0, 0.0]  # th * this (th in [0.4, 0.8] rad): straight out along body +x (recesses)
