// The simulated depth camera / lidar (depth_sensor.h): ray directions, ray casting against
// boxes (slab test in each box's own frame) and voxels (a 3-D DDA through the grid), frames.
#include "am_planning/sim/depth_sensor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "am_mapping/occupancy_map.h"

namespace am_planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string fieldError(const std::string& field, double value, const std::string& rule) {
  std::ostringstream os;
  os << field << " = " << value << ": " << rule;
  return os.str();
}

std::vector<Eigen::Vector3d> cameraDirections(const DepthSensorConfig& c) {
  // Rectilinear image: rays through the pixel centres of a W x H image plane at x = 1.
  std::vector<Eigen::Vector3d> dirs;
  dirs.reserve(static_cast<size_t>(c.h_rays) * static_cast<size_t>(c.v_rays));
  const double th = std::tan(0.5 * c.h_fov_rad), tv = std::tan(0.5 * c.v_fov_rad);
  for (int v = 0; v < c.v_rays; ++v) {
    const double z = tv * (1.0 - 2.0 * (v + 0.5) / c.v_rays);
    for (int u = 0; u < c.h_rays; ++u) {
      const double y = th * (1.0 - 2.0 * (u + 0.5) / c.h_rays);
      dirs.push_back(Eigen::Vector3d(1.0, y, z).normalized());
    }
  }
  return dirs;
}

std::vector<Eigen::Vector3d> lidarDirections(const DepthSensorConfig& c) {
  std::vector<Eigen::Vector3d> dirs;
  dirs.reserve(static_cast<size_t>(c.h_rays) * static_cast<size_t>(c.v_rays));
  for (int j = 0; j < c.v_rays; ++j) {
    const double e = c.v_rays == 1 ? 0.5 * (c.v_min_rad + c.v_max_rad)
                                   : c.v_min_rad + (c.v_max_rad - c.v_min_rad) * j / (c.v_rays - 1);
    for (int i = 0; i < c.h_rays; ++i) {
      const double a = -0.5 * c.h_fov_rad + c.h_fov_rad * (i + 0.5) / c.h_rays;
      dirs.emplace_back(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    }
  }
  return dirs;
}

/// The parameter interval [t0, t1] of the ray inside the axis-aligned box [lo, hi]; false
/// when it misses (or the interval lies outside [0, max_range]).
bool clipToAabb(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                double max_range, double* t0, double* t1) {
  double tmin = 0.0, tmax = max_range;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d(i)) < 1e-12) {
      if (o(i) < lo(i) || o(i) > hi(i)) return false;
      continue;
    }
    double a = (lo(i) - o(i)) / d(i), b = (hi(i) - o(i)) / d(i);
    if (a > b) std::swap(a, b);
    tmin = std::max(tmin, a);
    tmax = std::min(tmax, b);
    if (tmin > tmax) return false;
  }
  *t0 = tmin;
  *t1 = tmax;
  return true;
}

}  // namespace

DepthSensorConfig DepthSensorConfig::camera() { return DepthSensorConfig(); }

SensorView DepthSensorConfig::view(const Eigen::Isometry3d& T_B_S) const {
  SensorView v;
  v.T_B_S = T_B_S;
  v.rectilinear = kind == SensorKind::kCamera;
  v.h_fov_rad = std::min(h_fov_rad, 2.0 * M_PI);
  v.v_min_rad = v.rectilinear ? -0.5 * v_fov_rad : v_min_rad;
  v.v_max_rad = v.rectilinear ? 0.5 * v_fov_rad : v_max_rad;
  v.min_range_m = min_range;
  v.max_range_m = max_range;
  return v;
}

DepthSensorConfig DepthSensorConfig::lidar() {
  DepthSensorConfig c;
  c.kind = SensorKind::kLidar;
  c.h_fov_rad = 2.0 * M_PI;
  c.v_min_rad = -7.0 * M_PI / 180.0;
  c.v_max_rad = 52.0 * M_PI / 180.0;
  c.h_rays = 360;
  c.v_rays = 16;
  c.min_range = 0.1;
  c.max_range = 10.0;
  c.rate_hz = 10.0;
  c.no_return_range = 11.0;
  return c;
}

std::string DepthSensorConfig::validate() const {
  const bool camera = kind == SensorKind::kCamera;
  if (camera && !(h_fov_rad > 0.0 && h_fov_rad < M_PI))
    return fieldError("h_fov_rad", h_fov_rad, "a camera's field of view must lie in (0, pi)");
  if (camera && !(v_fov_rad > 0.0 && v_fov_rad < M_PI))
    return fieldError("v_fov_rad", v_fov_rad, "a camera's field of view must lie in (0, pi)");
  if (!camera && !(h_fov_rad > 0.0 && h_fov_rad <= 2.0 * M_PI))
    return fieldError("h_fov_rad", h_fov_rad, "a lidar's azimuth span must lie in (0, 2 pi]");
  if (!camera && !(v_min_rad >= -M_PI / 2 && v_min_rad <= v_max_rad && v_max_rad <= M_PI / 2))
    return fieldError("v_min_rad", v_min_rad, "needs -pi/2 <= v_min_rad <= v_max_rad <= pi/2");
  if (h_rays < 1 || h_rays > 4096) return fieldError("h_rays", h_rays, "must lie in 1..4096");
  if (v_rays < 1 || v_rays > 4096) return fieldError("v_rays", v_rays, "must lie in 1..4096");
  if (static_cast<double>(h_rays) * v_rays > 1e6) return fieldError("h_rays * v_rays", h_rays * v_rays, "at most 1e6 rays");
  if (!(min_range >= 0.0 && std::isfinite(min_range))) return fieldError("min_range", min_range, "must be >= 0");
  if (!(max_range > min_range && std::isfinite(max_range)))
    return fieldError("max_range", max_range, "must be finite and > min_range");
  if (!(rate_hz > 0.0 && rate_hz <= 1000.0)) return fieldError("rate_hz", rate_hz, "must lie in (0, 1000]");
  if (!(range_noise_std >= 0.0 && range_noise_std < 1.0))
    return fieldError("range_noise_std", range_noise_std, "must lie in [0, 1) m");
  if (!(no_return_range == 0.0 || (no_return_range > max_range && std::isfinite(no_return_range))))
    return fieldError("no_return_range", no_return_range, "must be 0 (off) or finite and > max_range");
  return "";
}

bool sensorKindFromName(const std::string& name, SensorKind* kind) {
  if (name == "camera") *kind = SensorKind::kCamera;
  else if (name == "lidar") *kind = SensorKind::kLidar;
  else return false;
  return true;
}

SimulatedWorld::SimulatedWorld(std::vector<am_mapping::BoxObstacle> boxes,
                               std::shared_ptr<const am_mapping::VoxelGrid> voxels)
    : boxes_(std::move(boxes)), voxels_(std::move(voxels)) {
  for (const auto& b : boxes_) {
    Box f;
    f.centre = 0.5 * (b.min + b.max);
    f.half = 0.5 * (b.max - b.min);
    f.c = std::cos(b.yaw);
    f.s = std::sin(b.yaw);
    f.radius = f.half.norm();
    frames_.push_back(f);
  }
  if (voxels_ && voxels_->countBlocked() == 0) voxels_.reset();
}

SimulatedWorld SimulatedWorld::fromSpec(const am_mapping::MapSpec& spec) {
  std::shared_ptr<const am_mapping::VoxelGrid> voxels;
  if (!spec.octomap_file.empty()) {
    // The .bt's occupied cells only: boxes are cast exactly, never through their voxels.
    am_mapping::MapSpec bt_only = spec;
    bt_only.boxes.clear();
    bt_only.unknown_occupied = false;
    voxels = am_mapping::OccupancyMap::fromSpec(bt_only)->occupancyGrid();
  }
  return SimulatedWorld(spec.boxes, voxels);
}

std::vector<int> SimulatedWorld::boxesNear(const Eigen::Vector3d& origin, double range) const {
  std::vector<int> near;
  for (size_t i = 0; i < frames_.size(); ++i)
    if ((frames_[i].centre - origin).norm() - frames_[i].radius <= range) near.push_back(static_cast<int>(i));
  return near;
}

double SimulatedWorld::castRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range) const {
  return castRay(origin, direction, max_range, boxesNear(origin, max_range));
}

double SimulatedWorld::castRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range,
                               const std::vector<int>& candidate_boxes) const {
  double best = kInf;
  for (int i : candidate_boxes) best = std::min(best, castBox(frames_[static_cast<size_t>(i)], origin, direction, max_range));
  if (voxels_) best = std::min(best, castVoxels(origin, direction, std::min(best, max_range)));
  return best;
}

double SimulatedWorld::castBox(const Box& box, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                               double max_range) const {
  // Into the box frame (inverse yaw about its vertical centre axis, as BoxObstacle::contains).
  const Eigen::Vector3d d0 = origin - box.centre;
  const Eigen::Vector3d o(box.c * d0.x() + box.s * d0.y(), -box.s * d0.x() + box.c * d0.y(), d0.z());
  const Eigen::Vector3d d(box.c * direction.x() + box.s * direction.y(), -box.s * direction.x() + box.c * direction.y(),
                          direction.z());
  double t0 = 0.0, t1 = 0.0;
  if (!clipToAabb(o, d, -box.half, box.half, max_range, &t0, &t1)) return kInf;
  return t0;
}

double SimulatedWorld::castVoxels(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range) const {
  // Amanatides-Woo traversal of the cells the ray crosses, from where it enters the grid.
  const am_mapping::VoxelGrid& g = *voxels_;
  const double r = g.resolution;
  const Eigen::Vector3d lo = g.offset.cast<double>() * r;
  const Eigen::Vector3d hi = (g.offset + g.size).cast<double>() * r;
  double t = 0.0, t_end = 0.0;
  if (!std::isfinite(max_range) || !clipToAabb(origin, direction, lo, hi, max_range, &t, &t_end)) return kInf;
  const Eigen::Vector3d entry = origin + t * direction;
  Eigen::Vector3i cell = g.cellAt(entry);
  Eigen::Vector3i step;
  Eigen::Vector3d t_next, t_delta;
  for (int i = 0; i < 3; ++i) {
    cell(i) = std::min(std::max(cell(i), 0), g.size(i) - 1);  // entry on the far face
    if (direction(i) > 0.0) {
      step(i) = 1;
      t_delta(i) = r / direction(i);
      t_next(i) = t + (lo(i) + (cell(i) + 1) * r - entry(i)) / direction(i);
    } else if (direction(i) < 0.0) {
      step(i) = -1;
      t_delta(i) = -r / direction(i);
      t_next(i) = t + (lo(i) + cell(i) * r - entry(i)) / direction(i);
    } else {
      step(i) = 0;
      t_delta(i) = kInf;
      t_next(i) = kInf;
    }
  }
  while (t <= t_end) {
    if (g.cells[static_cast<size_t>(g.index(cell))] != 0) return t;
    int axis = 0;
    if (t_next(1) < t_next(axis)) axis = 1;
    if (t_next(2) < t_next(axis)) axis = 2;
    t = t_next(axis);
    t_next(axis) += t_delta(axis);
    cell(axis) += step(axis);
    if (cell(axis) < 0 || cell(axis) >= g.size(axis)) break;
  }
  return kInf;
}

DepthSensor::DepthSensor(const DepthSensorConfig& config, uint32_t noise_seed)
    : config_(config), rng_(noise_seed), noise_(0.0, 1.0) {
  const std::string why = config_.validate();
  if (!why.empty()) throw std::invalid_argument("sensor: " + why);
  directions_S_ = config_.kind == SensorKind::kCamera ? cameraDirections(config_) : lidarDirections(config_);
}

SensorFrame DepthSensor::scan(const Eigen::Isometry3d& T_W_S, const SimulatedWorld& world) {
  SensorFrame frame;
  frame.rays = static_cast<int>(directions_S_.size());
  frame.points.reserve(directions_S_.size());
  const Eigen::Matrix3d R_W_S = T_W_S.linear();
  const Eigen::Vector3d origin_W = T_W_S.translation();
  const std::vector<int> near = world.boxesNear(origin_W, config_.max_range);
  for (const Eigen::Vector3d& d_S : directions_S_) {
    const double t = world.castRay(origin_W, R_W_S * d_S, config_.max_range, near);
    if (!std::isfinite(t)) {
      ++frame.no_returns;
      if (config_.no_return_range > 0.0) frame.points.push_back((config_.no_return_range * d_S).cast<float>());
      continue;
    }
    if (t < config_.min_range) {
      ++frame.too_near;
      continue;
    }
    const double range = config_.range_noise_std > 0.0 ? t + config_.range_noise_std * noise_(rng_) : t;
    ++frame.hits;
    frame.points.push_back((std::max(range, 0.0) * d_S).cast<float>());
  }
  return frame;
}

}  // namespace am_planning
