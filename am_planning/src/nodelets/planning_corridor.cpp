// Corridor message and markers. The faces come from the am_mapping core (Polyhedron::faceLoops);
// am_mapping's ROS conversions live in its nodelet (plugin) library, and linking one plugin
// library into another makes class_loader attribute the other's nodelet factories to the
// wrong library (then a nodelet fails to load, depending on load order), so they are not used.
#include "am_planning/ros/planning_corridor.h"

namespace am_planning::ros_adapter {
namespace {

geometry_msgs::Point point(const Eigen::Vector3d& p) {
  geometry_msgs::Point q;
  q.x = p.x();
  q.y = p.y();
  q.z = p.z();
  return q;
}

}  // namespace

am_msgs::Corridor corridorToMsg(const am_mapping::CorridorResult& corridor, const std::string& frame_id,
                                const ros::Time& stamp) {
  am_msgs::Corridor msg;
  msg.header.frame_id = frame_id;
  msg.header.stamp = stamp;
  for (const am_mapping::Polyhedron& poly : corridor.polyhedra) {
    am_msgs::Polyhedron p;
    for (int i = 0; i < poly.numFaces(); ++i) {
      const Eigen::Vector3d n = poly.A.row(i).transpose();
      geometry_msgs::Vector3 nv;
      nv.x = n.x();
      nv.y = n.y();
      nv.z = n.z();
      p.normals.push_back(nv);
      p.points.push_back(point(n * poly.b(i)));
    }
    p.seed = point(poly.seed);
    msg.polyhedra.push_back(p);
  }
  for (const Eigen::Vector3d& q : corridor.path) msg.path.push_back(point(q));
  return msg;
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
    for (const auto& loop : corridor.polyhedra[i].faceLoops()) {
      for (size_t k = 1; k + 1 < loop.size(); ++k) {  // fan of a convex face
        faces.points.push_back(point(loop[0]));
        faces.points.push_back(point(loop[k]));
        faces.points.push_back(point(loop[k + 1]));
      }
      for (size_t k = 0; k < loop.size(); ++k) {
        edges.points.push_back(point(loop[k]));
        edges.points.push_back(point(loop[(k + 1) % loop.size()]));
      }
    }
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
  for (const Eigen::Vector3d& q : corridor.path) path.points.push_back(point(q));
  if (path.points.size() >= 2) out.markers.push_back(path);
  return out;
}

}  // namespace am_planning::ros_adapter
