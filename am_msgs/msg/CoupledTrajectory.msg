# A coupled multirotor + arm trajectory in the flat outputs [x, y, z, yaw, theta1 .. thetaN]
# (N the arm's joints, chain order, each as its URDF defines the joint position).
# Piecewise polynomial: segment i lasts durations[i] seconds; inside it, with local time
# tau in [0, durations[i]] (s), each signal is sum_k c_k tau^k (monomial basis).
# Coefficients are stored segment-major, then dimension, then power:
#   position_coeffs[(i * 3 + d) * (position_degree + 1) + k]   d = x, y, z     (m / s^k)
#   yaw_coeffs[i * (yaw_degree + 1) + k]                                       (rad / s^k)
#   joint_coeffs[(i * N + j) * (joint_degree + 1) + k]          j = theta1 .. thetaN (rad / s^k)
# header.stamp is the wall/ROS time at which tau = 0 of segment 0 is to be flown.
std_msgs/Header header      # frame_id of positions (e.g. map)
uint32 plan_id              # increments per published plan
uint32 goal_id              # the goal (PlanResult.goal_id) this trajectory flies to; replans of a goal keep
                            # its id; 0: none (a stop, an event of the map guard without a goal)
float64[] durations         # s, each > 0
uint8 position_degree       # e.g. 5
uint8 yaw_degree            # e.g. 3
uint8 joint_degree          # e.g. 3
float64[] position_coeffs
float64[] yaw_coeffs
float64[] joint_coeffs
string[] joint_names        # names of the N arm joints, as the servos know them (empty: N from joint_coeffs)
