// The end configuration of an N-joint arm by numeric search (issue 22): at hover the body's
// attitude is its yaw alone, so the end-effector position goal fixes the body position,
// x(T) = x_ed - Rz(yaw) p_tip(q), and what is left is the approach direction over (yaw, q):
// fixed (a = a_ed, as two rows orthogonal to a_ed plus a . a_ed > 0), a per-component range, or
// none. The redundancy left goes to a comfortable configuration: the joints near the middle of
// their limits, the yaw near a hint (e.g. the start yaw). NLopt SLSQP from seeded restarts;
// every result is checked against the limits and the direction afterwards. ROS-free.
#pragma once

#include <Eigen/Core>
#include <string>

#include "am_planning/model/arm_chain.h"
#include "am_planning/model/plan_request.h"

namespace am_planning {

struct EndConfigSearchConfig {
  int restarts{24};             ///< seeded starts (the first: the joint reference at the yaw hint)
  /// rad, the comfortable configuration the joints are drawn to (one entry per joint, each
  /// within its limits); empty: the middle of every joint's limits. The planner also tries the
  /// start joints, so that a pose like the one the robot flies with is found where it fits.
  Eigen::VectorXd joint_reference;
  unsigned seed{1};             ///< of the restarts after the first
  double direction_tol{1e-7};   ///< fixed: |a - a_ed| accepted; range: excess over a bound accepted
  double yaw_weight{0.1};       ///< 1/rad^2, of (yaw - hint)^2 against the joints' comfort term
  int max_evaluations{400};     ///< per restart
  /// Empty when valid, else the reason.
  std::string validate() const;
};

struct EndConfigResult {
  bool found{false};
  double yaw{0.0};                                        ///< rad
  Eigen::VectorXd joints;                                 ///< rad, dof() entries
  Eigen::Vector3d body_position{Eigen::Vector3d::Zero()}; ///< m, x(T) that puts the end effector on the goal
  double direction_error{0.0};  ///< fixed: |a - a_ed|; range: largest excess over a bound; none: 0
  double comfort_cost{0.0};     ///< the objective at the result
  int evaluations{0};           ///< over all restarts
  std::string reason;           ///< why nothing was found (empty when found)
};

/// The most comfortable hover configuration that puts the end effector on `goal`.
EndConfigResult searchEndConfiguration(const ArmChain& chain, const EeGoal& goal, double yaw_hint,
                                       const EndConfigSearchConfig& cfg = {});

}  // namespace am_planning
