// Fills SensorNodeConfig from the parameter server, fail-fast.
#include "am_planning/nodelets/sensor/sensor_config.h"

#include <cmath>

#include "am_mapping/ros/param_loader.h"

namespace am_planning::ros_adapter {
namespace {

using am_mapping::ros_util::ParamLoader;

constexpr double kDeg = M_PI / 180.0;

/// <model>/mount: xyz (m) and rpy (rad, roll-pitch-yaw about the fixed axes, as URDF).
Eigen::Isometry3d loadMount(ParamLoader& p, const std::string& ns) {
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

/// The <model>/ section: every key required, so that a typo never falls back to a default.
void loadModel(ParamLoader& p, const std::string& ns, DepthSensorConfig& s) {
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

}  // namespace

SensorNodeConfig loadSensorConfig(const ros::NodeHandle& nh, const std::string& owner) {
  SensorNodeConfig c;
  ParamLoader p(nh, owner);
  p.required("model", c.model_name);
  p.optional("frame_id", c.frame_id);
  p.optional("odom_topic", c.odom_topic);
  p.optional("world_scenario", c.world_scenario);
  p.optional("world_file", c.world_file);
  p.required("odom_timeout_s", c.odom_timeout_s);
  p.positive("odom_timeout_s", c.odom_timeout_s);
  int seed = 1;
  p.optional("noise_seed", seed);
  c.noise_seed = static_cast<uint32_t>(seed);
  if (!sensorKindFromName(c.model_name, &c.sensor.kind)) {
    p.reject(nh.resolveName("model") + " must be camera or lidar (got '" + c.model_name + "')");
  } else {
    c.sensor = c.model_name == "camera" ? DepthSensorConfig::camera() : DepthSensorConfig::lidar();
    p.required(c.model_name + "/frame", c.sensor_frame);
    c.T_B_S = loadMount(p, c.model_name);
    loadModel(p, c.model_name, c.sensor);
    const std::string why = c.sensor.validate();
    if (!why.empty()) p.reject(nh.resolveName(c.model_name) + ": " + why);
  }
  if (c.world_scenario.empty() && c.world_file.empty())
    p.reject(nh.resolveName("world_scenario") + " / world_file: the simulated world is needed (neither is set)");
  p.finish();
  return c;
}

}  // namespace am_planning::ros_adapter
