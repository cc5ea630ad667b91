# The answer to a live parameter change (dynamic_reconfigure) of the planning or bridge nodelet
# (~tuning_status, latched): accepted, or refused with the reason (the previous values stay).
# A change applies to the next plan (planning) or the next trajectory offered (bridge), never to
# a trajectory being flown.
std_msgs/Header header   # stamp: when the change was judged (ROS time)
bool accepted
string reason            # refused: which value and why; accepted: the values now in effect
