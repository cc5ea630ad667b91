// The robot's own body and arm removed from point clouds before they reach the map. ROS-free
// (Eigen only): the bodies are simple shapes, each given in a named frame of the robot (a TF
// frame on the ROS side); the caller supplies the poses of those frames in the points' frame
// at the cloud's time. Units: metres.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <string>
#include <vector>

namespace am_mapping {

enum class SelfBodyShape { kSphere, kBox, kCapsule };

/// "sphere" | "box" | "capsule"; false for anything else.
bool selfBodyShapeFromString(const std::string& name, SelfBodyShape* shape);

/// One part of the robot, in its frame's coordinates. A point is on the body when it lies
/// inside the shape grown by `margin`: the sphere / capsule radius + margin; the box's half
/// extents + margin on every axis (a superset of the rounded box, so slightly conservative).
struct SelfBody {
  std::string name;                                       ///< for messages ("upper_arm")
  std::string frame;                                      ///< frame the shape is given in
  SelfBodyShape shape{SelfBodyShape::kSphere};
  Eigen::Vector3d centre{Eigen::Vector3d::Zero()};        ///< m, sphere / box centre in `frame`
  Eigen::Matrix3d rotation{Eigen::Matrix3d::Identity()};  ///< box axes in `frame` (columns)
  Eigen::Vector3d half_extents{Eigen::Vector3d::Zero()};  ///< m, box
  Eigen::Vector3d a{Eigen::Vector3d::Zero()};             ///< m, capsule segment end in `frame`
  Eigen::Vector3d b{Eigen::Vector3d::Zero()};             ///< m, the other end
  double radius{0.0};                                     ///< m, sphere / capsule
  double margin{0.0};                                     ///< m, >= 0, added all round

  /// Empty when the body is usable, else the reason (naming the body).
  std::string validate() const;
  /// Radius (m) of a sphere about centroid() that holds the grown shape.
  double boundingRadius() const;
  /// Centre (m, in `frame`) of that bounding sphere.
  Eigen::Vector3d centroid() const;
};

struct SelfFilterResult {
  std::vector<Eigen::Vector3d> kept;  ///< the points on no body, in their original order
  std::size_t removed{0};             ///< points on at least one body
};

class SelfFilter {
 public:
  /// Throws std::invalid_argument with the reason when a body is invalid. No bodies: keeps
  /// every point.
  explicit SelfFilter(std::vector<SelfBody> bodies);

  const std::vector<SelfBody>& bodies() const { return bodies_; }
  /// The distinct frames the bodies are given in, in first-use order: filter() wants one pose
  /// per entry, in this order.
  const std::vector<std::string>& frames() const { return frames_; }
  bool empty() const { return bodies_.empty(); }

  /// Removes every point that lies on a body. frame_poses[i] is the pose of frames()[i] in the
  /// points' frame (it maps frame coordinates to point coordinates). Non-finite points are kept
  /// (the map skips them). Throws std::invalid_argument when the pose count is wrong.
  SelfFilterResult filter(const std::vector<Eigen::Vector3d>& points,
                          const std::vector<Eigen::Isometry3d>& frame_poses) const;

 private:
  std::vector<SelfBody> bodies_;
  std::vector<std::string> frames_;
  std::vector<std::size_t> frame_of_body_;  ///< index into frames_ per body
};

}  // namespace am_mapping
