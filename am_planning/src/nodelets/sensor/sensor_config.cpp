// Fills SensorNodeConfig from the parameter server, fail-fast.
#include "am_planning/nodelets/sensor/sensor_config.h"

#include <cmath>

#include "am_mapping/ros/param_loader.h"
#include "am_planning/ros/sensor_params.h"

namespace am_planning::ros_adapter {
namespace {

using am_mapping::ros_util::ParamLoader;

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
    c.T_B_S = loadSensorMount(p, c.model_name);
    loadSensorModel(p, c.model_name, c.sensor);
    const std::string why = c.sensor.validate();
    if (!why.empty()) p.reject(nh.resolveName(c.model_name) + ": " + why);
  }
  if (c.world_scenario.empty() && c.world_file.empty())
    p.reject(nh.resolveName("world_scenario") + " / world_file: the simulated world is needed (neither is set)");
  p.finish();
  return c;
}

}  // namespace am_planning::ros_adapter
