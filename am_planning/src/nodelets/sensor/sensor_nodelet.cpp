// Sensor nodelet: the simulated onboard depth camera or lidar (am_planning::DepthSensor) for
// flights into the unknown with no hardware. It alone sees the simulated world (a scenario's
// boxes and/or a .bt, world_scenario / world_file): at the model's rate it takes the latest
// odometry pose (the simulator's, like mavros'), places the sensor at its mount (the same
// <model>/mount as the URDF's fixed joint base_link -> <model>/frame, so TF agrees), casts
// every ray and publishes ~cloud (sensor_msgs/PointCloud2, x y z float32, in the sensor frame,
// stamped with the odometry's stamp: the simulated time of the pose it was taken from).
// Thin adapter; runs on its own callback thread so a frame never waits behind a planning solve.
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include "am_mapping/io/map_spec_yaml.h"
#include "am_planning/nodelets/sensor/sensor_config.h"
#include "am_planning/ros/own_callback_thread.h"
#include "am_planning/sim/depth_sensor.h"

namespace am_planning {

class SensorNodelet : public nodelet::Nodelet {
 public:
  ~SensorNodelet() override { callbacks_.stop(); }

 private:
  void onInit() override {
    nh_ = callbacks_.handle(getNodeHandle());
    pnh_ = callbacks_.handle(getPrivateNodeHandle());
    config_ = ros_adapter::loadSensorConfig(pnh_, getName());
    world_ = std::make_unique<SimulatedWorld>(loadWorld());
    sensor_ = std::make_unique<DepthSensor>(config_.sensor, config_.noise_seed);
    cloud_pub_ = pnh_.advertise<sensor_msgs::PointCloud2>("cloud", 2);
    odom_sub_ = nh_.subscribe(config_.odom_topic, 5, &SensorNodelet::onOdometry, this);
    timer_ = pnh_.createTimer(ros::Duration(1.0 / config_.sensor.rate_hz), &SensorNodelet::onTimer, this);
    NODELET_INFO_STREAM("simulated " << config_.model_name << ": " << sensor_->directions().size() << " rays at "
                                     << config_.sensor.rate_hz << " Hz, " << config_.sensor.min_range << "-"
                                     << config_.sensor.max_range << " m, frame " << config_.sensor_frame << "; world: "
                                     << world_->boxes().size() << " boxes" << (world_->hasVoxels() ? " + .bt voxels" : ""));
    callbacks_.start();
  }

  /// The world of world_scenario (its map: boxes, octomap) and/or world_file (a .bt).
  SimulatedWorld loadWorld() const {
    am_mapping::MapSpec spec;
    try {
      if (!config_.world_scenario.empty()) spec = am_mapping::io::loadMapSpecFromScenario(config_.world_scenario);
      if (!config_.world_file.empty()) spec.octomap_file = config_.world_file;
      return SimulatedWorld::fromSpec(spec);
    } catch (const std::exception& e) {
      NODELET_FATAL_STREAM(getName() << ": cannot load the simulated world: " << e.what());
      throw;
    }
  }

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    const auto& q = msg->pose.pose.orientation;
    const auto& p = msg->pose.pose.position;
    const Eigen::Quaterniond R(q.w, q.x, q.y, q.z);
    if (!std::isfinite(p.x + p.y + p.z) || !std::isfinite(R.coeffs().sum()) || std::abs(R.norm() - 1.0) > 1e-3) {
      NODELET_WARN_THROTTLE(5.0, "odometry with a non-finite position or a non-unit quaternion: ignored");
      return;
    }
    odom_ = msg;  // one callback thread: no lock needed
  }

  void onTimer(const ros::TimerEvent&) {
    if (!odom_) {
      NODELET_WARN_THROTTLE(5.0, "no odometry on %s yet: no frames", config_.odom_topic.c_str());
      return;
    }
    const ros::Time now = ros::Time::now();
    if ((now - odom_->header.stamp).toSec() > config_.odom_timeout_s) {
      NODELET_WARN_THROTTLE(5.0, "odometry older than %.2f s: no frames", config_.odom_timeout_s);
      return;
    }
    const auto& p = odom_->pose.pose.position;
    const auto& q = odom_->pose.pose.orientation;
    Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();
    T_W_B.translation() = Eigen::Vector3d(p.x, p.y, p.z);
    T_W_B.linear() = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
    const auto t0 = std::chrono::steady_clock::now();
    const SensorFrame frame = sensor_->scan(T_W_B * config_.T_B_S, *world_);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    cloud_pub_.publish(toCloud(frame, odom_->header.stamp));
    NODELET_DEBUG("frame: %d rays, %d hits, %d no returns, %.2f ms", frame.rays, frame.hits, frame.no_returns, ms);
  }

  sensor_msgs::PointCloud2 toCloud(const SensorFrame& frame, const ros::Time& stamp) const {
    sensor_msgs::PointCloud2 cloud;
    cloud.header.stamp = stamp;
    cloud.header.frame_id = config_.sensor_frame;
    sensor_msgs::PointCloud2Modifier modifier(cloud);
    modifier.setPointCloud2FieldsByString(1, "xyz");
    modifier.resize(frame.points.size());
    cloud.height = 1;
    cloud.width = static_cast<uint32_t>(frame.points.size());
    cloud.is_dense = true;
    sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
    for (const auto& pt : frame.points) {
      *x = pt.x();
      *y = pt.y();
      *z = pt.z();
      ++x;
      ++y;
      ++z;
    }
    return cloud;
  }

  ros_adapter::OwnCallbackThread callbacks_;
  ros::NodeHandle nh_, pnh_;
  ros_adapter::SensorNodeConfig config_;
  std::unique_ptr<SimulatedWorld> world_;
  std::unique_ptr<DepthSensor> sensor_;
  ros::Publisher cloud_pub_;
  ros::Subscriber odom_sub_;
  ros::Timer timer_;
  nav_msgs::Odometry::ConstPtr odom_;
};

}  // namespace am_planning

PLUGINLIB_EXPORT_CLASS(am_planning::SensorNodelet, nodelet::Nodelet)
