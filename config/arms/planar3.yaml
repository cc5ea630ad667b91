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
self_filter:  # the mapping nodelet's self-filter on this URDF's frames (as config/mapping.yaml's; a list replaces it whole)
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
    - {name: arm_mount, frame: arm_mount, shape: capsule, a: [0.0, 0.0, 0.0], b: [0.0, 0.0, 0.09], radius: 0.03, margin: 0.05}
    - {name: joint1_link, frame: joint1_link, shape: capsule, a: [0.0, 0.0, 0.0], b: [0.2, 0.0, 0.0], radius: 0.03, margin: 0.05}
    - {name: joint2_link, frame: joint2_link, shape: capsule, a: [0.0, 0.0, 0.0], b: [0.15, 0.0, 0.0], radius: 0.03, margin: 0.05}
    - {name: joint3_link, frame: joint3_link, shape: capsule, a: [0.0, 0.0, 0.0], b: [0.12, 0.0, 0.0], radius: 0.03, margin: 0.05}
    - {name: end_effector, frame: end_effector, shape: sphere, radius: 0.04, margin: 0.05}
