#include "am_mapping/nodelets/cloud_intake.h"

#include <tf2_eigen/tf2_eigen.h>

#include <Eigen/Geometry>
#include <iomanip>
#include <sstream>

#include "am_mapping/ros/conversions.h"

namespace am_mapping {
namespace {

bool refuse(CloudRefusal* r, const std::string& key, const std::string& reason) {
  r->key = key;
  r->reason = reason;
  return false;
}

std::string seconds(double s) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(3) << s << " s";
  return o.str();
}

}  // namespace

CloudIntake::CloudIntake(const MappingConfig& config, const tf2_ros::Buffer& tf)
    : config_(config), tf_(tf), self_filter_(config.self_bodies) {}

bool CloudIntake::checkHeader(const sensor_msgs::PointCloud2& msg, const ros::Time& now, CloudRefusal* refusal) const {
  const double age = (now - msg.header.stamp).toSec();
  if (age > config_.max_cloud_age_s)
    return refuse(refusal, "stamp past",
                  "stamped " + seconds(age) + " in the past (stamp " + seconds(msg.header.stamp.toSec()) +
                      ", max_cloud_age " + seconds(config_.max_cloud_age_s) + ")");
  if (-age > config_.max_cloud_future_s)
    return refuse(refusal, "stamp future",
                  "stamped " + seconds(-age) + " in the future (max_cloud_future " + seconds(config_.max_cloud_future_s) + ")");
  // Bounded time: decided from the header alone, before a point is decoded.
  const uint64_t n = uint64_t(msg.width) * msg.height;
  if (n > uint64_t(config_.max_cloud_points))
    return refuse(refusal, "size",
                  std::to_string(n) + " points (" + std::to_string(msg.width) + " x " + std::to_string(msg.height) +
                      "), more than max_cloud_points " + std::to_string(config_.max_cloud_points));
  if (msg.header.frame_id.empty()) return refuse(refusal, "frame", "no frame_id");
  return true;
}

bool CloudIntake::prepare(const sensor_msgs::PointCloud2& msg, const ros::Time& now, PreparedCloud* out,
                          CloudRefusal* refusal) const {
  if (!checkHeader(msg, now, refusal)) return false;
  Eigen::Isometry3d T;
  try {
    T = tf2::transformToEigen(tf_.lookupTransform(config_.frame_id, msg.header.frame_id, msg.header.stamp,
                                                  ros::Duration(config_.tf_timeout_s)));
  } catch (const tf2::TransformException& e) {
    return refuse(refusal, "tf", "no transform " + msg.header.frame_id + " -> " + config_.frame_id + ": " + e.what());
  }
  std::string why;
  if (!ros_util::cloudPoints(msg, T, static_cast<std::size_t>(config_.max_cloud_points), &out->points, &out->invalid, &why))
    return refuse(refusal, "layout", why);
  if (out->points.empty())
    return out->invalid > 0 ? refuse(refusal, "invalid", "all " + std::to_string(out->invalid) + " points invalid (NaN/Inf)")
                            : refuse(refusal, "empty", "no points (width x height = 0)");
  out->origin = T.translation();
  out->stamp = msg.header.stamp;
  return removeSelf(msg.header.stamp, out, refusal);
}

bool CloudIntake::removeSelf(const ros::Time& stamp, PreparedCloud* out, CloudRefusal* refusal) const {
  if (self_filter_.empty()) return true;
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(self_filter_.frames().size());
  for (const auto& frame : self_filter_.frames()) {
    try {
      poses.push_back(tf2::transformToEigen(
          tf_.lookupTransform(config_.frame_id, frame, stamp, ros::Duration(config_.tf_timeout_s))));
    } catch (const tf2::TransformException& e) {
      return refuse(refusal, "self tf",
                    "no transform of the self-filter frame " + frame + " -> " + config_.frame_id +
                        " at the cloud's stamp: " + e.what());
    }
  }
  SelfFilterResult r = self_filter_.filter(out->points, poses);
  out->points = std::move(r.kept);
  out->self_removed = r.removed;
  return true;
}

}  // namespace am_mapping
