# The s1 scene for the 5-DoF arm of config/arms/arm5.urdf (issue 22):
#   am_plan --scenario config/scenarios/arms/s1_arm5.yaml --urdf config/arms/arm5.urdf
# Scenario 1 (paper Table I): one wall; end-effector position goal only.
name: s1_arm5
robot: ../../robot.yaml  # body and masses; the arm from --urdf ../../arms/arm5.urdf
map:
  bounds: {min: [-2.5, -3.5, -0.5], max: [2.5, 3.5, 3.0]}
  resolution: 0.1
  boxes:
    - {min: [0.0, -1.2, -0.6], max: [0.6, 1.2, 1.2]}
start: {position: [-1.0, 0.0, 0.6], yaw: 0.0, joints: [0.0, 0.6, -0.9, 0.0, 0.0]}
goal:
  ee_position: [1.6, 0.0, 1.2]
limits: {v_max: [1.5, 1.5, 1.5], a_max: [1.0, 1.0, 1.0], yaw_rate_max: 0.1, joint_rate_max: [0.2, 0.2, 0.2, 0.2, 0.2]}
weights: [10, 10, 10, 1]
