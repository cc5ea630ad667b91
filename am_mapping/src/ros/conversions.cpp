#include "am_mapping/ros/conversions.h"

#include <cstring>

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>

namespace am_mapping::ros_util {
namespace {

// Distinct hues per polyhedron so neighbours are told apart.
std_msgs::ColorRGBA hue(double h, float alpha) {
  h = h - std::floor(h);
  const double r = std::clamp(std::abs(h * 6.0 - 3.0) - 1.0, 0.0, 1.0);
  const double g = std::clamp(2.0 - std::abs(h * 6.0 - 2.0), 0.0, 1.0);
  const double b = std::clamp(2.0 - std::abs(h * 6.0 - 4.0), 0.0, 1.0);
  std_msgs::ColorRGBA c;
  c.r = float(r);
  c.g = float(g);
  c.b = float(b);
  c.a = alpha;
  return c;
}

}  // namespace

geometry_msgs::Point pointToMsg(const Eigen::Vector3d& v) {
  geometry_msgs::Point p;
  p.x = v.x();
  p.y = v.y();
  p.z = v.z();
  return p;
}

Eigen::Vector3d pointFromMsg(const geometry_msgs::Point& p) { return Eigen::Vector3d(p.x, p.y, p.z); }

void appendFaceLoop(const std::vector<Eigen::Vector3d>& loop, std::vector<geometry_msgs::Point>& triangles,
                    std::vector<geometry_msgs::Point>& edges) {
  for (size_t k = 1; k + 1 < loop.size(); ++k) {  // fan triangulation of a convex face
    triangles.push_back(pointToMsg(loop[0]));
    triangles.push_back(pointToMsg(loop[k]));
    triangles.push_back(pointToMsg(loop[k + 1]));
  }
  for (size_t k = 0; k < loop.size(); ++k) {
    edges.push_back(pointToMsg(loop[k]));
    edges.push_back(pointToMsg(loop[(k + 1) % loop.size()]));
  }
}

void appendPolyhedronMesh(const Polyhedron& poly, std::vector<geometry_msgs::Point>& triangles,
                          std::vector<geometry_msgs::Point>& edges) {
  for (const auto& loop : poly.faceLoops()) appendFaceLoop(loop, triangles, edges);
}

am_msgs::Polyhedron polyhedronToMsg(const Polyhedron& poly) {
  am_msgs::Polyhedron msg;
  for (int i = 0; i < poly.numFaces(); ++i) {
    const Eigen::Vector3d n = poly.A.row(i).transpose();
    geometry_msgs::Vector3 nv;
    nv.x = n.x();
    nv.y = n.y();
    nv.z = n.z();
    msg.normals.push_back(nv);
    msg.points.push_back(pointToMsg(poly.seed + (poly.b(i) - n.dot(poly.seed)) * n));
  }
  msg.seed = pointToMsg(poly.seed);
  return msg;
}

Polyhedron polyhedronFromMsg(const am_msgs::Polyhedron& msg) {
  Polyhedron poly;
  const size_t n = std::min(msg.normals.size(), msg.points.size());
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d nv(msg.normals[i].x, msg.normals[i].y, msg.normals[i].z);
    poly.addHalfSpace(nv, nv.dot(pointFromMsg(msg.points[i])));
  }
  poly.seed = pointFromMsg(msg.seed);
  return poly;
}

am_msgs::Corridor corridorToMsg(const Corridor& corridor, const std::vector<Eigen::Vector3d>& path,
                                const std::string& frame_id, const ros::Time& stamp) {
  am_msgs::Corridor msg;
  msg.header.frame_id = frame_id;
  msg.header.stamp = stamp;
  for (const auto& p : corridor) msg.polyhedra.push_back(polyhedronToMsg(p));
  for (const auto& p : path) msg.path.push_back(pointToMsg(p));
  return msg;
}

Corridor corridorFromMsg(const am_msgs::Corridor& msg) {
  Corridor c;
  for (const auto& p : msg.polyhedra) c.push_back(polyhedronFromMsg(p));
  return c;
}

std::vector<Eigen::Vector3d> pathFromMsg(const am_msgs::Corridor& msg) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : msg.path) out.push_back(pointFromMsg(p));
  return out;
}

visualization_msgs::MarkerArray corridorToMarkers(const Corridor& corridor, const std::string& frame_id,
                                                  const ros::Time& stamp, const std::string& ns) {
  visualization_msgs::MarkerArray arr;
  visualization_msgs::Marker clear;
  clear.header.frame_id = frame_id;
  clear.header.stamp = stamp;
  clear.ns = ns;
  clear.action = visualization_msgs::Marker::DELETEALL;
  arr.markers.push_back(clear);
  for (size_t i = 0; i < corridor.size(); ++i) {
    visualization_msgs::Marker faces;
    faces.header = clear.header;
    faces.ns = ns;
    faces.id = int(2 * i);
    faces.type = visualization_msgs::Marker::TRIANGLE_LIST;
    faces.action = visualization_msgs::Marker::ADD;
    faces.pose.orientation.w = 1.0;
    faces.scale.x = faces.scale.y = faces.scale.z = 1.0;
    faces.color = hue(0.61803 * double(i), 0.15f);
    visualization_msgs::Marker edges = faces;
    edges.id = int(2 * i + 1);
    edges.type = visualization_msgs::Marker::LINE_LIST;
    edges.scale.x = 0.01;  // line width (m)
    edges.color.a = 0.9f;
    appendPolyhedronMesh(corridor[i], faces.points, edges.points);
    arr.markers.push_back(faces);
    arr.markers.push_back(edges);
  }
  return arr;
}

nav_msgs::Path pathToMsg(const std::vector<Eigen::Vector3d>& path, const std::string& frame_id,
                         const ros::Time& stamp) {
  nav_msgs::Path msg;
  msg.header.frame_id = frame_id;
  msg.header.stamp = stamp;
  for (const auto& p : path) {
    geometry_msgs::PoseStamped ps;
    ps.header = msg.header;
    ps.pose.position = pointToMsg(p);
    ps.pose.orientation.w = 1.0;
    msg.poses.push_back(ps);
  }
  return msg;
}

visualization_msgs::MarkerArray boxesToMarkers(const std::vector<BoxObstacle>& boxes, const std::string& frame_id,
                                               const ros::Time& stamp) {
  visualization_msgs::MarkerArray arr;
  visualization_msgs::Marker clear;
  clear.header.frame_id = frame_id;
  clear.header.stamp = stamp;
  clear.ns = "boxes";
  clear.action = visualization_msgs::Marker::DELETEALL;
  arr.markers.push_back(clear);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    visualization_msgs::Marker m;
    m.header = clear.header;
    m.ns = "boxes";
    m.id = static_cast<int>(i);
    m.type = visualization_msgs::Marker::CUBE;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.position = pointToMsg(0.5 * (boxes[i].min + boxes[i].max));
    m.pose.orientation.z = std::sin(0.5 * boxes[i].yaw);
    m.pose.orientation.w = std::cos(0.5 * boxes[i].yaw);
    const Eigen::Vector3d size = boxes[i].max - boxes[i].min;
    m.scale.x = size.x();
    m.scale.y = size.y();
    m.scale.z = size.z();
    m.color.r = m.color.g = m.color.b = 0.6f;
    m.color.a = 0.5f;
    arr.markers.push_back(m);
  }
  return arr;
}

visualization_msgs::MarkerArray occupiedCellsToMarkers(const OccupancyMap& map, const std::string& frame_id,
                                                       const ros::Time& stamp) {
  const octomap::OcTree& tree = map.tree();
  const unsigned depth = tree.getTreeDepth();
  visualization_msgs::MarkerArray arr;
  arr.markers.resize(depth + 1);
  const double zmin = map.boundsMin().z(), zmax = map.boundsMax().z();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    if (!map.inBounds(c)) continue;
    auto& m = arr.markers[it.getDepth()];
    m.points.push_back(pointToMsg(c));
    // Height colour as octomap_server does (hue over the map's height).
    m.colors.push_back(hue(0.8 * (1.0 - std::clamp((c.z() - zmin) / std::max(zmax - zmin, 1e-9), 0.0, 1.0)), 1.0f));
  }
  for (unsigned d = 0; d <= depth; ++d) {
    auto& m = arr.markers[d];
    m.header.frame_id = frame_id;
    m.header.stamp = stamp;
    m.ns = "map";
    m.id = int(d);
    m.type = visualization_msgs::Marker::CUBE_LIST;
    const double size = tree.getNodeSize(d);
    m.scale.x = m.scale.y = m.scale.z = size;
    m.pose.orientation.w = 1.0;
    m.color.r = 0.0f;
    m.color.g = 0.0f;
    m.color.b = 1.0f;
    m.color.a = 1.0f;
    m.action = m.points.empty() ? visualization_msgs::Marker::DELETE : visualization_msgs::Marker::ADD;
  }
  return arr;
}

bool cloudPoints(const sensor_msgs::PointCloud2& cloud, const Eigen::Isometry3d& T, std::size_t max_points,
                 std::vector<Eigen::Vector3d>* points, std::size_t* skipped, std::string* why) {
  points->clear();
  *skipped = 0;
  const sensor_msgs::PointField* fields[3] = {nullptr, nullptr, nullptr};
  const char* names[3] = {"x", "y", "z"};
  for (const auto& f : cloud.fields)
    for (int a = 0; a < 3; ++a)
      if (f.name == names[a]) fields[a] = &f;
  for (int a = 0; a < 3; ++a) {
    if (!fields[a] || fields[a]->datatype != sensor_msgs::PointField::FLOAT32 || fields[a]->count != 1) {
      *why = std::string("no float32 field ") + names[a];
      return false;
    }
    if (static_cast<std::size_t>(fields[a]->offset) + 4 > cloud.point_step) {
      *why = std::string("field ") + names[a] + " at offset " + std::to_string(fields[a]->offset) +
             " does not fit in point_step " + std::to_string(cloud.point_step);
      return false;
    }
  }
  if (cloud.is_bigendian) {
    *why = "big-endian clouds are not supported";
    return false;
  }
  const std::size_t n = static_cast<std::size_t>(cloud.width) * cloud.height;
  if (n > max_points) {
    *why = std::to_string(n) + " points, more than max_cloud_points " + std::to_string(max_points);
    return false;
  }
  if (static_cast<std::size_t>(cloud.row_step) < static_cast<std::size_t>(cloud.width) * cloud.point_step ||
      cloud.data.size() < static_cast<std::size_t>(cloud.row_step) * cloud.height) {
    *why = "data of " + std::to_string(cloud.data.size()) + " bytes does not hold " + std::to_string(cloud.height) +
           " rows of " + std::to_string(cloud.width) + " points (point_step " + std::to_string(cloud.point_step) +
           ", row_step " + std::to_string(cloud.row_step) + ")";
    return false;
  }
  points->reserve(n);
  for (std::size_t r = 0; r < cloud.height; ++r)
    for (std::size_t c = 0; c < cloud.width; ++c) {
      const uint8_t* p = cloud.data.data() + r * cloud.row_step + c * cloud.point_step;
      float v[3];
      for (int a = 0; a < 3; ++a) std::memcpy(&v[a], p + fields[a]->offset, sizeof(float));
      const Eigen::Vector3d q(v[0], v[1], v[2]);
      if (!q.allFinite()) {
        ++*skipped;
        continue;
      }
      points->push_back(T * q);
    }
  return true;
}

}  // namespace am_mapping::ros_util
