// Bounds on how fast a coupled trajectory can change around one instant: the rates the limits
// check and the speed of any point of the robot hull. The dense check of the NLP and the audit
// use them to rule out whole groups of samples from one sample in their middle (the result
// stays that of visiting every sample). ROS-free; Eigen only. Units: m, rad, s.
#pragma once

#include <Eigen/Core>

#include "am_planning/model/robot_model.h"

namespace am_planning {

/// One scalar polynomial in local time: c[k * stride] multiplies tau^k.
struct PolynomialView {
  const double* c{nullptr};
  int num_coeffs{0};
  int stride{1};
  /// The k-th derivative at tau (Horner; inline: the dense check and the audit call it per
  /// coefficient row and sample).
  double derivative(double tau, int k) const {
    double v = 0.0;
    for (int j = num_coeffs - 1; j >= k; --j) {
      double f = 1.0;
      for (int m = 0; m < k; ++m) f *= static_cast<double>(j - m);
      v = v * tau + f * c[j * stride];
    }
    return v;
  }
};

/// The polynomials of one segment of the coupled trajectory (position x, y, z; yaw; joints).
struct SegmentPolynomials {
  PolynomialView position[3];
  PolynomialView yaw;
  PolynomialView joints[kMaxJoints];
  int num_joints{0};  ///< the arm's dof(): joints[0 .. num_joints - 1] are set
};

/// Everything bounded over the instants within `half_width` (s) of one instant.
struct MotionBound {
  /// False where the attitude rate has no bound (thrust near zero or pointing down): the
  /// instants must then be checked one by one.
  bool bounded{false};
  Eigen::Vector3d speed_max{Eigen::Vector3d::Zero()};  ///< m/s, largest |v| per axis
  Eigen::Vector3d accel_max{Eigen::Vector3d::Zero()};  ///< m/s^2, largest |a| per axis
  double yaw_rate_max{0.0};                            ///< rad/s
  JointVector joint_rate_max;         ///< rad/s
  JointVector joint_low, joint_high;  ///< rad
  /// m/s, fastest any point of the robot hull (body vertices, joints, end effector) moves in
  /// the world: |x'| + |R'| r_hull + reach * sum |theta_i'|, with |R'| from the flatness map
  /// (thrust axis z = n / |n|, n = a + g e3: |z'| <= |jerk| / |n|; y = w / |w|,
  /// w = z x (cos yaw, sin yaw, 0): |y'| <= (|z'| + |yaw'|) / |w| with |w| >= n_z / |n|;
  /// x = y x z: |x'| <= |y'| + |z'|; |R' v| <= |v| sqrt(|x'|^2 + |y'|^2 + |z'|^2)).
  double hull_speed{0.0};
  /// m/s, fastest the CoM moves (the sphere envelope's centre).
  double com_speed{0.0};
};

/// Largest distance (m) of a hull point from the CoM and the arm's reach (m) from its first
/// joint, whatever the attitude and joints: bounds from the chain's link lengths (the sum of
/// its origin offsets, by the triangle inequality).
double hullRadius(const RobotConfig& robot);
double armReach(const RobotConfig& robot);

/// The bound over |t - tau| <= half_width of one segment (tau in its local time). Each
/// polynomial is expanded exactly about tau and bounded term by term.
MotionBound boundMotion(const SegmentPolynomials& seg, double tau, double half_width, double hull_radius,
                        double arm_reach);

}  // namespace am_planning
