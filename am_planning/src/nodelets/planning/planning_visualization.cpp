#include "am_planning/nodelets/planning/planning_visualization.h"

#include <algorithm>
#include <cmath>

#include "am_mapping/ros/conversions.h"

namespace am_planning::ros_adapter {
namespace {

using am_mapping::ros_util::pointToMsg;
using visualization_msgs::Marker;
using visualization_msgs::MarkerArray;

std_msgs::ColorRGBA colour(const Rgba& c, double alpha_scale = 1.0) {
  std_msgs::ColorRGBA out;
  out.r = c[0];
  out.g = c[1];
  out.b = c[2];
  out.a = static_cast<float>(c[3] * alpha_scale);
  return out;
}

Marker base(const std::string& ns, int id, int type, const std::string& frame_id, const ros::Time& stamp) {
  Marker m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = 1.0;
  return m;
}

Marker deleteAll(const std::string& frame_id, const ros::Time& stamp) {
  Marker m = base("", 0, Marker::CUBE, frame_id, stamp);
  m.action = Marker::DELETEALL;
  return m;
}

/// Faces (translucent triangles) and edges (opaque lines) of the hull of `pts`.
void addHull(MarkerArray& out, const std::vector<Eigen::Vector3d>& pts, int id, const Rgba& c, double width,
             const std::string& frame_id, const ros::Time& stamp) {
  const std::vector<HullFace> faces = convexHullFaces(pts);
  Marker tri = base("robot_hull", id, Marker::TRIANGLE_LIST, frame_id, stamp);
  tri.color = colour(c);
  Marker edges = base("robot_hull_edges", id, Marker::LINE_LIST, frame_id, stamp);
  edges.scale.x = 0.5 * width;
  edges.color = colour(c);
  edges.color.a = 1.0f;
  std::vector<Eigen::Vector3d> loop;
  for (const HullFace& f : faces) {
    loop.clear();
    for (int i : f.loop) loop.push_back(pts[i]);
    am_mapping::ros_util::appendFaceLoop(loop, tri.points, edges.points);
  }
  if (!tri.points.empty()) out.markers.push_back(tri);
  if (!edges.points.empty()) out.markers.push_back(edges);
}

/// Arm (CoM - every joint - end-effector) and the body arms to the body vertices.
void addArm(MarkerArray& out, const std::string& ns, const RobotConfig& robot, const Eigen::Vector3d& x,
            const Eigen::Matrix3d& R, const JointVector& joints, const Rgba& c, double width,
            const std::string& frame_id, const ros::Time& stamp) {
  const ChainPoints k = armForwardKinematics(robot, joints);
  Marker arm = base(ns, 0, Marker::LINE_STRIP, frame_id, stamp);
  arm.scale.x = width;
  arm.color = colour(c);
  arm.points.push_back(pointToMsg(x));
  for (const Eigen::Vector3d& p : k.points) arm.points.push_back(pointToMsg(x + R * p));
  Marker body = base(ns, 1, Marker::LINE_LIST, frame_id, stamp);
  body.scale.x = width;
  body.color = colour(c);
  for (const Eigen::Vector3d& v : robot.body_vertices) {
    body.points.push_back(pointToMsg(x));
    body.points.push_back(pointToMsg(x + R * v));
  }
  Marker joints_m = base(ns, 2, Marker::SPHERE_LIST, frame_id, stamp);
  joints_m.scale.x = joints_m.scale.y = joints_m.scale.z = 2.0 * width;
  joints_m.color = colour(c);
  for (const Eigen::Vector3d& p : k.points) joints_m.points.push_back(pointToMsg(x + R * p));
  out.markers.push_back(arm);
  out.markers.push_back(body);
  out.markers.push_back(joints_m);
}

void addGoal(MarkerArray& out, const EeGoal& goal, const VisualizationConfig& viz, const std::string& frame_id,
             const ros::Time& stamp) {
  const Rgba c = viz.ee_path_color;
  if (goal.mode == DirectionMode::kFixed) {
    Marker a = base("ee_goal", 0, Marker::ARROW, frame_id, stamp);
    a.points.push_back(pointToMsg(goal.position - 0.25 * goal.direction.normalized()));
    a.points.push_back(pointToMsg(goal.position));
    a.scale.x = 0.02;
    a.scale.y = 0.05;
    a.scale.z = 0.06;
    a.color = colour(c);
    out.markers.push_back(a);
  } else {
    Marker s = base("ee_goal", 0, Marker::SPHERE, frame_id, stamp);
    s.pose.position = pointToMsg(goal.position);
    s.scale.x = s.scale.y = s.scale.z = 0.06;
    s.color = colour(c);
    out.markers.push_back(s);
  }
}

}  // namespace

std::vector<HullFace> convexHullFaces(const std::vector<Eigen::Vector3d>& input) {
  // Distinct points only (coincident vertices, e.g. a zero shoulder offset).
  std::vector<Eigen::Vector3d> pts;
  for (const Eigen::Vector3d& p : input)
    if (std::none_of(pts.begin(), pts.end(), [&](const Eigen::Vector3d& q) { return (p - q).norm() < 1e-9; }))
      pts.push_back(p);
  std::vector<int> index;  // pts -> input index
  for (const Eigen::Vector3d& p : pts)
    for (size_t i = 0; i < input.size(); ++i)
      if ((input[i] - p).norm() < 1e-9) {
        index.push_back(static_cast<int>(i));
        break;
      }
  std::vector<HullFace> faces;
  std::vector<std::pair<Eigen::Vector3d, double>> planes;
  const int n = static_cast<int>(pts.size());
  double scale = 0.0;
  for (const Eigen::Vector3d& p : pts) scale = std::max(scale, (p - pts[0]).norm());
  const double eps = 1e-9 + 1e-7 * scale;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) {
        Eigen::Vector3d nrm = (pts[j] - pts[i]).cross(pts[k] - pts[i]);
        if (nrm.norm() < 1e-12 + 1e-9 * scale * scale) continue;
        nrm.normalize();
        int above = 0, below = 0;
        for (int m = 0; m < n; ++m) {
          const double s = nrm.dot(pts[m] - pts[i]);
          above += s > eps;
          below += s < -eps;
        }
        if (above > 0 && below > 0) continue;
        if (above > 0) nrm = -nrm;  // outward: every point on the inner side
        const double d = nrm.dot(pts[i]);
        if (std::any_of(planes.begin(), planes.end(), [&](const auto& pl) {
              return pl.first.dot(nrm) > 1.0 - 1e-9 && std::abs(pl.second - d) < eps;
            }))
          continue;
        planes.emplace_back(nrm, d);
        // Every point on this plane, ordered counter-clockwise about the outward normal.
        std::vector<int> on;
        for (int m = 0; m < n; ++m)
          if (std::abs(nrm.dot(pts[m]) - d) <= eps) on.push_back(m);
        Eigen::Vector3d centre = Eigen::Vector3d::Zero();
        for (int m : on) centre += pts[m];
        centre /= static_cast<double>(on.size());
        const Eigen::Vector3d u = (pts[on[0]] - centre).normalized();
        const Eigen::Vector3d w = nrm.cross(u);
        std::sort(on.begin(), on.end(), [&](int a, int b) {
          const Eigen::Vector3d da = pts[a] - centre, db = pts[b] - centre;
          return std::atan2(da.dot(w), da.dot(u)) < std::atan2(db.dot(w), db.dot(u));
        });
        HullFace f;
        f.normal = nrm;
        for (int m : on) f.loop.push_back(index[m]);
        faces.push_back(f);
      }
  return faces;
}

std::vector<Eigen::Vector3d> robotHullWorld(const RobotConfig& robot, const Eigen::Vector3d& position,
                                            const Eigen::Matrix3d& R_W_B, const JointVector& joints) {
  std::vector<Eigen::Vector3d> v = robotHullVerticesBody(robot, joints);
  for (Eigen::Vector3d& p : v) p = position + R_W_B * p;
  return v;
}

MarkerArray planMarkers(const CoupledTrajectory& traj, const RobotConfig& robot, const EeGoal& goal,
                        const VisualizationConfig& viz, const std::string& frame_id, const ros::Time& stamp) {
  MarkerArray out;
  out.markers.push_back(deleteAll(frame_id, stamp));
  const double T = traj.duration();
  Marker path = base("multirotor_path", 0, Marker::LINE_STRIP, frame_id, stamp);
  path.scale.x = viz.line_width;
  path.color = colour(viz.trajectory_color);
  Marker ee = base("ee_path", 0, Marker::LINE_STRIP, frame_id, stamp);
  ee.scale.x = viz.line_width;
  ee.color = colour(viz.ee_path_color);
  for (int i = 0; i < viz.path_samples; ++i) {
    const CoupledState s = traj.sample(robot, T * i / (viz.path_samples - 1));
    path.points.push_back(pointToMsg(s.position));
    ee.points.push_back(pointToMsg(s.ee_position));
  }
  out.markers.push_back(path);
  out.markers.push_back(ee);
  for (int i = 0; i < viz.hull_instants; ++i) {
    const CoupledState s = traj.sample(robot, T * i / (viz.hull_instants - 1));
    addHull(out, robotHullWorld(robot, s.position, s.R_W_B, s.joints), i, viz.hull_color, viz.line_width, frame_id,
            stamp);
  }
  const CoupledState s0 = traj.sample(robot, 0.0), sT = traj.sample(robot, T);
  addArm(out, "arm_start", robot, s0.position, s0.R_W_B, s0.joints, viz.arm_color, viz.line_width, frame_id, stamp);
  addArm(out, "arm_goal", robot, sT.position, sT.R_W_B, sT.joints, viz.arm_color, viz.line_width, frame_id, stamp);
  addGoal(out, goal, viz, frame_id, stamp);
  return out;
}

MarkerArray optimisticMarkers(const CoupledTrajectory& traj, const RobotConfig& robot, const VisualizationConfig& viz,
                              const std::string& frame_id, const ros::Time& stamp) {
  Marker path = base("optimistic_path", 0, Marker::LINE_STRIP, frame_id, stamp);
  Marker ee = base("optimistic_ee", 0, Marker::LINE_STRIP, frame_id, stamp);
  path.scale.x = ee.scale.x = 0.5 * viz.line_width;
  path.color = ee.color = colour(viz.optimistic_color);
  const double T = traj.duration();
  for (int i = 0; i < viz.path_samples; ++i) {
    const CoupledState s = traj.sample(robot, T * i / (viz.path_samples - 1));
    path.points.push_back(pointToMsg(s.position));
    ee.points.push_back(pointToMsg(s.ee_position));
  }
  MarkerArray out;
  out.markers.push_back(path);
  out.markers.push_back(ee);
  return out;
}

MarkerArray goalOnlyMarkers(const EeGoal& goal, const VisualizationConfig& viz, const std::string& frame_id,
                            const ros::Time& stamp) {
  MarkerArray out;
  out.markers.push_back(deleteAll(frame_id, stamp));
  addGoal(out, goal, viz, frame_id, stamp);
  return out;
}

MarkerArray robotMarkers(const RobotConfig& robot, const Eigen::Vector3d& position, const Eigen::Matrix3d& R_W_B,
                         const JointVector& joints, const VisualizationConfig& viz, const std::string& frame_id,
                         const ros::Time& stamp) {
  MarkerArray out;
  addArm(out, "robot", robot, position, R_W_B, joints, viz.robot_color, 1.5 * viz.line_width, frame_id, stamp);
  return out;
}

}  // namespace am_planning::ros_adapter
