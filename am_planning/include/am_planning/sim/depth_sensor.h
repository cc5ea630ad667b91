// The simulated onboard sensor: a forward depth camera or a 360-degree lidar that casts its
// rays against the simulated world's true geometry (SimulatedWorld: the scenario's boxes,
// yawed ones included, and the occupied voxels of a .bt world), with occlusion: each ray
// returns its nearest surface only. CPU ray casting, no GPU. ROS-free; Eigen + am_mapping core.
// Frames: the sensor frame S is x forward, y left, z up (FLU, like base_link); T_W_S is its
// pose in the world. Units: metres, radians, seconds.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "am_mapping/map_spec.h"
#include "am_mapping/voxel_grid.h"
#include "am_planning/model/sensor_view.h"

namespace am_planning {

enum class SensorKind { kCamera = 0, kLidar = 1 };

/// One sensor model. camera(): a RealSense D435-class depth camera; lidar(): a Livox
/// Mid-360-class lidar. Every field can be changed (config/sensor.yaml).
struct DepthSensorConfig {
  SensorKind kind{SensorKind::kCamera};
  /// rad. Camera: the full horizontal and vertical fields of view of a rectilinear image
  /// (rays through pixel centres). Lidar: h_fov_rad is the azimuth span (2 pi = all round).
  double h_fov_rad{87.0 * M_PI / 180.0};
  double v_fov_rad{58.0 * M_PI / 180.0};  ///< camera only
  double v_min_rad{-7.0 * M_PI / 180.0};  ///< lidar only: lowest beam elevation
  double v_max_rad{52.0 * M_PI / 180.0};  ///< lidar only: highest beam elevation
  int h_rays{160};                        ///< camera: image columns; lidar: rays per beam
  int v_rays{120};                        ///< camera: image rows; lidar: beams
  double min_range{0.3};                  ///< m, nearer surfaces are not returned
  double max_range{5.0};                  ///< m, farther surfaces are not returned
  double rate_hz{15.0};                   ///< Hz, frames per second
  double range_noise_std{0.0};            ///< m, Gaussian noise on each returned range (0: none)
  /// m; a ray that meets no surface within max_range is returned as a point this far along it
  /// (> max_range: the mapping nodelet, whose max_range is the sensor's, clears free space
  /// along it up to max_range and marks nothing), so open space becomes known-free; 0: such
  /// rays return nothing (as a depth camera's invalid pixels), and the space stays unknown.
  double no_return_range{6.0};

  /// The field of view of this model at mount T_B_S (sensor pose in base_link), for planners.
  SensorView view(const Eigen::Isometry3d& T_B_S) const;
  static DepthSensorConfig camera();  ///< 87 x 58 deg, 160 x 120 rays, 0.3-5 m, 15 Hz
  static DepthSensorConfig lidar();   ///< 360 x (-7..52) deg, 360 x 16 rays, 0.1-10 m, 10 Hz
  /// Empty when valid, else the reason naming the field and its value.
  std::string validate() const;
};

/// "camera" / "lidar" -> the kind; false for any other name.
bool sensorKindFromName(const std::string& name, SensorKind* kind);

/// The true geometry only the sensor sees: boxes (yawed about their vertical centre axis) and
/// the occupied cells of a voxel grid (a .bt world), either may be empty.
class SimulatedWorld {
 public:
  SimulatedWorld() = default;
  SimulatedWorld(std::vector<am_mapping::BoxObstacle> boxes, std::shared_ptr<const am_mapping::VoxelGrid> voxels);
  /// The world of a map spec: its boxes and, with an octomap_file, the .bt's occupied voxels.
  /// Throws std::runtime_error naming the file when the .bt cannot be read.
  static SimulatedWorld fromSpec(const am_mapping::MapSpec& spec);

  /// Distance (m) along the unit `direction` from `origin` to the nearest surface within
  /// [0, max_range], or +infinity when there is none. An origin inside an obstacle returns 0.
  double castRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range) const;
  /// The boxes a ray of length `range` from `origin` can meet (a cheap sphere test), for
  /// castRay(..., candidates) over many rays from one origin.
  std::vector<int> boxesNear(const Eigen::Vector3d& origin, double range) const;
  double castRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range,
                 const std::vector<int>& candidate_boxes) const;

  const std::vector<am_mapping::BoxObstacle>& boxes() const { return boxes_; }
  bool hasVoxels() const { return voxels_ != nullptr; }

 private:
  /// A box with its frame precomputed: centre, half extents, yaw's cosine and sine.
  struct Box {
    Eigen::Vector3d centre, half;
    double c, s;
    double radius;  ///< m, of its bounding sphere
  };
  double castBox(const Box& box, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range) const;
  double castVoxels(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range) const;

  std::vector<am_mapping::BoxObstacle> boxes_;
  std::vector<Box> frames_;
  std::shared_ptr<const am_mapping::VoxelGrid> voxels_;
};

/// One frame of the sensor: points in the sensor frame, and what became of the rays.
struct SensorFrame {
  std::vector<Eigen::Vector3f> points;  ///< m, sensor frame; hits, then no-return points
  int rays{0};
  int hits{0};        ///< rays that met a surface within [min_range, max_range]
  int no_returns{0};  ///< rays that met nothing within max_range
  int too_near{0};    ///< rays whose surface lies nearer than min_range (returned as nothing)
};

/// The sensor: its ray directions (sensor frame) computed once, then one frame per scan().
class DepthSensor {
 public:
  /// Throws std::invalid_argument with DepthSensorConfig::validate()'s reason.
  explicit DepthSensor(const DepthSensorConfig& config, uint32_t noise_seed = 1);
  /// Casts every ray from the sensor at T_W_S into `world`. Deterministic for a given seed
  /// and sequence of calls.
  SensorFrame scan(const Eigen::Isometry3d& T_W_S, const SimulatedWorld& world);
  const DepthSensorConfig& config() const { return config_; }
  /// Unit ray directions in the sensor frame, row by row (camera: image rows top to bottom;
  /// lidar: beams bottom to top), each row in increasing column / azimuth.
  const std::vector<Eigen::Vector3d>& directions() const { return directions_S_; }

 private:
  DepthSensorConfig config_;
  std::vector<Eigen::Vector3d> directions_S_;
  std::mt19937 rng_;
  std::normal_distribution<double> noise_;
};

}  // namespace am_planning
