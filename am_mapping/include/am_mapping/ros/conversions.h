// ROS <-> am_mapping core conversions, shared by the mapping and planning nodelets.
// ROS side only: a plain (non-plugin) library, libam_mapping_ros, that both nodelet
// libraries link (a plugin library linked into another makes class_loader attribute its
// nodelet factories to the wrong library). The core never includes this.
#pragma once

#include <am_msgs/Corridor.h>
#include <am_msgs/Polyhedron.h>
#include <geometry_msgs/Point.h>
#include <nav_msgs/Path.h>
#include <ros/time.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <string>
#include <vector>

#include "am_mapping/corridor_builder.h"
#include "am_mapping/occupancy_map.h"
#include "am_mapping/polyhedron.h"

namespace am_mapping::ros_util {

geometry_msgs::Point pointToMsg(const Eigen::Vector3d& v);
Eigen::Vector3d pointFromMsg(const geometry_msgs::Point& p);

/// One convex face, its vertices in order around it: appends its fan triangulation
/// (TRIANGLE_LIST points) to `triangles` and its edges (LINE_LIST point pairs) to `edges`.
void appendFaceLoop(const std::vector<Eigen::Vector3d>& loop, std::vector<geometry_msgs::Point>& triangles,
                    std::vector<geometry_msgs::Point>& edges);
/// appendFaceLoop for every face of `poly` (Polyhedron::faceLoops).
void appendPolyhedronMesh(const Polyhedron& poly, std::vector<geometry_msgs::Point>& triangles,
                          std::vector<geometry_msgs::Point>& edges);

/// Face i: normals[i] = A.row(i), points[i] = the seed projected onto that face's plane.
am_msgs::Polyhedron polyhedronToMsg(const Polyhedron& poly);
/// Inverse of polyhedronToMsg (normals are re-normalised).
Polyhedron polyhedronFromMsg(const am_msgs::Polyhedron& msg);

/// The corridor and the path it was grown along, in `frame_id`.
am_msgs::Corridor corridorToMsg(const Corridor& corridor, const std::vector<Eigen::Vector3d>& path,
                                const std::string& frame_id, const ros::Time& stamp);
Corridor corridorFromMsg(const am_msgs::Corridor& msg);
std::vector<Eigen::Vector3d> pathFromMsg(const am_msgs::Corridor& msg);

/// RViz markers of the polyhedra: a DELETEALL first (so old polyhedra vanish), then per
/// polyhedron one TRIANGLE_LIST of its faces (translucent, id 2i) and one LINE_LIST of
/// its edges (id 2i+1), in namespace `ns`.
visualization_msgs::MarkerArray corridorToMarkers(const Corridor& corridor, const std::string& frame_id,
                                                  const ros::Time& stamp, const std::string& ns = "corridor");

nav_msgs::Path pathToMsg(const std::vector<Eigen::Vector3d>& path, const std::string& frame_id,
                         const ros::Time& stamp);

/// octomap_server's occupied_cells_vis_array convention: one CUBE_LIST per tree depth
/// (id = depth, ns "map", cube edge = node size at that depth, coloured by height),
/// DELETE for depths without occupied leaves; only leaves inside the map bounds.
visualization_msgs::MarkerArray occupiedCellsToMarkers(const OccupancyMap& map, const std::string& frame_id,
                                                       const ros::Time& stamp);

/// The exact boxes of a map (OccupancyMap::boxes(): the scenario's, ~add_boxes'): a DELETEALL,
/// then one CUBE per box (ns "boxes", id = index, centre, yaw about z, edge lengths), grey.
/// Recorded flights are audited against these (flight_report).
visualization_msgs::MarkerArray boxesToMarkers(const std::vector<BoxObstacle>& boxes, const std::string& frame_id,
                                               const ros::Time& stamp);

/// Points of a PointCloud2 read safely: the layout is checked before any byte is read
/// (float32 x, y, z fields inside point_step, row_step >= width * point_step, data long
/// enough, at most max_points points; otherwise false with the reason and nothing read).
/// Non-finite points are skipped and counted in *skipped. Points are transformed by T.
bool cloudPoints(const sensor_msgs::PointCloud2& cloud, const Eigen::Isometry3d& T, std::size_t max_points,
                 std::vector<Eigen::Vector3d>* points, std::size_t* skipped, std::string* why);

}  // namespace am_mapping::ros_util
