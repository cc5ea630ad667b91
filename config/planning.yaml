# Planning nodelet (am_planning/PlanningNodelet). Units: metres, radians, seconds.
frame_id: map
robot:
  shoulder_offset: 0.09   # d0 (m)
  link1_length: 0.23      # d1 (m)
  link2_length: 0.27      # d2 (m)
