# The mapping nodelet's point-cloud input (~sensor_status, 2 Hz, only with expect_clouds): may
# a map built in flight be trusted to be current? Times are ROS time (simulated with use_sim_time).
uint8 OK = 0         # a cloud was inserted within the last sensor_timeout s
uint8 WAITING = 1    # no cloud received yet (or the first ones still queued)
uint8 TIMEOUT = 2    # no cloud inserted for sensor_timeout s and none arriving (the sensor is silent)
uint8 DROPPING = 3   # clouds arrive, but every one of the last sensor_timeout s was refused (reason: the last one's)
std_msgs/Header header    # stamp: when this status was taken; frame_id: the map frame
uint8 status
string reason             # human-readable; empty when OK
float64 last_cloud_age    # s, header.stamp - stamp of the newest inserted cloud; -1: none inserted yet
uint32 clouds_inserted    # since the nodelet started
uint32 clouds_dropped     # refused clouds since the nodelet started (each with a warning naming the reason)
uint64 map_revision       # OccupancyMap::revision() of the map when this status was taken
