# Aerial manipulator: F550 hexrotor + 2-DoF pitch-pitch arm (REFERENCE.md §2).
# The arm is the URDF's chain base_link -> end_effector (issue 22): geometry, joint axes and
# limits live in robot.urdf, the one model the planner, the bridge, the simulator, RViz and TF
# share. This file keeps what a URDF cannot hold. Units: metres, kilograms; body frame FLU.
urdf: robot.urdf           # relative to this file (the tools; the nodelets read robot_description)
base_link: base_link       # the multirotor body's link
tip_link: end_effector     # the end-effector link (its +x: the approach direction)
body_vertices:             # rotor-tip points of the multirotor hull (body frame)
  - [0.345, 0.0, 0.0]
  - [-0.345, 0.0, 0.0]
  - [0.0, 0.345, 0.0]
  - [0.0, -0.345, 0.0]
multirotor_mass: 2.58
arm_mass: 0.35
