# Aerial manipulator: F550 hexrotor + 2-DoF pitch-pitch arm (REFERENCE.md §2).
# Units: metres, radians, kilograms. Body frame FLU; arm angles from body +x towards body -z.
shoulder_offset: 0.09      # d0: shoulder below the CoM along body -z
link1_length: 0.23         # d1
link2_length: 0.27         # d2
body_vertices:             # rotor-tip points of the multirotor hull (body frame)
  - [0.345, 0.0, 0.0]
  - [-0.345, 0.0, 0.0]
  - [0.0, 0.345, 0.0]
  - [0.0, -0.345, 0.0]
joint_min: [0.40, -1.0]
joint_max: [3.14, 1.57]
multirotor_mass: 2.58
arm_mass: 0.35
