// Planning nodelet: thin ROS adapter around the am_planning core.
// (Foundation stage: loads and validates the robot model and draws it; planning follows.)
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include "am_mapping/ros/param_loader.h"
#include "am_planning/robot_model.h"

namespace am_planning {

class PlanningNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    am_mapping::ros_util::ParamLoader params(pnh, getName());
    params.required("frame_id", frame_id_);
    params.required("robot/shoulder_offset", robot_.shoulder_offset);
    params.required("robot/link1_length", robot_.link1_length);
    params.required("robot/link2_length", robot_.link2_length);
    params.reject(robot_.validate());
    params.finish();
    markers_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("robot_markers", 1, true);
    publishArm(Eigen::Vector2d(0.6, -0.9));
  }

  void publishArm(const Eigen::Vector2d& theta) {
    const ArmKinematics arm = armForwardKinematics(robot_, theta);
    visualization_msgs::Marker m;
    m.header.frame_id = frame_id_;
    m.header.stamp = ros::Time::now();
    m.ns = "arm";
    m.type = visualization_msgs::Marker::LINE_STRIP;
    m.pose.orientation.w = 1.0;
    m.scale.x = 0.03;
    m.color.g = 1.0f;
    m.color.a = 1.0f;
    for (const Eigen::Vector3d& p : {Eigen::Vector3d::Zero().eval(), arm.shoulder, arm.elbow, arm.end_effector}) {
      geometry_msgs::Point q;
      q.x = p.x();
      q.y = p.y();
      q.z = p.z();
      m.points.push_back(q);
    }
    visualization_msgs::MarkerArray arr;
    arr.markers.push_back(m);
    markers_pub_.publish(arr);
  }

  std::string frame_id_;
  RobotConfig robot_;
  ros::Publisher markers_pub_;
};

}  // namespace am_planning

PLUGINLIB_EXPORT_CLASS(am_planning::PlanningNodelet, nodelet::Nodelet)
