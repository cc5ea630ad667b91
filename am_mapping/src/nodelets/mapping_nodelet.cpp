// Mapping nodelet: thin ROS adapter around the am_mapping core. It owns the map (shared
// in-process through SharedMap::registry), inserts point clouds on a timer, answers
// corridor / save / clear requests and publishes latched outputs only when they change.
#include <am_msgs/ComputeCorridor.h>
#include <am_msgs/SaveMap.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/transform_listener.h>

#include <Eigen/Geometry>
#include <deque>
#include <memory>
#include <mutex>
#include <sstream>

#include "am_mapping/corridor_builder.h"
#include "am_mapping/io/map_spec_yaml.h"
#include "am_mapping/ros/conversions.h"
#include "am_mapping/ros/param_loader.h"
#include "am_mapping/ros/reason_throttle.h"
#include "am_mapping/shared_map.h"

namespace am_mapping {

using Srv = am_msgs::ComputeCorridor::Response;
// The service's status constants are the core's enum values (plus NO_MAP after them).
static_assert(Srv::SUCCESS == int(CorridorStatus::kSuccess) &&
                  Srv::START_OUT_OF_BOUNDS == int(CorridorStatus::kStartOutOfBounds) &&
                  Srv::GOAL_OUT_OF_BOUNDS == int(CorridorStatus::kGoalOutOfBounds) &&
                  Srv::START_OCCUPIED == int(CorridorStatus::kStartOccupied) &&
                  Srv::GOAL_OCCUPIED == int(CorridorStatus::kGoalOccupied) &&
                  Srv::UNREACHABLE == int(CorridorStatus::kUnreachable) &&
                  Srv::TIMEOUT == int(CorridorStatus::kTimeout) &&
                  Srv::DECOMPOSITION_FAILED == int(CorridorStatus::kDecompositionFailed) &&
                  Srv::NO_MAP == int(CorridorStatus::kDecompositionFailed) + 1,
              "am_msgs/ComputeCorridor status constants must equal am_mapping::CorridorStatus");

/// Everything the nodelet reads from its private parameters (units: m, s).
struct MappingConfig {
  std::string frame_id{"map"};                     ///< map frame of every output
  Eigen::Vector3d bounds_min{-2.5, -3.5, -0.5};    ///< m, bounds of a map without file/scenario
  Eigen::Vector3d bounds_max{2.5, 3.5, 3.0};       ///< m
  double resolution{0.1};                          ///< m, voxel edge of a map without file/scenario
  std::string map_file;                            ///< .bt loaded at start; its bounding box is the bounds
  std::string scenario;                            ///< scenario .yaml whose `map:` gives bounds, resolution, boxes
  std::string unknown_space{"free"};               ///< free | occupied: space map_file never observed
  std::string shared_map_name{"am_map"};           ///< SharedMap::registry name the planner reads
  double insert_period_s{0.2};                     ///< s, period of the cloud insertion timer
  double markers_period_s{1.0};                    ///< s, least time between ~occupied_cells updates
  double tf_timeout_s{0.2};                        ///< s, wait for the cloud's transform
  CloudInsertConfig cloud;                         ///< max_range (m), downsample_voxel (m, 0 = resolution)
  int max_cloud_points{200000};                    ///< larger clouds are dropped with a warning
  CorridorConfig corridor;                         ///< inflation etc., see corridor_builder.h
  std::string search_method{"jps"};                ///< jps | rrt_connect | informed_rrt_star

  static MappingConfig load(const ros::NodeHandle& pnh, const std::string& owner) {
    MappingConfig c;
    ros_util::ParamLoader p(pnh, owner);
    p.required("frame_id", c.frame_id);
    p.vector3("bounds_min", c.bounds_min, false);
    p.vector3("bounds_max", c.bounds_max, false);
    p.optional("resolution", c.resolution);
    p.optional("map_file", c.map_file);
    p.optional("scenario", c.scenario);
    p.optional("unknown_space", c.unknown_space);
    p.optional("shared_map_name", c.shared_map_name);
    p.optional("insert_period", c.insert_period_s);
    p.optional("markers_period", c.markers_period_s);
    p.optional("tf_timeout", c.tf_timeout_s);
    p.optional("max_range", c.cloud.max_range);
    p.optional("downsample_voxel", c.cloud.downsample_voxel);
    p.optional("max_cloud_points", c.max_cloud_points);
    p.optional("inflation_radius", c.corridor.inflation_radius);
    p.optional("local_box_half_size", c.corridor.local_box_half_size);
    p.optional("shrink_distance", c.corridor.shrink_distance);
    p.optional("ompl_time_limit", c.corridor.ompl_time_limit_s);
    p.optional("jps_time_limit", c.corridor.jps_time_limit_s);
    p.optional("jps_coarse_factor", c.corridor.jps_coarse_factor);
    p.optional("search_method", c.search_method);
    p.reject(c.validate(pnh));
    p.finish();
    return c;
  }

  std::string validate(const ros::NodeHandle& pnh) const {
    std::ostringstream why;
    const std::string ns = pnh.getNamespace() + "/";
    if (frame_id.empty()) why << ns << "frame_id must not be empty; ";
    if ((bounds_min.array() >= bounds_max.array()).any()) why << ns << "bounds_min must be < bounds_max per axis; ";
    if (!(resolution > 0.0)) why << ns << "resolution must be > 0 (got " << resolution << "); ";
    if (!(insert_period_s > 0.0)) why << ns << "insert_period must be > 0 (got " << insert_period_s << "); ";
    if (!(markers_period_s >= 0.0)) why << ns << "markers_period must be >= 0 (got " << markers_period_s << "); ";
    if (!(tf_timeout_s >= 0.0)) why << ns << "tf_timeout must be >= 0 (got " << tf_timeout_s << "); ";
    if (!(cloud.max_range > 0.0)) why << ns << "max_range must be > 0 (got " << cloud.max_range << "); ";
    if (!(cloud.downsample_voxel >= 0.0)) why << ns << "downsample_voxel must be >= 0; ";
    if (max_cloud_points < 1) why << ns << "max_cloud_points must be >= 1 (got " << max_cloud_points << "); ";
    if (shared_map_name.empty()) why << ns << "shared_map_name must not be empty; ";
    if (unknown_space != "free" && unknown_space != "occupied")
      why << ns << "unknown_space must be free or occupied (got '" << unknown_space << "'); ";
    SearchMethod m;
    if (!searchMethodFromString(search_method, &m))
      why << ns << "search_method must be jps, rrt_connect or informed_rrt_star (got '" << search_method << "'); ";
    const std::string c = corridor.validate();
    if (!c.empty()) why << ns << c;
    return why.str();
  }
};

class MappingNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    cfg_ = MappingConfig::load(pnh, getName());
    searchMethodFromString(cfg_.search_method, &cfg_.corridor.method);
    builder_ = std::make_unique<CorridorBuilder>(cfg_.corridor);
    shared_ = SharedMap::registry(cfg_.shared_map_name);
    {
      auto map = loadMap();
      builder_->prepare(*map);  // the first ~compute_corridor then finds the inflated grid ready
      shared_->reset(std::move(map));
    }

    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(tf_buffer_);
    cells_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("occupied_cells", 1, true);
    corridor_pub_ = pnh.advertise<am_msgs::Corridor>("corridor", 1, true);
    corridor_markers_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("corridor_markers", 1, true);
    path_pub_ = pnh.advertise<nav_msgs::Path>("path", 1, true);
    cloud_sub_ = pnh.subscribe("cloud_in", 2, &MappingNodelet::onCloud, this);
    corridor_srv_ = pnh.advertiseService("compute_corridor", &MappingNodelet::onComputeCorridor, this);
    save_srv_ = pnh.advertiseService("save_map", &MappingNodelet::onSaveMap, this);
    clear_srv_ = pnh.advertiseService("clear_map", &MappingNodelet::onClearMap, this);
    timer_ = pnh.createTimer(ros::Duration(cfg_.insert_period_s), &MappingNodelet::onTimer, this);
    publishMapIfChanged();
  }

  // Scenario boxes (optionally with map_file merged in), else map_file, else an empty map.
  std::unique_ptr<OccupancyMap> loadMap() {
    try {
      if (!cfg_.scenario.empty()) {
        MapSpec spec = io::loadMapSpecFromScenario(cfg_.scenario);
        if (!cfg_.map_file.empty()) spec.octomap_file = cfg_.map_file;
        if (!cfg_.map_file.empty()) spec.unknown_occupied = cfg_.unknown_space == "occupied";
        auto map = OccupancyMap::fromSpec(spec);
        NODELET_INFO_STREAM("map from scenario " << cfg_.scenario << ": " << map->numOccupied() << " occupied voxels");
        return map;
      }
      if (!cfg_.map_file.empty()) {
        auto map = OccupancyMap::loadBt(cfg_.map_file);
        const std::size_t unknown = cfg_.unknown_space == "occupied" ? map->markUnknownOccupied(map->tree()) : 0;
        NODELET_INFO_STREAM("map from " << cfg_.map_file << " (unknown space " << cfg_.unknown_space << ", " << unknown
                                        << " unknown voxels marked occupied): " << map->numOccupied() << " occupied voxels, bounds "
                                        << map->boundsMin().transpose() << " .. " << map->boundsMax().transpose());
        return map;
      }
      return std::make_unique<OccupancyMap>(cfg_.bounds_min, cfg_.bounds_max, cfg_.resolution);
    } catch (const std::exception& e) {
      const std::string msg = getName() + ": cannot build the map, refusing to start: " + e.what();
      NODELET_FATAL_STREAM(msg);
      throw std::invalid_argument(msg);
    }
  }

  // Callbacks only queue; insertion runs on the timer.
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(cloud_mutex_);
    pending_.push_back(msg);
    while (pending_.size() > 4) pending_.pop_front();  // drop the oldest when insertion lags
  }

  void onTimer(const ros::TimerEvent&) {
    std::deque<sensor_msgs::PointCloud2::ConstPtr> todo;
    {
      std::lock_guard<std::mutex> lock(cloud_mutex_);
      todo.swap(pending_);
    }
    for (const auto& msg : todo) insert(*msg);
    // The marker array of a big map is large: refresh it at most every markers_period.
    if (ros::WallTime::now() - last_markers_ >= ros::WallDuration(cfg_.markers_period_s)) publishMapIfChanged();
  }

  void insert(const sensor_msgs::PointCloud2& msg) {
    Eigen::Isometry3d T;
    try {
      T = tf2::transformToEigen(tf_buffer_.lookupTransform(cfg_.frame_id, msg.header.frame_id, msg.header.stamp,
                                                           ros::Duration(cfg_.tf_timeout_s)));
    } catch (const tf2::TransformException& e) {
      warnDropped("no transform " + msg.header.frame_id + " -> " + cfg_.frame_id + ": " + e.what());
      return;
    }
    std::vector<Eigen::Vector3d> pts;
    std::size_t skipped = 0;
    std::string why;
    if (!ros_util::cloudPoints(msg, T, static_cast<std::size_t>(cfg_.max_cloud_points), &pts, &skipped, &why)) {
      warnDropped(why);
      return;
    }
    if (skipped > 0)
      NODELET_WARN_STREAM_THROTTLE(5.0, "cloud with " << skipped << " non-finite points: those were skipped");
    const Eigen::Vector3d origin = T.translation();
    shared_->modify([&](OccupancyMap& m) { m.insertCloud(pts, origin, cfg_.cloud); });
  }

  /// Every dropped cloud is reported; the same reason again only after 5 s.
  void warnDropped(const std::string& why) {
    if (drop_throttle_.pass(why)) NODELET_WARN_STREAM("dropping cloud: " << why);
  }

  void publishMapIfChanged() {
    std::lock_guard<std::mutex> lock(pub_mutex_);  // timer and clear service may race
    const auto map = shared_->read();
    if (!map || (published_revision_ && map->revision() == published_revision_)) return;
    published_revision_ = map->revision();
    last_markers_ = ros::WallTime::now();
    cells_pub_.publish(ros_util::occupiedCellsToMarkers(*map, cfg_.frame_id, ros::Time::now()));
  }

  bool onComputeCorridor(am_msgs::ComputeCorridor::Request& req, am_msgs::ComputeCorridor::Response& res) {
    CorridorRequest creq;
    creq.start = Eigen::Vector3d(req.start.x, req.start.y, req.start.z);
    creq.goal = Eigen::Vector3d(req.goal.x, req.goal.y, req.goal.z);
    for (const auto& p : req.start_keep_points) creq.start_keep_points.emplace_back(p.x, p.y, p.z);
    for (const auto& p : req.goal_keep_points) creq.goal_keep_points.emplace_back(p.x, p.y, p.z);
    CorridorResult r;
    {
      const auto map = shared_->read();  // shared lock: cloud insertion waits, other readers do not
      if (!map) {
        res.status = Srv::NO_MAP;
        res.reason = "no map";
        return true;
      }
      r = builder_->build(*map, creq);
    }
    res.status = uint8_t(r.status);
    res.reason = r.reason;
    res.search_time_ms = r.search_time_ms;
    res.decomposition_time_ms = r.decomposition_time_ms;
    const ros::Time now = ros::Time::now();
    if (!r.ok()) {
      NODELET_WARN_STREAM("corridor: " << toString(r.status) << ": " << r.reason);
      return true;
    }
    res.corridor = ros_util::corridorToMsg(r.polyhedra, r.path, cfg_.frame_id, now);
    NODELET_INFO_STREAM("corridor: " << r.reason << " in " << r.search_time_ms + r.decomposition_time_ms << " ms");
    std::lock_guard<std::mutex> lock(pub_mutex_);  // service calls may run in parallel
    if (!sameAsPublished(r)) {
      published_ = r;
      corridor_pub_.publish(res.corridor);
      corridor_markers_pub_.publish(ros_util::corridorToMarkers(r.polyhedra, cfg_.frame_id, now));
      path_pub_.publish(ros_util::pathToMsg(r.path, cfg_.frame_id, now));
    }
    return true;
  }

  bool sameAsPublished(const CorridorResult& r) const {
    if (published_.polyhedra.size() != r.polyhedra.size() || published_.path.size() != r.path.size()) return false;
    for (size_t i = 0; i < r.path.size(); ++i)
      if (!published_.path[i].isApprox(r.path[i], 1e-9)) return false;
    for (size_t i = 0; i < r.polyhedra.size(); ++i)
      if (published_.polyhedra[i].A.rows() != r.polyhedra[i].A.rows() ||
          !published_.polyhedra[i].A.isApprox(r.polyhedra[i].A, 1e-9) ||
          !published_.polyhedra[i].b.isApprox(r.polyhedra[i].b, 1e-9))
        return false;
    return true;
  }

  bool onSaveMap(am_msgs::SaveMap::Request& req, am_msgs::SaveMap::Response& res) {
    const auto map = shared_->read();
    if (!map) {
      res.success = false;
      res.reason = "no map";
    } else if (req.path.empty()) {
      res.success = false;
      res.reason = "path is empty";
    } else {
      res.success = map->saveBt(req.path);
      res.reason = res.success ? "saved " + req.path : "cannot write " + req.path;
    }
    return true;
  }

  bool onClearMap(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    res.success = shared_->modify([](OccupancyMap& m) { m.clear(); });
    res.message = res.success ? "map cleared" : "no map";
    publishMapIfChanged();
    return true;
  }

  MappingConfig cfg_;
  std::unique_ptr<CorridorBuilder> builder_;
  std::shared_ptr<SharedMap> shared_;
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher cells_pub_, corridor_pub_, corridor_markers_pub_, path_pub_;
  ros::Subscriber cloud_sub_;
  ros::ServiceServer corridor_srv_, save_srv_, clear_srv_;
  ros::Timer timer_;
  std::mutex cloud_mutex_, pub_mutex_;
  std::deque<sensor_msgs::PointCloud2::ConstPtr> pending_;
  ros_util::ReasonThrottle drop_throttle_;
  uint64_t published_revision_{0};
  ros::WallTime last_markers_;
  CorridorResult published_;
};

}  // namespace am_mapping

PLUGINLIB_EXPORT_CLASS(am_mapping::MappingNodelet, nodelet::Nodelet)
