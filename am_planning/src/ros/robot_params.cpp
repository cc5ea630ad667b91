#include "am_planning/ros/robot_params.h"

namespace am_planning::ros_adapter {

void loadRobotConfig(am_mapping::ros_util::ParamLoader& p, RobotConfig& r) {
  PitchPitchArm arm;
  p.required("robot/shoulder_offset", arm.shoulder_offset);
  p.required("robot/link1_length", arm.link1_length);
  p.required("robot/link2_length", arm.link2_length);
  p.pointList("robot/body_vertices", r.body_vertices);
  p.fixedVector<2>("robot/joint_min", arm.joint_min, true);
  p.fixedVector<2>("robot/joint_max", arm.joint_max, true);
  const std::string arm_why = arm.validate();
  if (!arm_why.empty()) p.reject(p.resolve("robot") + ": " + arm_why);
  r.arm = pitchPitchChain(arm);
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
