// The arm chain from a URDF (issue 22, step 1): the shipped 2-DoF arm read from its URDF (and
// robot.yaml's, built by pitchPitchChain) has the kinematics of the pitch-pitch closed form and
// is recognised as that form; the Jacobians are those of the points;
// chains of other lengths read; every refused URDF names the joint or link at fault.
#include <gtest/gtest.h>

#include <optional>
#include <random>
#include <string>

#include "am_planning/io/urdf_chain.h"
#include "am_planning/model/robot_model.h"

using namespace am_planning;

namespace {

std::string link(const std::string& name) { return "<link name=\"" + name + "\"/>"; }

std::string joint(const std::string& name, const std::string& type, const std::string& parent, const std::string& child,
                  const std::string& xyz, const std::string& rpy = "0 0 0", const std::string& axis = "0 1 0",
                  const std::string& limit = "<limit lower=\"-1.5\" upper=\"1.5\" velocity=\"1.0\" effort=\"1\"/>") {
  std::string j = "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" +
                  child + "\"/><origin xyz=\"" + xyz + "\" rpy=\"" + rpy + "\"/>";
  if (type != "fixed") j += "<axis xyz=\"" + axis + "\"/>" + limit;
  return j + "</joint>";
}

std::string robot(const std::string& body) { return "<robot name=\"test\">" + body + "</robot>"; }

/// The shipped arm as config/robot.urdf has it: a fixed mount
/// at the shoulder offset below the body, two pitch joints about +y (positive towards body -z),
/// the end effector fixed at link 2's end; rotor links off the chain.
std::string shippedArm(const PitchPitchArm& r) {
  const std::string d0 = std::to_string(-r.shoulder_offset), d1 = std::to_string(r.link1_length),
                    d2 = std::to_string(r.link2_length);
  return robot(link("base_link") + link("rotor_0") + joint("rotor_0_joint", "fixed", "base_link", "rotor_0", "0.345 0 0") +
               link("shoulder_mount") + joint("shoulder_mount_joint", "fixed", "base_link", "shoulder_mount", "0 0 " + d0) +
               link("shoulder_link") +
               joint("joint1", "revolute", "shoulder_mount", "shoulder_link", "0 0 0", "0 0 0", "0 1 0",
                     "<limit lower=\"0.4\" upper=\"3.14\" velocity=\"0.2\" effort=\"0\"/>") +
               link("elbow_link") +
               joint("joint2", "revolute", "shoulder_link", "elbow_link", d1 + " 0 0", "0 0 0", "0 1 0",
                     "<limit lower=\"-1.0\" upper=\"1.57\" velocity=\"0.2\" effort=\"0\"/>") +
               link("end_effector") + joint("end_effector_joint", "fixed", "elbow_link", "end_effector", d2 + " 0 0"));
}

/// A 3-DoF arm: a yaw joint under the body, then a pitch-pitch pair, the tip offset by a fixed
/// joint with a rotation (rpy) so that origins and axes compose through fixed frames.
std::string threeDofArm() {
  return robot(link("base_link") + link("mount") + link("l1") + link("l2") + link("l3") + link("tool") +
               joint("mount_joint", "fixed", "base_link", "mount", "0.05 0 -0.08", "0 0 0.3") +
               joint("yaw", "revolute", "mount", "l1", "0 0 -0.03", "0 0 0", "0 0 1") +
               joint("pitch1", "revolute", "l1", "l2", "0 0 -0.05", "0.1 0 0", "0 1 0") +
               joint("pitch2", "revolute", "l2", "l3", "0.2 0 0", "0 0 0", "0 1 0") +
               joint("tool_joint", "fixed", "l3", "tool", "0.15 0 0", "0 0.2 0"));
}

}  // namespace

/// The pitch-pitch arm's closed form (REFERENCE.md §2): the joint origins, the end effector and
/// the approach direction u2, angles from body +x towards body -z.
struct ClosedForm {
  Eigen::Vector3d shoulder, elbow, end_effector, approach;
};
ClosedForm closedForm(const PitchPitchArm& r, const Eigen::Vector2d& q) {
  const Eigen::Vector3d u1(std::cos(q(0)), 0.0, -std::sin(q(0)));
  const Eigen::Vector3d u2(std::cos(q(0) + q(1)), 0.0, -std::sin(q(0) + q(1)));
  ClosedForm k;
  k.shoulder = Eigen::Vector3d(0.0, 0.0, -r.shoulder_offset);
  k.elbow = k.shoulder + r.link1_length * u1;
  k.end_effector = k.elbow + r.link2_length * u2;
  k.approach = u2;
  return k;
}

TEST(UrdfChain, TheShippedArmHasTheClosedFormKinematics) {
  const PitchPitchArm r;
  const io::UrdfChainResult res = io::armChainFromUrdf(shippedArm(r), "base_link", "end_effector");
  ASSERT_TRUE(res.ok()) << res.error;
  const ArmChain& chain = res.chain;
  ASSERT_EQ(chain.dof(), 2);
  EXPECT_EQ(chain.joints[0].name, "joint1");
  EXPECT_DOUBLE_EQ(chain.joints[0].lower, r.joint_min(0));
  EXPECT_DOUBLE_EQ(chain.joints[1].upper, r.joint_max(1));
  EXPECT_DOUBLE_EQ(chain.joints[1].velocity, 0.2);
  const ArmChain built = pitchPitchChain(r);  // robot.yaml's arm, as the planner builds it
  std::mt19937 rng(3);
  for (int k = 0; k < 50; ++k) {
    Eigen::Vector2d q;
    for (int i = 0; i < 2; ++i) q(i) = std::uniform_real_distribution<double>(r.joint_min(i), r.joint_max(i))(rng);
    const ClosedForm closed = closedForm(r, q);
    for (const ChainPoints& p : {chain.evaluate(q), built.evaluate(q)}) {
      ASSERT_EQ(p.points.size(), 3u);
      EXPECT_LT((p.points[0] - closed.shoulder).norm(), 1e-12);
      EXPECT_LT((p.points[1] - closed.elbow).norm(), 1e-12);
      EXPECT_LT((p.points[2] - closed.end_effector).norm(), 1e-12);
      EXPECT_LT((p.approach - closed.approach).norm(), 1e-12);  // the end-effector link's +x
    }
  }
}

TEST(UrdfChain, JacobiansAreThoseOfThePoints) {
  const io::UrdfChainResult res = io::armChainFromUrdf(threeDofArm(), "base_link", "tool");
  ASSERT_TRUE(res.ok()) << res.error;
  ASSERT_EQ(res.chain.dof(), 3);
  const Eigen::Vector3d q(0.4, -0.7, 1.1);
  const ChainPoints p = res.chain.evaluate(q, true);
  ASSERT_EQ(p.points.size(), 4u);
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d qp = q, qm = q;
    qp(i) += h;
    qm(i) -= h;
    const ChainPoints a = res.chain.evaluate(qp), b = res.chain.evaluate(qm);
    for (size_t k = 0; k < p.points.size(); ++k)
      EXPECT_LT((p.points_dq[k].col(i) - (a.points[k] - b.points[k]) / (2 * h)).norm(), 1e-8) << "point " << k << " joint " << i;
    EXPECT_LT((p.approach_dq.col(i) - (a.approach - b.approach) / (2 * h)).norm(), 1e-8) << "joint " << i;
  }
  // The first joint's origin is the folded fixed mount plus its own origin (the mount's yaw
  // does not move a point on its axis); no point moves with the joints after it.
  EXPECT_LT((p.points[0] - Eigen::Vector3d(0.05, 0.0, -0.11)).norm(), 1e-12);
  EXPECT_TRUE(p.points_dq[1].col(1).isZero() && p.points_dq[1].col(2).isZero());
  EXPECT_THROW(res.chain.evaluate(Eigen::Vector2d(0.0, 0.0)), std::invalid_argument);
}

TEST(UrdfChain, AChainWithoutJointsIsTheFixedTip) {
  const std::string urdf = robot(link("base_link") + link("tool") + joint("t", "fixed", "base_link", "tool", "0.1 0 -0.2"));
  const io::UrdfChainResult res = io::armChainFromUrdf(urdf, "base_link", "tool");
  ASSERT_TRUE(res.ok()) << res.error;
  EXPECT_EQ(res.chain.dof(), 0);
  EXPECT_LT((res.chain.evaluate(Eigen::VectorXd(0)).points.back() - Eigen::Vector3d(0.1, 0.0, -0.2)).norm(), 1e-12);
}

TEST(UrdfChain, RefusedUrdfsNameTheJointOrLink) {
  const std::string base = link("base_link") + link("l1") + link("tool");
  const std::string tip = joint("tool_joint", "fixed", "l1", "tool", "0.2 0 0");
  auto refusal = [&](const std::string& body, const std::string& tip_link = "tool") {
    const io::UrdfChainResult res = io::armChainFromUrdf(robot(body), "base_link", tip_link);
    EXPECT_FALSE(res.ok());
    return res.error;
  };
  {
    const std::string e = refusal(base + joint("slide", "prismatic", "base_link", "l1", "0 0 0") + tip);
    EXPECT_NE(e.find("joint 'slide'"), std::string::npos) << e;
    EXPECT_NE(e.find("prismatic"), std::string::npos) << e;
  }
  {
    const std::string e = refusal(base + joint("spin", "continuous", "base_link", "l1", "0 0 0", "0 0 0", "0 1 0", "") + tip);
    EXPECT_NE(e.find("joint 'spin'"), std::string::npos) << e;
    EXPECT_NE(e.find("continuous"), std::string::npos) << e;
  }
  {
    const std::string e = refusal(base + joint("float", "floating", "base_link", "l1", "0 0 0", "0 0 0", "0 1 0", "") + tip);
    EXPECT_NE(e.find("joint 'float'"), std::string::npos) << e;
  }
  {  // urdfdom itself refuses a revolute joint without <limit>; its message names the joint
    const std::string e = refusal(base + joint("elbow", "revolute", "base_link", "l1", "0 0 0", "0 0 0", "0 1 0", "") + tip);
    EXPECT_NE(e.find("elbow"), std::string::npos) << e;
  }
  {
    const std::string e = refusal(base + joint("elbow", "revolute", "base_link", "l1", "0 0 0") + tip, "gripper");
    EXPECT_NE(e.find("no link 'gripper'"), std::string::npos) << e;
  }
  {  // a tip on a branch that does not pass through the base link
    const std::string e = io::armChainFromUrdf(robot(base + joint("elbow", "revolute", "base_link", "l1", "0 0 0") + tip), "l1",
                                               "base_link").error;
    EXPECT_NE(e.find("does not hang below link 'l1'"), std::string::npos) << e;
  }
  {
    const std::string e = refusal(base + joint("elbow", "revolute", "base_link", "l1", "0 0 0", "0 0 0", "0 1 0",
                                                "<limit lower=\"1\" upper=\"-1\" velocity=\"1\" effort=\"1\"/>") + tip);
    EXPECT_NE(e.find("joint 'elbow'"), std::string::npos) << e;
  }
  EXPECT_NE(refusal("<robot").find("does not parse"), std::string::npos);
  EXPECT_NE(io::armChainFromUrdfFile("/nonexistent/arm.urdf", "base_link", "tool").error.find("cannot read"), std::string::npos);
}

/// The chain has the pitch-pitch form with `want`'s geometry and limits.
void expectPitchPitch(const ArmChain& chain, const PitchPitchArm& want) {
  std::string why;
  const std::optional<PitchPitchArm> arm = asPitchPitch(chain, &why);
  ASSERT_TRUE(arm) << why;
  EXPECT_NEAR(arm->shoulder_offset, want.shoulder_offset, 1e-12);
  EXPECT_NEAR(arm->link1_length, want.link1_length, 1e-12);
  EXPECT_NEAR(arm->link2_length, want.link2_length, 1e-12);
  EXPECT_EQ(arm->joint_min, want.joint_min);
  EXPECT_EQ(arm->joint_max, want.joint_max);
}

// The shipped robot's URDF (config/robot.urdf, the arm every part of the stack uses) is the
// paper's arm (REFERENCE.md section 2): the pitch-pitch form with d0 0.09, d1 0.23, d2 0.27 m.
TEST(UrdfChain, TheShippedUrdfIsThePapersArm) {
  const io::UrdfChainResult res =
      io::armChainFromUrdfFile(std::string(AM_CONFIG_DIR) + "/robot.urdf", "base_link", "end_effector");
  ASSERT_TRUE(res.ok()) << res.error;
  expectPitchPitch(res.chain, PitchPitchArm{});  // the defaults are the paper's numbers
}

// The pitch-pitch form (which has the closed-form end configuration) is recognised in a URDF's
// chain; any other chain is not, and the reason names what differs.
TEST(UrdfChain, ThePitchPitchFormIsRecognised) {
  PitchPitchArm r;
  r.shoulder_offset = 0.11;
  r.link1_length = 0.25;
  r.link2_length = 0.2;
  const io::UrdfChainResult res = io::armChainFromUrdf(shippedArm(r), "base_link", "end_effector");
  ASSERT_TRUE(res.ok()) << res.error;
  expectPitchPitch(res.chain, r);
  std::string why;
  const io::UrdfChainResult three = io::armChainFromUrdf(threeDofArm(), "base_link", "tool");
  ASSERT_TRUE(three.ok()) << three.error;
  EXPECT_FALSE(asPitchPitch(three.chain, &why));
  EXPECT_NE(why.find("3 movable joints"), std::string::npos) << why;
  ArmChain rolled = res.chain;
  rolled.joints[1].axis = Eigen::Vector3d::UnitX();
  EXPECT_FALSE(asPitchPitch(rolled, &why));
  EXPECT_NE(why.find("must both turn about +y"), std::string::npos) << why;
  ArmChain offset = res.chain;
  offset.T_last_tip.translation().y() = 0.02;
  EXPECT_FALSE(asPitchPitch(offset, &why));
  EXPECT_NE(why.find("link 'end_effector'"), std::string::npos) << why;
}
