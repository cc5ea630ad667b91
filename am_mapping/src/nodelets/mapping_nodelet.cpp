// Mapping nodelet: thin ROS adapter around the am_mapping core.
// (Foundation stage: publishes the configured map bounds; the map and corridor follow.)
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include "am_mapping/polyhedron.h"
#include "am_mapping/ros/param_loader.h"

namespace am_mapping {

class MappingNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    ros_util::ParamLoader params(pnh, getName());
    params.required("frame_id", frame_id_);
    params.vector3("bounds_min", bounds_min_, true);
    params.vector3("bounds_max", bounds_max_, true);
    if ((bounds_min_.array() >= bounds_max_.array()).any()) params.reject("bounds_min must be < bounds_max per axis");
    params.finish();

    markers_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("occupied_cells", 1, true);
    publishBounds();
  }

  void publishBounds() {
    visualization_msgs::Marker m;
    m.header.frame_id = frame_id_;
    m.header.stamp = ros::Time::now();
    m.ns = "map_bounds";
    m.type = visualization_msgs::Marker::CUBE;
    const Eigen::Vector3d c = 0.5 * (bounds_min_ + bounds_max_);
    const Eigen::Vector3d s = bounds_max_ - bounds_min_;
    m.pose.position.x = c.x();
    m.pose.position.y = c.y();
    m.pose.position.z = c.z();
    m.pose.orientation.w = 1.0;
    m.scale.x = s.x();
    m.scale.y = s.y();
    m.scale.z = s.z();
    m.color.r = 0.2f;
    m.color.g = 0.4f;
    m.color.b = 1.0f;
    m.color.a = 1.0f;
    visualization_msgs::MarkerArray arr;
    arr.markers.push_back(m);
    markers_pub_.publish(arr);
  }

  std::string frame_id_;
  Eigen::Vector3d bounds_min_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d bounds_max_{Eigen::Vector3d::Zero()};
  ros::Publisher markers_pub_;
};

}  // namespace am_mapping

PLUGINLIB_EXPORT_CLASS(am_mapping::MappingNodelet, nodelet::Nodelet)
