# A safe flight corridor: consecutive polyhedra overlap with a non-empty interior.
std_msgs/Header header          # frame of every polyhedron and path point (e.g. map)
am_msgs/Polyhedron[] polyhedra  # in order from start to goal
geometry_msgs/Point[] path      # the searched (pruned) multirotor path (m) it was grown along
