# With a sensor (planning online/enabled): a trajectory the robot is committed to, with the map
# it was checked against, published on planning/committed each time one is sent to the bridge.
# Its whole swept hull (trajectory, stopping tail included) lay in space observed free in the
# map of revision map_revision; the optimistic rest of the plan may cross unknown space and is
# never flown.
std_msgs/Header header            # stamp = trajectory.header.stamp (when its tau = 0 is flown)
uint32 goal_id                    # the goal it serves (PlanResult.goal_id)
uint64 map_revision               # OccupancyMap revision planned and checked on (mapping ~map_snapshot.revision)
float64 commit_time               # s of trajectory time where the plan's committed part ends and the stop begins
float64 tail_duration             # s, the stopping tail (0 when reaches_goal)
bool reaches_goal                 # the committed trajectory is the whole plan to the goal
float64 first_unknown_time        # s of plan time where the plan's hull first meets unknown or occupied space (-1: never)
float64 solve_time                # s, plan + commitment
CoupledTrajectory trajectory      # what the bridge flies (the same plan_id as on planning/trajectory); ends at rest
CoupledTrajectory optimistic      # the plan from commit_time to the goal (empty durations when reaches_goal)
