// The reduced NLP of the coupled planner (paper eq. 20 with the equalities eliminated).
//
// Decision vector z = [T (n) | position waypoints (n-1)x3 | yaw waypoints (n-1) |
//                      joint waypoints (n-1)xN | final-configuration parameters p], N = the arm's
//                      joints.
// For a given z the flat outputs are MINCO splines: position minimum-jerk quintic (C^4 at the
// waypoints), yaw and joints minimum-acceleration cubic (C^2), starting exactly at the start
// state and ending at rest. The end configuration [yaw_T, theta_T] = offset + J p is affine in
// p (the free part left by the direction goal), and the body end position is eliminated by the
// kinematics: x(T) = x_ed - Rz(yaw_T) p_ee(theta_T), so the end-effector position goal (and a
// fixed direction) hold exactly at hover. Inequalities are sampled rows; every value and
// gradient here is analytic. ROS-free; Eigen only.
//
// A window of a windowed solve (planner_window.cpp) is the same NLP over a run of consecutive
// segments: it starts from the state the previous window reached and, unless it is the last
// window, ends in a given state (`window_end`, e.g. at rest at a waypoint) instead of at the
// end-effector goal.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "am_mapping/polyhedron.h"
#include "am_planning/model/robot_model.h"
#include "am_planning/planner/planner.h"
#include "am_planning/trajectory/coupled_trajectory.h"
#include "am_planning/trajectory/minco_spline.h"

namespace am_planning {

/// [yaw_T, theta1_T .. thetaN_T] = offset + J p, with box bounds on p.
struct FinalConfigMap {
  Eigen::VectorXd offset;  ///< 1 + N (rad); empty: zero (a window that ends in a given state)
  Eigen::MatrixXd J;       ///< (1 + N) x np
  Eigen::VectorXd p_lower, p_upper;
  int numParams() const { return static_cast<int>(J.cols()); }
  Eigen::VectorXd config(const Eigen::VectorXd& p) const { return offset + J * p; }
};

/// Kinds of sampled rows; values are "<= 0 is feasible".
enum class RowKind { kHull, kVelocity, kAcceleration, kYawRate, kJointRate, kJointLimit };

/// One sample instant: segment and fraction of its duration (0..1; 1 = the segment end).
struct SamplePoint {
  int segment{0};
  double fraction{0.0};
};

struct NlpSetup {
  RobotConfig robot;
  PlannerConfig config;
  StartState start;
  EeGoal goal;
  FinalConfigMap final_map;
  std::vector<am_mapping::Polyhedron> polyhedra;  ///< one per segment
  /// When set, the spline ends in this state (position m, velocity m/s, acceleration m/s^2,
  /// yaw rad, yaw rate rad/s, joints rad, joint rates rad/s) instead of at rest with the end
  /// effector on the goal: final_map must then have no parameters, and there are no terminal
  /// rows. Used by the windows of a windowed solve that do not reach the goal.
  std::optional<StartState> window_end;
  /// m; extra inner margin of the sampled hull rows over config.safety_margin, so the
  /// continuous-time trajectory between samples keeps the required clearance.
  double sample_margin{0.01};
  /// rad, per interior waypoint, the bearing its yaw is drawn to with weight
  /// config.weights.heading (NaN: none there; empty: no heading term). See headingReferences().
  std::vector<double> heading_ref;
};

/// The horizontal bearing (rad) of travel into each of `waypoints` from the one before it (from
/// `start` for the first), continued across the +-pi cut from `start_yaw`; NaN where that step
/// moves less than `min_step_m` horizontally (no direction worth facing).
std::vector<double> headingReferences(const Eigen::Vector3d& start, double start_yaw,
                                      const std::vector<Eigen::Vector3d>& waypoints, double min_step_m = 0.1);

/// Result of a dense check of a trajectory z.
struct DenseCheck {
  double max_violation{0.0};   ///< largest normalised violation (hull m, limits fraction of limit)
  double min_clearance{1e9};   ///< m, smallest hull/sphere slack to the segment's faces
  double path_length{0.0};     ///< m
  std::vector<SamplePoint> worst;  ///< per segment, the worst violating instant (if any)
  int samples{0};  ///< instants whose hull and limits were evaluated (kBounded: a fraction of them)
};

/// How denseCheck visits its samples: every one, or (same result, fewer samples) in groups ruled
/// out by a bound on how fast the checked quantities change (coupled_nlp_dense.cpp).
enum class DenseSampling { kBounded, kEverySample };

class CoupledNlp {
 public:
  explicit CoupledNlp(NlpSetup setup);

  int numSegments() const { return n_; }
  int numVariables() const { return nz_; }
  const NlpSetup& setup() const { return setup_; }
  // Indices into z.
  int idxT(int i) const { return i; }
  int idxPos(int j, int d) const { return n_ + 3 * j + d; }
  int idxYaw(int j) const { return n_ + 3 * (n_ - 1) + j; }
  int idxJoint(int j, int d) const { return n_ + 4 * (n_ - 1) + nj_ * j + d; }
  int idxParam(int m) const { return n_ + (4 + nj_) * (n_ - 1) + m; }
  int numJoints() const { return nj_; }

  /// Builds the splines for z (cached: repeated calls with the same z are free).
  void update(const Eigen::VectorXd& z, bool with_gradient);

  /// Weighted cost (20a) and gradient; the unweighted terms go to the optional outputs.
  double cost(const Eigen::VectorXd& z, Eigen::VectorXd* grad, double* c_x = nullptr, double* c_psi = nullptr,
              double* c_theta = nullptr);

  /// Limit rows at every sample, after the hull/sphere rows: 6 velocity, 6 acceleration,
  /// 2 yaw rate, 2N joint rate, 2N joint limit (pairs: +value, -value).
  int limitRows() const { return 2 * (7 + 2 * nj_); }
  static constexpr int kMaxLimitRows = 2 * (7 + 2 * kMaxJoints);
  /// Number of rows evaluated at one sample (hull or sphere rows first, then limits).
  int rowsPerSample(int segment) const;
  RowKind rowKind(int segment, int local_row) const;
  /// Every row at one sample: values (normalised, <= 0 feasible) and optionally d/dz.
  /// With `rows`, jac holds only those rows (in that order): the solver needs gradients of
  /// the screened rows only, and skipping the others is most of the evaluation time.
  void sampleRows(const Eigen::VectorXd& z, const SamplePoint& sp, Eigen::VectorXd* values,
                  Eigen::MatrixXd* jac, const std::vector<int>* rows = nullptr);
  /// Terminal rows (direction range (21)); empty for other modes.
  int numTerminalRows() const;
  void terminalRows(const Eigen::VectorXd& z, Eigen::VectorXd* values, Eigen::MatrixXd* jac) const;

  /// Checks the continuous trajectory every dt (s) including t = T; with segments >= 0 only
  /// its first `segments` segments (a window's kept part).
  DenseCheck denseCheck(const Eigen::VectorXd& z, double dt, int segments = -1,
                        DenseSampling sampling = DenseSampling::kBounded);

  CoupledTrajectory trajectory(const Eigen::VectorXd& z);
  /// The body end position x(T) and end configuration for z.
  Eigen::Vector3d endPosition(const Eigen::VectorXd& z, Eigen::Matrix<double, 3, Eigen::Dynamic>* dp = nullptr) const;

 private:
  struct ChannelEval {
    Eigen::VectorXd value;  // dim
    Eigen::MatrixXd jac;    // dim x nz
  };
  /// The heading term of cost() (weight > 0), its gradient added to *grad when given.
  double headingCost(const Eigen::VectorXd& z, double weight, Eigen::VectorXd* grad) const;
  void channel(const MincoSpline& sp, int which, int seg, double frac, int derivative, bool grad,
               ChannelEval* out) const;
  // The steps of sampleRows (coupled_nlp.cpp), on the state of one sample.
  struct SampleState;
  void envelopeRowValues(bool grad, SampleState* s, Eigen::VectorXd* values) const;
  void limitRowValues(SampleState* s, Eigen::VectorXd* values) const;
  static void limitGradientSources(SampleState* s);
  void rowGradients(const SampleState& s, const std::vector<int>* rows, Eigen::MatrixXd* jac);

  NlpSetup setup_;
  int n_, nj_, np_, nz_;
  JointVector joint_min_, joint_max_;  ///< rad, the arm's position limits
  int s_pos_, s_yaw_, s_joint_;
  MincoSpline pos_, yaw_, joint_;
  // sampleRows' work buffers (kept to avoid allocations per sample and evaluation).
  ChannelEval ce_[7];
  std::vector<Eigen::Vector3d> verts_;
  std::vector<PointJointJacobian> dverts_;
  std::vector<Eigen::MatrixXd> jw_;
  std::vector<char> jw_ok_;
  Eigen::VectorXd cached_z_;
  bool cached_grad_{false};
  // d tail value / d p for each channel (dim x np).
  Eigen::MatrixXd dtail_pos_, dtail_yaw_, dtail_joint_;
};

}  // namespace am_planning
