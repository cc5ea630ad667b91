// RViz markers of the planning nodelet: multirotor and end-effector paths, the robot
// polyhedron at several instants, the arm at start and goal, the goal, the live robot.
// ROS side only.
#pragma once

#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "am_planning/model/robot_model.h"
#include "am_planning/nodelets/planning/planning_config.h"
#include "am_planning/planner/planner.h"
#include "am_planning/trajectory/coupled_trajectory.h"

namespace am_planning::ros_adapter {

/// One face of a convex hull: vertex indices in counter-clockwise order seen from outside.
struct HullFace {
  std::vector<int> loop;
  Eigen::Vector3d normal{Eigen::Vector3d::UnitZ()};  ///< unit, outward
};

/// Faces of the convex hull of a small point set (brute force, meant for the ~10 points of
/// the robot polyhedron). Coplanar points share one face. Empty for fewer than 3 points.
std::vector<HullFace> convexHullFaces(const std::vector<Eigen::Vector3d>& points);

/// World-frame vertices of the robot polyhedron for a body pose and arm angles.
std::vector<Eigen::Vector3d> robotHullWorld(const RobotConfig& robot, const Eigen::Vector3d& position,
                                            const Eigen::Matrix3d& R_W_B, const JointVector& joints);

/// Everything that shows one plan. Starts with a DELETEALL so stale markers disappear.
visualization_msgs::MarkerArray planMarkers(const CoupledTrajectory& trajectory, const RobotConfig& robot,
                                            const EeGoal& goal, const VisualizationConfig& viz,
                                            const std::string& frame_id, const ros::Time& stamp);

/// With a sensor: the optimistic part of a plan (beyond its committed part, never flown), as
/// body and end-effector paths in viz.optimistic_color (namespaces optimistic_path, optimistic_ee).
visualization_msgs::MarkerArray optimisticMarkers(const CoupledTrajectory& optimistic, const RobotConfig& robot,
                                                  const VisualizationConfig& viz, const std::string& frame_id,
                                                  const ros::Time& stamp);

/// The goal alone (after a failed plan): a DELETEALL and the goal arrow / sphere.
visualization_msgs::MarkerArray goalOnlyMarkers(const EeGoal& goal, const VisualizationConfig& viz,
                                                const std::string& frame_id, const ros::Time& stamp);

/// The robot at its measured pose: body arms to the hull vertices, arm links, end-effector.
visualization_msgs::MarkerArray robotMarkers(const RobotConfig& robot, const Eigen::Vector3d& position,
                                             const Eigen::Matrix3d& R_W_B, const JointVector& joints,
                                             const VisualizationConfig& viz, const std::string& frame_id,
                                             const ros::Time& stamp);

}  // namespace am_planning::ros_adapter
