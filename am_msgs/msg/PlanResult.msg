# The outcome of one goal: exactly one per goal received.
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
uint8 STOPPED = 11               # goal_id 0: the map changed, the active trajectory collides and no replan could
                                 # take over: a braking trajectory to rest was sent instead
std_msgs/Header header
uint32 goal_id                   # id of the goal this answers; 0: an event of the active trajectory (map change:
                                 # replanned (SUCCESS) or STOPPED), not an answer to a goal
uint8 status
string reason                    # human-readable explanation
am_msgs/PlanStats stats
geometry_msgs/Point ee_final_position     # x_e(T) (m), world
geometry_msgs/Vector3 ee_final_direction  # a_e(T), unit, world
