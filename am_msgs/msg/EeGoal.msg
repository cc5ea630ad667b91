# An end-effector goal: position, and an optional approach direction (fixed or a range).
uint8 DIRECTION_NONE = 0    # position only
uint8 DIRECTION_FIXED = 1   # a_e(T) = direction (paper eq. 20d)
uint8 DIRECTION_RANGE = 2   # direction_min <= a_e(T) <= direction_max per component (eq. 21)
uint8 ENVELOPE_POLYHEDRON = 0   # dynamic convex robot polyhedron
uint8 ENVELOPE_SPHERE = 1       # baseline: one big sphere at the CoM
std_msgs/Header header       # frame of position/direction (e.g. map)
geometry_msgs/Point position # m
uint8 direction_mode
geometry_msgs/Vector3 direction      # unit, for DIRECTION_FIXED
geometry_msgs/Vector3 direction_min  # for DIRECTION_RANGE
geometry_msgs/Vector3 direction_max  # for DIRECTION_RANGE
uint8 envelope
