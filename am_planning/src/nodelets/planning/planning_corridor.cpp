// Corridor message and markers, through am_mapping's ROS conversions (libam_mapping_ros);
// the markers keep the planning nodelet's own namespaces and configured colour.
#include "am_planning/nodelets/planning/planning_corridor.h"

#include "am_mapping/ros/conversions.h"

namespace am_planning::ros_adapter {

using am_mapping::ros_util::pointToMsg;

am_msgs::Corridor corridorToMsg(const am_mapping::CorridorResult& corridor, const std::string& frame_id,
                                const ros::Time& stamp) {
  return am_mapping::ros_util::corridorToMsg(corridor.polyhedra, corridor.path, frame_id, stamp);
}

visualization_msgs::MarkerArray corridorMarkers(const am_mapping::CorridorResult& corridor,
                                                const VisualizationConfig& viz, const std::string& frame_id,
                                                const ros::Time& stamp) {
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker clear;
  clear.header.frame_id = frame_id;
  clear.header.stamp = stamp;
  clear.action = visualization_msgs::Marker::DELETEALL;
  out.markers.push_back(clear);
  std_msgs::ColorRGBA c;
  c.r = viz.corridor_color[0];
  c.g = viz.corridor_color[1];
  c.b = viz.corridor_color[2];
  c.a = viz.corridor_color[3];
  for (size_t i = 0; i < corridor.polyhedra.size(); ++i) {
    visualization_msgs::Marker faces;
    faces.header = clear.header;
    faces.ns = "corridor_faces";
    faces.id = static_cast<int>(i);
    faces.type = visualization_msgs::Marker::TRIANGLE_LIST;
    faces.pose.orientation.w = 1.0;
    faces.scale.x = faces.scale.y = faces.scale.z = 1.0;
    faces.color = c;
    faces.color.a = static_cast<float>(viz.corridor_face_alpha);
    visualization_msgs::Marker edges = faces;
    edges.ns = "corridor_edges";
    edges.type = visualization_msgs::Marker::LINE_LIST;
    edges.scale.x = 0.5 * viz.line_width;
    edges.color = c;
    am_mapping::ros_util::appendPolyhedronMesh(corridor.polyhedra[i], faces.points, edges.points);
    if (faces.points.empty()) continue;  // unbounded or degenerate: nothing to draw
    if (viz.corridor_face_alpha > 0.0) out.markers.push_back(faces);
    out.markers.push_back(edges);
  }
  visualization_msgs::Marker path;
  path.header = clear.header;
  path.ns = "corridor_path";
  path.type = visualization_msgs::Marker::LINE_STRIP;
  path.pose.orientation.w = 1.0;
  path.scale.x = 0.3 * viz.line_width;
  path.color = c;
  for (const Eigen::Vector3d& q : corridor.path) path.points.push_back(pointToMsg(q));
  if (path.points.size() >= 2) out.markers.push_back(path);
  return out;
}

}  // namespace am_planning::ros_adapter
