#include "am_planning/io/urdf_chain.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>
#include <vector>

namespace am_planning::io {

namespace {

/// Collects what urdfdom reports while it parses (it names the joint or link at fault), instead
/// of letting it print to the console. console_bridge's handler is process-wide: one parse at a time.
class ParseMessages : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/, int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) text_ += (text_.empty() ? "" : "; ") + text;
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

urdf::ModelInterfaceSharedPtr parse(const std::string& xml, std::string* error) {
  static std::mutex parse_mutex;
  const std::lock_guard<std::mutex> lock(parse_mutex);
  ParseMessages messages;
  console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
  console_bridge::useOutputHandler(&messages);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  console_bridge::useOutputHandler(previous);
  if (!model) *error = "the URDF does not parse: " + (messages.text().empty() ? std::string("no reason given") : messages.text());
  return model;
}

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return T;
}

const char* typeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "of unknown type";
  }
}

/// The joints from base_link down to tip_link, base first; empty with *error set on a refusal.
std::vector<urdf::JointConstSharedPtr> jointsOnChain(const urdf::ModelInterface& model, const std::string& base_link,
                                                     const std::string& tip_link, std::string* error) {
  for (const std::string& name : {base_link, tip_link})
    if (!model.getLink(name)) {
      *error = "the URDF has no link '" + name + "'";
      return {};
    }
  std::vector<urdf::JointConstSharedPtr> chain;
  for (urdf::LinkConstSharedPtr link = model.getLink(tip_link); link->name != base_link;) {
    if (!link->parent_joint) {
      *error = "link '" + tip_link + "' does not hang below link '" + base_link + "' (its root is '" + link->name + "')";
      return {};
    }
    chain.insert(chain.begin(), link->parent_joint);
    link = model.getLink(link->parent_joint->parent_link_name);
  }
  return chain;
}

/// Appends one joint of the chain to *chain (T_acc: the fixed transforms since the last movable
/// joint); false with *error set when the joint is not revolute with limits nor fixed.
bool addJoint(const urdf::Joint& j, ArmChain* chain, Eigen::Isometry3d* T_acc, std::string* error) {
  *T_acc = *T_acc * toIsometry(j.parent_to_joint_origin_transform);
  if (j.type == urdf::Joint::FIXED) return true;
  std::ostringstream why;
  if (j.type != urdf::Joint::REVOLUTE) {
    why << "joint '" << j.name << "' (" << j.parent_link_name << " -> " << j.child_link_name << ") is "
        << typeName(j.type) << ": the arm chain takes revolute joints with limits and fixed joints only";
  } else if (!j.limits) {
    why << "revolute joint '" << j.name << "' has no <limit>";
  } else {
    ChainJoint cj;
    cj.name = j.name;
    cj.T_prev_joint = *T_acc;
    cj.axis = Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z);
    if (cj.axis.norm() > 0.0) cj.axis.normalize();
    cj.lower = j.limits->lower;
    cj.upper = j.limits->upper;
    cj.velocity = j.limits->velocity;
    chain->joints.push_back(cj);
    *T_acc = Eigen::Isometry3d::Identity();
    return true;
  }
  *error = why.str();
  return false;
}

}  // namespace

UrdfChainResult armChainFromUrdf(const std::string& urdf_xml, const std::string& base_link, const std::string& tip_link) {
  UrdfChainResult res;
  const urdf::ModelInterfaceSharedPtr model = parse(urdf_xml, &res.error);
  if (!model) return res;
  const std::vector<urdf::JointConstSharedPtr> joints = jointsOnChain(*model, base_link, tip_link, &res.error);
  if (!res.error.empty()) return res;
  res.chain.base_link = base_link;
  res.chain.tip_link = tip_link;
  Eigen::Isometry3d T_acc = Eigen::Isometry3d::Identity();
  for (const auto& j : joints)
    if (!addJoint(*j, &res.chain, &T_acc, &res.error)) return res;
  res.chain.T_last_tip = T_acc;
  res.error = res.chain.validate();
  return res;
}

UrdfChainResult armChainFromUrdfFile(const std::string& path, const std::string& base_link, const std::string& tip_link) {
  std::ifstream in(path);
  if (!in) {
    UrdfChainResult res;
    res.error = "cannot read the URDF file '" + path + "'";
    return res;
  }
  std::stringstream text;
  text << in.rdbuf();
  return armChainFromUrdf(text.str(), base_link, tip_link);
}

}  // namespace am_planning::io
