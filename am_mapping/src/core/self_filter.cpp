#include "am_mapping/self_filter.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace am_mapping {
namespace {

/// A body placed in the points' frame, grown by its margin.
struct PlacedBody {
  SelfBodyShape shape;
  Eigen::Vector3d centre;  ///< sphere / box centre, capsule end a
  Eigen::Matrix3d axes;    ///< box axes (columns)
  Eigen::Vector3d half;    ///< box half extents + margin
  Eigen::Vector3d ab;      ///< capsule b - a
  double ab2;              ///< |ab|^2
  double r2;               ///< (radius + margin)^2 of sphere / capsule
  Eigen::Vector3d bound_centre;
  double bound_r2;         ///< squared radius of the bounding sphere about bound_centre
};

PlacedBody place(const SelfBody& body, const Eigen::Isometry3d& T) {
  PlacedBody p;
  p.shape = body.shape;
  const double r = body.radius + body.margin;
  p.r2 = r * r;
  p.axes = T.linear() * body.rotation;
  p.half = body.half_extents + Eigen::Vector3d::Constant(body.margin);
  p.centre = body.shape == SelfBodyShape::kCapsule ? Eigen::Vector3d(T * body.a) : Eigen::Vector3d(T * body.centre);
  p.ab = T.linear() * (body.b - body.a);
  p.ab2 = p.ab.squaredNorm();
  p.bound_centre = T * body.centroid();
  const double br = body.boundingRadius();
  p.bound_r2 = br * br;
  return p;
}

bool contains(const PlacedBody& b, const Eigen::Vector3d& q) {
  if ((q - b.bound_centre).squaredNorm() > b.bound_r2) return false;
  switch (b.shape) {
    case SelfBodyShape::kSphere:
      return (q - b.centre).squaredNorm() <= b.r2;
    case SelfBodyShape::kBox: {
      const Eigen::Vector3d l = b.axes.transpose() * (q - b.centre);
      return (l.cwiseAbs().array() <= b.half.array()).all();
    }
    case SelfBodyShape::kCapsule: {
      const Eigen::Vector3d d = q - b.centre;
      const double t = b.ab2 > 0.0 ? std::clamp(d.dot(b.ab) / b.ab2, 0.0, 1.0) : 0.0;
      return (d - t * b.ab).squaredNorm() <= b.r2;
    }
  }
  return false;
}

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

bool selfBodyShapeFromString(const std::string& name, SelfBodyShape* shape) {
  if (name == "sphere") *shape = SelfBodyShape::kSphere;
  else if (name == "box") *shape = SelfBodyShape::kBox;
  else if (name == "capsule") *shape = SelfBodyShape::kCapsule;
  else return false;
  return true;
}

std::string SelfBody::validate() const {
  std::ostringstream why;
  const std::string who = "self-filter body '" + name + "': ";
  if (name.empty()) why << "self-filter body without a name; ";
  if (frame.empty()) why << who << "frame is empty; ";
  if (!(margin >= 0.0) || !std::isfinite(margin)) why << who << "margin must be >= 0 (got " << margin << "); ";
  switch (shape) {
    case SelfBodyShape::kSphere:
      if (!finite(centre)) why << who << "centre is not finite; ";
      if (!(radius > 0.0) || !std::isfinite(radius)) why << who << "radius must be > 0 (got " << radius << "); ";
      break;
    case SelfBodyShape::kBox: {
      if (!finite(centre)) why << who << "centre is not finite; ";
      if (!rotation.allFinite() || !(rotation.transpose() * rotation).isApprox(Eigen::Matrix3d::Identity(), 1e-6))
        why << who << "rotation is not a rotation; ";
      if (!finite(half_extents) || (half_extents.array() <= 0.0).any())
        why << who << "half_extents must be > 0 on every axis; ";
      break;
    }
    case SelfBodyShape::kCapsule:
      if (!finite(a) || !finite(b)) why << who << "segment ends a, b are not finite; ";
      if (!(radius > 0.0) || !std::isfinite(radius)) why << who << "radius must be > 0 (got " << radius << "); ";
      break;
  }
  return why.str();
}

Eigen::Vector3d SelfBody::centroid() const { return shape == SelfBodyShape::kCapsule ? Eigen::Vector3d(0.5 * (a + b)) : centre; }

double SelfBody::boundingRadius() const {
  switch (shape) {
    case SelfBodyShape::kSphere:
      return radius + margin;
    case SelfBodyShape::kBox:
      return (half_extents + Eigen::Vector3d::Constant(margin)).norm();
    case SelfBodyShape::kCapsule:
      return 0.5 * (b - a).norm() + radius + margin;
  }
  return 0.0;
}

SelfFilter::SelfFilter(std::vector<SelfBody> bodies) : bodies_(std::move(bodies)) {
  for (const auto& body : bodies_) {
    const std::string why = body.validate();
    if (!why.empty()) throw std::invalid_argument(why);
    const auto it = std::find(frames_.begin(), frames_.end(), body.frame);
    frame_of_body_.push_back(std::size_t(it - frames_.begin()));
    if (it == frames_.end()) frames_.push_back(body.frame);
  }
}

SelfFilterResult SelfFilter::filter(const std::vector<Eigen::Vector3d>& points,
                                    const std::vector<Eigen::Isometry3d>& frame_poses) const {
  if (frame_poses.size() != frames_.size())
    throw std::invalid_argument("SelfFilter::filter: " + std::to_string(frame_poses.size()) + " frame poses for " +
                                std::to_string(frames_.size()) + " frames");
  SelfFilterResult out;
  if (bodies_.empty()) {
    out.kept = points;
    return out;
  }
  std::vector<PlacedBody> placed;
  placed.reserve(bodies_.size());
  for (std::size_t i = 0; i < bodies_.size(); ++i) placed.push_back(place(bodies_[i], frame_poses[frame_of_body_[i]]));
  // One sphere around every body first: most points of a cloud are far from the robot.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : placed) centre += p.bound_centre;
  centre /= double(placed.size());
  double reach = 0.0;
  for (const auto& p : placed) reach = std::max(reach, (p.bound_centre - centre).norm() + std::sqrt(p.bound_r2));
  const double reach2 = reach * reach;
  out.kept.reserve(points.size());
  for (const auto& q : points) {
    bool on_body = false;
    if ((q - centre).squaredNorm() <= reach2)
      for (const auto& p : placed)
        if (contains(p, q)) {
          on_body = true;
          break;
        }
    if (on_body) ++out.removed;
    else out.kept.push_back(q);
  }
  return out;
}

}  // namespace am_mapping
