// config/sensor.yaml's model sections from the parameter server (see sensor_params.h).
#include "am_planning/ros/sensor_params.h"

#include <cmath>

namespace am_planning::ros_adapter {

using am_mapping::ros_util::ParamLoader;
namespace {
constexpr double kDeg = M_PI / 180.0;
}  // namespace

Eigen::Isometry3d loadSensorMount(ParamLoader& p, const std::string& ns) {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
  p.vector3(ns + "/mount/xyz", xyz, true);
  p.vector3(ns + "/mount/rpy", rpy, true);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = xyz;
  T.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return T;
}

void loadSensorModel(ParamLoader& p, const std::string& ns, DepthSensorConfig& s) {
  const bool camera = s.kind == SensorKind::kCamera;
  double h_fov_deg = 0.0, v_fov_deg = 0.0, v_min_deg = 0.0, v_max_deg = 0.0;
  p.required(ns + "/h_fov_deg", h_fov_deg);
  if (camera) p.required(ns + "/v_fov_deg", v_fov_deg);
  if (!camera) p.required(ns + "/v_min_deg", v_min_deg);
  if (!camera) p.required(ns + "/v_max_deg", v_max_deg);
  s.h_fov_rad = h_fov_deg * kDeg;
  s.v_fov_rad = camera ? v_fov_deg * kDeg : s.v_fov_rad;
  s.v_min_rad = camera ? s.v_min_rad : v_min_deg * kDeg;
  s.v_max_rad = camera ? s.v_max_rad : v_max_deg * kDeg;
  p.required(ns + "/h_rays", s.h_rays);
  p.required(ns + "/v_rays", s.v_rays);
  p.required(ns + "/min_range", s.min_range);
  p.required(ns + "/max_range", s.max_range);
  p.required(ns + "/rate_hz", s.rate_hz);
  p.required(ns + "/range_noise_std", s.range_noise_std);
  p.required(ns + "/no_return_range", s.no_return_range);
}


}  // namespace am_planning::ros_adapter
