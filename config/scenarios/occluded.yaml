# A wall behind a corner (issue 18, section 6): the goal lies behind a wall the robot must fly
# around; a pillar stands behind the wall's end, hidden from the start (every line of sight from
# the start to it crosses the wall), right across the shortest way on. A planner that commits to
# unseen space flies into it; one that commits only to observed free space sees it late and
# replans or stops.
name: occluded
robot: ../robot.yaml
map:
  bounds: {min: [-1.0, -3.0, 0.0], max: [7.0, 3.0, 2.6]}
  resolution: 0.1
  boxes:
    - {min: [2.0, -0.9, -0.2], max: [2.2, 3.5, 2.8]}   # the wall; its end is the corner
    - {min: [3.0, -0.3, -0.2], max: [3.5, 0.3, 2.8]}   # the pillar behind the corner
start: {position: [0.0, -1.5, 1.3], yaw: 0.0, joints: [0.6, -0.9]}
goal:
  ee_position: [5.5, 1.5, 1.2]
