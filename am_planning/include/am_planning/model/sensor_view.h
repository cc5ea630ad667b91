// What an onboard depth sensor can see: its mount and field of view (issue 18), for planners
// that turn the robot to bring unseen space into view. Geometry only (occlusion is the map's
// business). ROS-free; Eigen only. Units: metres, radians.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <string>

namespace am_planning {

/// Where a sensor looks. The default sees every direction at every range.
struct SensorView {
  Eigen::Isometry3d T_B_S{Eigen::Isometry3d::Identity()};  ///< sensor pose in the body frame (x forward)
  /// true: a rectilinear image about the sensor's x axis (a depth camera: horizontal and
  /// vertical angles atan(y/x), atan(z/x)); false: azimuth x elevation (a lidar)
  bool rectilinear{false};
  double h_fov_rad{2.0 * M_PI};  ///< rad, full horizontal field (camera) or azimuth span about x (lidar)
  double v_min_rad{-0.5 * M_PI};  ///< rad, lowest vertical angle (camera: -v_fov / 2)
  double v_max_rad{0.5 * M_PI};   ///< rad, highest vertical angle (camera: +v_fov / 2)
  double min_range_m{0.0};        ///< m
  double max_range_m{1e9};        ///< m
  /// True when world point p_W lies in the view with the body level at `position`, yawed `yaw` (rad).
  bool sees(const Eigen::Vector3d& p_W, const Eigen::Vector3d& position, double yaw) const;
  /// True for the default: every direction at every range.
  bool allRound() const { return !rectilinear && h_fov_rad >= 2.0 * M_PI - 1e-9 && v_min_rad <= -0.5 * M_PI + 1e-9 &&
                                 v_max_rad >= 0.5 * M_PI - 1e-9 && min_range_m <= 0.0; }
  std::string validate() const;  ///< empty when valid, else the reason naming the field
  /// This view less `margin` (rad) at each edge that is an edge (not all round, not a pole).
  SensorView narrowed(double margin) const;
  /// The smallest turn (rad; 0, then 5 deg steps either way up to half a turn) from `yaw` that
  /// brings p_W into view from `position`; false when no yaw does (below a camera's view, say).
  bool turnToSee(const Eigen::Vector3d& p_W, const Eigen::Vector3d& position, double yaw, double* turn) const;
};

}  // namespace am_planning
