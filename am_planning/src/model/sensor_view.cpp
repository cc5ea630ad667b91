// SensorView: is a point in a sensor's field of view (see sensor_view.h).
#include "am_planning/model/sensor_view.h"

#include <sstream>

namespace am_planning {

std::string SensorView::validate() const {
  std::ostringstream why;
  if (!(h_fov_rad > 0.0 && h_fov_rad <= 2.0 * M_PI + 1e-9))
    why << "view h_fov_rad must be in (0, 2 pi] rad (got " << h_fov_rad << "); ";
  if (!(v_min_rad >= -0.5 * M_PI - 1e-9 && v_min_rad < v_max_rad && v_max_rad <= 0.5 * M_PI + 1e-9))
    why << "view v_min_rad < v_max_rad must lie in [-pi/2, pi/2] rad (got " << v_min_rad << ", " << v_max_rad << "); ";
  if (!(min_range_m >= 0.0 && min_range_m < max_range_m))
    why << "view 0 <= min_range_m < max_range_m (got " << min_range_m << ", " << max_range_m << "); ";
  if (!T_B_S.matrix().allFinite()) why << "view T_B_S must be finite; ";
  return why.str();
}

bool SensorView::sees(const Eigen::Vector3d& p_W, const Eigen::Vector3d& position, double yaw) const {
  const Eigen::Vector3d p_B = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()) * (p_W - position);
  const Eigen::Vector3d p = T_B_S.inverse() * p_B;
  const double range = p.norm();
  if (range < min_range_m || range > max_range_m) return false;
  if (rectilinear) {
    if (p.x() <= 0.0) return false;
    const double h = std::atan2(p.y(), p.x()), v = std::atan2(p.z(), p.x());
    return std::abs(h) <= 0.5 * h_fov_rad && v >= v_min_rad && v <= v_max_rad;
  }
  const double az = std::atan2(p.y(), p.x()), el = std::atan2(p.z(), std::hypot(p.x(), p.y()));
  return std::abs(az) <= 0.5 * h_fov_rad && el >= v_min_rad && el <= v_max_rad;
}

SensorView SensorView::narrowed(double margin) const {
  SensorView v = *this;
  if (v.h_fov_rad < 2.0 * M_PI - 1e-9) v.h_fov_rad -= 2.0 * margin;
  if (v.v_min_rad > -0.5 * M_PI + 1e-9) v.v_min_rad += margin;
  if (v.v_max_rad < 0.5 * M_PI - 1e-9) v.v_max_rad -= margin;
  return v;
}

bool SensorView::turnToSee(const Eigen::Vector3d& p_W, const Eigen::Vector3d& position, double yaw,
                           double* turn) const {
  const double step = 5.0 * M_PI / 180.0;
  for (int k = 0; k <= 36; ++k)
    for (const double sign : {1.0, -1.0}) {
      if (!sees(p_W, position, yaw + sign * k * step)) continue;
      *turn = sign * k * step;
      return true;
    }
  return false;
}

}  // namespace am_planning
