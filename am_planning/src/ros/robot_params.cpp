#include "am_planning/ros/robot_params.h"

#include <ros/param.h>

#include <set>

#include "am_planning/io/urdf_chain.h"

namespace am_planning::ros_adapter {

void loadRobotConfig(am_mapping::ros_util::ParamLoader& p, RobotConfig& r) {
  p.pointList("robot/body_vertices", r.body_vertices);
  p.required("robot/multirotor_mass", r.multirotor_mass);
  p.required("robot/arm_mass", r.arm_mass);
  // The arm is the URDF's chain (issue 22): the same robot_description robot_state_publisher
  // and RViz show, so the planner's model cannot drift from them.
  std::string description = "/robot_description", base_link = "base_link", tip_link = "end_effector";
  p.optional("robot/description_param", description);
  p.optional("robot/base_link", base_link);
  p.optional("robot/tip_link", tip_link);
  std::string xml;
  if (!ros::param::get(description, xml) || xml.empty()) {
    p.reject(description + " is not set: the arm comes from the robot's URDF (am_bringup/launch/robot_description.launch)");
    return;
  }
  const io::UrdfChainResult chain = io::armChainFromUrdf(xml, base_link, tip_link);
  if (!chain.ok()) {
    p.reject(description + ": " + chain.error);
    return;
  }
  r.arm = chain.chain;
  // The approach direction: the end-effector link's +x unless robot/approach_axis names another.
  p.vector3("robot/approach_axis", r.arm.approach_axis, false);
  const std::string why = r.validate();
  if (!why.empty()) p.reject(p.resolve("robot") + ": " + why);
}

void loadJointNames(am_mapping::ros_util::ParamLoader& p, const ros::NodeHandle& nh, int dof,
                    std::vector<std::string>& names) {
  p.optional("joint_names", names);
  const std::set<std::string> distinct(names.begin(), names.end());
  if (static_cast<int>(names.size()) != dof || static_cast<int>(distinct.size()) != dof || distinct.count(""))
    p.reject(nh.resolveName("joint_names") + " must name " + std::to_string(dof) +
             " distinct joints, one per joint of the arm (got " + std::to_string(names.size()) + ")");
}

void loadJointVector(am_mapping::ros_util::ParamLoader& p, const ros::NodeHandle& nh, const std::string& name, int dof,
                     JointVector& out, bool is_required) {
  std::vector<double> v;
  if (is_required) p.required(name, v);
  else p.optional(name, v);
  if (!nh.hasParam(name)) return;  // reported by required(), or the default kept
  if (static_cast<int>(v.size()) != dof) {
    p.reject(nh.resolveName(name) + " must be a list of " + std::to_string(dof) + " numbers, one per joint of the arm (got " +
             std::to_string(v.size()) + ")");
    return;
  }
  out.resize(dof);
  for (int j = 0; j < dof; ++j) out(j) = v[static_cast<size_t>(j)];
}

}  // namespace am_planning::ros_adapter
