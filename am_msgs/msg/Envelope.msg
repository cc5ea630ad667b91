# The bridge's live safety envelope (~envelope, latched; republished on every accepted change
# through dynamic_reconfigure). It can be tightened while the stack runs, never loosened beyond
# the limits loaded at start (loaded_*). The planning nodelet plans within the tighter of its own
# limits and this envelope, so a tightened envelope does not turn fresh plans into refusals.
std_msgs/Header header      # stamp: when the envelope took effect (ROS time)
float64[3] v_max            # m/s per world axis (x, y, z), live
float64[3] a_max            # m/s^2 per world axis, live
float64 yaw_rate_max        # rad/s, live
float64[] joint_rate_max    # rad/s per joint, in the order of the bridge's joint names (YAML only)
float64[3] loaded_v_max     # m/s, the limits loaded at start: the loosest the live envelope may be
float64[3] loaded_a_max     # m/s^2
float64 loaded_yaw_rate_max # rad/s
