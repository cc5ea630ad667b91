#include "am_planning/ros/robot_params.h"

namespace am_planning::ros_adapter {

void loadRobotConfig(am_mapping::ros_util::ParamLoader& p, RobotConfig& r) {
  p.required("robot/shoulder_offset", r.shoulder_offset);
  p.required("robot/link1_length", r.link1_length);
  p.required("robot/link2_length", r.link2_length);
  p.pointList("robot/body_vertices", r.body_vertices);
  p.fixedVector<2>("robot/joint_min", r.joint_min, true);
  p.fixedVector<2>("robot/joint_max", r.joint_max, true);
  p.required("robot/multirotor_mass", r.multirotor_mass);
  p.required("robot/arm_mass", r.arm_mass);
  const std::string why = r.validate();
  if (!why.empty()) p.reject(p.resolve("robot") + ": " + why);
}

void loadJointNames(am_mapping::ros_util::ParamLoader& p, const ros::NodeHandle& nh, std::vector<std::string>& names) {
  p.optional("joint_names", names);
  if (names.size() != 2 || names[0].empty() || names[1].empty() || names[0] == names[1])
    p.reject(nh.resolveName("joint_names") + " must name 2 distinct joints");
}

}  // namespace am_planning::ros_adapter
