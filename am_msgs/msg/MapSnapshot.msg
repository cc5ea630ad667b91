# The mapping nodelet's map at one revision (~map_snapshot, with publish_snapshots: after every
# change), so that a test or a bag can audit what the planner saw. Rebuild it with
# am_mapping::ros_util::mapFromSnapshot (include/am_mapping/ros/map_snapshot.h), i.e.
# OccupancyMap::fromOctreeBytes: the same voxels free, occupied and never observed.
std_msgs/Header header            # stamp: ROS time when it was taken; frame_id: the map frame
uint64 revision                   # OccupancyMap::revision() of exactly this content (taken under the same lock)
float64 resolution                # m, voxel edge
geometry_msgs/Point bounds_min    # m, the map's bounds (frame_id)
geometry_msgs/Point bounds_max    # m
uint8[] octree                    # OctoMap binary (OcTree::writeBinaryConst: header + data): each voxel free or
                                  # occupied at its maximum-likelihood state; space without a node was never
                                  # observed. A scenario map's exact boxes are not carried, only their voxels.
