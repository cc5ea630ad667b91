#include "am_planning/trajectory/coupled_trajectory.h"

namespace am_planning {

CoupledState CoupledTrajectory::sample(const RobotConfig& robot, double t) const {
  CoupledState s;
  s.t = t;
  s.position = position.evaluate(t, 0);
  s.velocity = position.evaluate(t, 1);
  s.acceleration = position.evaluate(t, 2);
  s.jerk = position.evaluate(t, 3);
  s.yaw = yaw.evaluate(t, 0)(0);
  s.yaw_rate = yaw.evaluate(t, 1)(0);
  s.joints = joints.evaluate(t, 0);
  s.joint_rates = joints.evaluate(t, 1);
  s.R_W_B = attitudeFromFlatOutputs(s.acceleration, s.yaw);
  thread_local ChainPoints arm;  // reused: the audit samples every millisecond
  robot.arm.evaluate(s.joints, false, &arm);
  s.ee_position = s.position + s.R_W_B * arm.endEffector();
  s.ee_direction = s.R_W_B * arm.approach;
  return s;
}

}  // namespace am_planning
