# The outcome of one goal: exactly one per goal received (any status but STOPPED), plus STOPPED
# events, at most one per stop.
uint8 SUCCESS = 0
uint8 INVALID_REQUEST = 1        # malformed goal or parameters
uint8 GOAL_OUT_OF_WORKSPACE = 2  # the arm cannot reach the end-effector pose from any free body pose
uint8 GOAL_IN_COLLISION = 3      # every body pose that reaches the goal collides
uint8 START_IN_COLLISION = 4
uint8 NO_CORRIDOR = 5            # path search / decomposition found no corridor
uint8 SOLVER_FAILURE = 6         # NLopt failed or returned an infeasible point
uint8 ITERATION_LIMIT = 7
uint8 TIME_LIMIT = 8
uint8 NO_MAP = 9
uint8 NO_STATE = 10              # no (fresh) odometry or joint state yet
uint8 STOPPED = 11               # an event, not an outcome: the map changed, the active trajectory collides and no
                                 # replan could take over (a braking trajectory to rest was sent instead), or, with a
                                 # sensor, the robot rests at the end of its committed trajectory waiting for the map
                                 # to show a way on; reported once per stop
uint8 NO_PROGRESS = 12           # sensing: stopped for online/stall_timeout s with no committed progress to the goal
uint8 GOAL_OCCUPIED = 13         # sensing: the goal is occupied (no collision-free hover pose reaches it) in the map
                                 # seen so far
uint8 SENSOR_TIMEOUT = 14        # sensing: no cloud for the mapping's sensor_timeout: the committed part was
                                 # finished and the robot stopped at its end
uint8 SUPERSEDED = 15            # a newer goal (or a cancel) replaced this one before it ended
std_msgs/Header header
uint32 goal_id                   # id of the goal this answers or whose flight the event belongs to; 0: an event of
                                 # a trajectory without a goal
uint8 status
string reason                    # human-readable explanation
am_msgs/PlanStats stats
geometry_msgs/Point ee_final_position     # x_e(T) (m), world
geometry_msgs/Vector3 ee_final_direction  # a_e(T), unit, world
