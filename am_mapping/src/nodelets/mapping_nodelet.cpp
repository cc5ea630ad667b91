// Mapping nodelet: thin ROS adapter around the am_mapping core. It owns the map (shared
// in-process through SharedMap::registry), inserts point clouds on a timer (each checked and
// cleared of the robot's own body by CloudIntake first), marks a known-free bubble around the
// start pose, answers corridor / save / clear requests, publishes latched outputs only when
// they change (occupied cells, frontier, map snapshots) and the sensor input's health.
#include <am_msgs/AddBoxes.h>
#include <am_msgs/ComputeCorridor.h>
#include <am_msgs/MapSnapshot.h>
#include <am_msgs/SaveMap.h>
#include <am_msgs/SensorStatus.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_listener.h>

#include <Eigen/Geometry>
#include <cmath>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>

#include "am_mapping/corridor_builder.h"
#include "am_mapping/frontier.h"
#include "am_mapping/io/map_spec_yaml.h"
#include "am_mapping/nodelets/cloud_intake.h"
#include "am_mapping/nodelets/mapping_config.h"
#include "am_mapping/ros/conversions.h"
#include "am_mapping/ros/map_snapshot.h"
#include "am_mapping/ros/reason_throttle.h"
#include "am_mapping/sensor_watch.h"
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
using Status = am_msgs::SensorStatus;
static_assert(Status::OK == uint8_t(SensorState::kOk) && Status::WAITING == uint8_t(SensorState::kWaiting) &&
                  Status::TIMEOUT == uint8_t(SensorState::kTimeout) && Status::DROPPING == uint8_t(SensorState::kDropping),
              "am_msgs/SensorStatus constants must equal am_mapping::SensorState");

constexpr double kStatusPeriod = 0.5;  // s, ~sensor_status at 2 Hz
constexpr std::size_t kMaxPending = 4;  // clouds queued between insertion ticks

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
    intake_ = std::make_unique<CloudIntake>(cfg_, tf_buffer_);
    watch_ = std::make_unique<SensorWatch>(cfg_.sensor_timeout_s);
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(tf_buffer_);
    advertise(pnh);
    if (cfg_.free_bubble_radius > 0.0)
      odom_sub_ = getNodeHandle().subscribe(cfg_.odom_topic, 5, &MappingNodelet::onOdometry, this);
    cloud_sub_ = pnh.subscribe("cloud_in", 2, &MappingNodelet::onCloud, this);
    corridor_srv_ = pnh.advertiseService("compute_corridor", &MappingNodelet::onComputeCorridor, this);
    save_srv_ = pnh.advertiseService("save_map", &MappingNodelet::onSaveMap, this);
    clear_srv_ = pnh.advertiseService("clear_map", &MappingNodelet::onClearMap, this);
    boxes_srv_ = pnh.advertiseService("add_boxes", &MappingNodelet::onAddBoxes, this);
    timer_ = pnh.createTimer(ros::Duration(cfg_.insert_period_s), &MappingNodelet::onTimer, this);
    if (cfg_.expect_clouds) status_timer_ = pnh.createTimer(ros::Duration(kStatusPeriod), &MappingNodelet::onStatusTimer, this);
    NODELET_INFO_STREAM("self-filter: " << intake_->selfFilter().bodies().size() << " bodies in "
                                        << intake_->selfFilter().frames().size() << " frames; free bubble "
                                        << cfg_.free_bubble_radius << " m"
                                        << (cfg_.free_bubble_radius > 0.0 ? " at the first odometry on " + cfg_.odom_topic : "")
                                        << (cfg_.expect_clouds ? "; clouds expected (~sensor_status)" : ""));
    publishSnapshotIfChanged();
    publishMapIfChanged();
  }

  void advertise(ros::NodeHandle& pnh) {
    cells_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("occupied_cells", 1, true);
    boxes_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("boxes", 1, true);
    frontier_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("frontier", 1, true);
    corridor_pub_ = pnh.advertise<am_msgs::Corridor>("corridor", 1, true);
    corridor_markers_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("corridor_markers", 1, true);
    path_pub_ = pnh.advertise<nav_msgs::Path>("path", 1, true);
    if (cfg_.expect_clouds) status_pub_ = pnh.advertise<am_msgs::SensorStatus>("sensor_status", 5);
    if (cfg_.publish_snapshots) snapshot_pub_ = pnh.advertise<am_msgs::MapSnapshot>("map_snapshot", 20, true);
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

  // Callbacks only store; insertion, the bubble and the outputs run on the timers.
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
    bool lagging = false;
    {
      std::lock_guard<std::mutex> lock(cloud_mutex_);
      watch_->received(ros::Time::now().toSec());
      pending_.push_back(msg);
      lagging = pending_.size() > kMaxPending;
      if (lagging) pending_.pop_front();  // drop the oldest when insertion lags
    }
    if (lagging) dropped(CloudRefusal{"lag", "insertion lags: the oldest queued cloud was dropped"});
  }

  /// The first odometry with a finite pose in the map frame places the free bubble (once).
  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    const auto& p = msg->pose.pose.position;
    const auto& q = msg->pose.pose.orientation;
    const Eigen::Vector3d c(p.x, p.y, p.z);
    std::lock_guard<std::mutex> lock(bubble_mutex_);
    if (bubble_done_ || bubble_centre_) return;
    if (!c.allFinite() || !std::isfinite(q.x + q.y + q.z + q.w)) {
      if (input_throttle_.pass("odom")) NODELET_WARN("odometry with a non-finite pose: no free bubble from it");
      return;
    }
    if (!msg->header.frame_id.empty() && msg->header.frame_id != cfg_.frame_id) {
      if (input_throttle_.pass("odom frame"))
        NODELET_WARN_STREAM("odometry in frame '" << msg->header.frame_id << "', not " << cfg_.frame_id
                                                  << ": no free bubble from it");
      return;
    }
    bubble_centre_ = c;
  }

  void onTimer(const ros::TimerEvent&) {
    applyBubble();
    insertPending();
    // The marker arrays of a big map are large: refresh them at most every markers_period.
    if (ros::WallTime::now() - last_markers_ >= ros::WallDuration(cfg_.markers_period_s)) publishMapIfChanged();
  }

  void applyBubble() {
    Eigen::Vector3d c;
    {
      std::lock_guard<std::mutex> lock(bubble_mutex_);
      if (bubble_done_ || !bubble_centre_) return;
      c = *bubble_centre_;
      bubble_done_ = true;
    }
    odom_sub_.shutdown();
    std::size_t marked = 0;
    modifyMap([&](OccupancyMap& m) { marked = m.markFreeSphere(c, cfg_.free_bubble_radius); });
    NODELET_INFO_STREAM("free bubble: " << marked << " unobserved voxels within " << cfg_.free_bubble_radius << " m of ("
                                        << c.transpose() << ") marked free");
  }

  /// Every queued cloud checked (outside the map lock: TF may wait), the good ones inserted
  /// under one write lock, so one tick makes one new revision.
  void insertPending() {
    std::deque<sensor_msgs::PointCloud2::ConstPtr> todo;
    {
      std::lock_guard<std::mutex> lock(cloud_mutex_);
      todo.swap(pending_);
    }
    if (todo.empty()) return;
    std::vector<PreparedCloud> good;
    for (const auto& msg : todo) {
      PreparedCloud cloud;
      CloudRefusal refusal;
      if (intake_->prepare(*msg, ros::Time::now(), &cloud, &refusal)) good.push_back(std::move(cloud));
      else dropped(refusal);
    }
    if (good.empty()) return;
    modifyMap([&](OccupancyMap& m) {
      for (const auto& c : good)
        if (!c.points.empty()) m.insertCloud(c.points, c.origin, cfg_.cloud);
    });
    const double now = ros::Time::now().toSec();
    std::lock_guard<std::mutex> lock(cloud_mutex_);
    for (const auto& c : good) {
      watch_->inserted(now, c.stamp.toSec());
      if (c.invalid > 0 && input_throttle_.pass("some invalid"))
        NODELET_WARN_STREAM("cloud with " << c.invalid << " non-finite points: those were skipped");
    }
  }

  /// Every refused cloud is counted and reported; the same reason (up to its numbers) again only
  /// after 5 s.
  void dropped(const CloudRefusal& r) {
    if (drop_throttle_.pass(r.key + ": " + ros_util::reasonKey(r.reason))) NODELET_WARN_STREAM("dropping cloud: " << r.reason);
    std::lock_guard<std::mutex> lock(cloud_mutex_);
    watch_->dropped(ros::Time::now().toSec(), r.reason);
  }

  /// The only way the map changes: under modify_mutex_, so the snapshot published right after
  /// is of exactly the revision this change made.
  void modifyMap(const std::function<void(OccupancyMap&)>& update) {
    std::lock_guard<std::mutex> lock(modify_mutex_);
    shared_->modify(update);
    publishSnapshotIfChangedLocked();
  }

  void publishSnapshotIfChanged() {
    std::lock_guard<std::mutex> lock(modify_mutex_);
    publishSnapshotIfChangedLocked();
  }

  void publishSnapshotIfChangedLocked() {
    if (!cfg_.publish_snapshots) return;
    const auto map = shared_->read();  // the revision and the bytes under one read lock
    if (!map || map->revision() == snapshot_revision_) return;
    snapshot_revision_ = map->revision();
    snapshot_pub_.publish(ros_util::mapSnapshotToMsg(*map, cfg_.frame_id, ros::Time::now()));
  }

  void onStatusTimer(const ros::TimerEvent&) {
    const ros::Time now = ros::Time::now();
    am_msgs::SensorStatus msg;
    msg.header.stamp = now;
    msg.header.frame_id = cfg_.frame_id;
    {
      std::lock_guard<std::mutex> lock(cloud_mutex_);
      const SensorReport r = watch_->report(now.toSec());
      msg.status = uint8_t(r.state);
      msg.reason = r.reason;
      msg.last_cloud_age = r.last_cloud_age;
      msg.clouds_inserted = r.inserted;
      msg.clouds_dropped = r.dropped;
    }
    {
      const auto map = shared_->read();
      msg.map_revision = map ? map->revision() : 0;
    }
    status_pub_.publish(msg);
  }

  void publishMapIfChanged() {
    std::lock_guard<std::mutex> lock(pub_mutex_);  // timer and clear service may race
    const auto map = shared_->read();
    if (!map || (published_revision_ && map->revision() == published_revision_)) return;
    published_revision_ = map->revision();
    last_markers_ = ros::WallTime::now();
    const ros::Time stamp = ros::Time::now();
    cells_pub_.publish(ros_util::occupiedCellsToMarkers(*map, cfg_.frame_id, stamp));
    boxes_pub_.publish(ros_util::boxesToMarkers(map->boxes(), cfg_.frame_id, stamp));
    // Half-size cubes: the frontier reads as a surface and the robot and the map show through.
    frontier_pub_.publish(ros_util::frontierToMarkers(frontierCentres(*map), 0.5 * map->resolution(), cfg_.frontier_color,
                                                      cfg_.frame_id, stamp));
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

  bool onAddBoxes(am_msgs::AddBoxes::Request& req, am_msgs::AddBoxes::Response& res) {
    std::vector<BoxObstacle> boxes;
    res.success = false;
    if (req.max.size() != req.min.size() || (!req.yaw.empty() && req.yaw.size() != req.min.size())) {
      res.reason = "min, max (and yaw, when given) must have one entry per box";
    } else {
      for (size_t i = 0; i < req.min.size() && res.reason.empty(); ++i) {
        BoxObstacle b;
        b.min = Eigen::Vector3d(req.min[i].x, req.min[i].y, req.min[i].z);
        b.max = Eigen::Vector3d(req.max[i].x, req.max[i].y, req.max[i].z);
        b.yaw = req.yaw.empty() ? 0.0 : req.yaw[i];
        const std::string bad = b.validate();
        if (!bad.empty()) res.reason = "box " + std::to_string(i) + ": " + bad;
        boxes.push_back(b);
      }
    }
    if (res.reason.empty()) {
      modifyMap([&](OccupancyMap& m) {
        for (const auto& b : boxes) m.addBox(b);
        res.boxes = static_cast<uint32_t>(m.boxes().size());
      });
      res.success = true;
      res.reason = "added " + std::to_string(boxes.size()) + " box(es)";
      publishMapIfChanged();
    }
    if (!res.success) NODELET_WARN_STREAM("add_boxes refused: " << res.reason);
    return true;
  }

  bool onClearMap(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    res.success = true;
    modifyMap([&](OccupancyMap& m) { m.clear(); });
    res.message = res.success ? "map cleared" : "no map";
    publishMapIfChanged();
    return true;
  }

  MappingConfig cfg_;
  std::unique_ptr<CorridorBuilder> builder_;
  std::shared_ptr<SharedMap> shared_;
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<CloudIntake> intake_;
  std::unique_ptr<SensorWatch> watch_;  ///< guarded by cloud_mutex_
  ros::Publisher cells_pub_, boxes_pub_, frontier_pub_, corridor_pub_, corridor_markers_pub_, path_pub_, status_pub_, snapshot_pub_;
  ros::Subscriber cloud_sub_, odom_sub_;
  ros::ServiceServer corridor_srv_, save_srv_, clear_srv_, boxes_srv_;
  ros::Timer timer_, status_timer_;
  std::mutex cloud_mutex_, pub_mutex_, modify_mutex_, bubble_mutex_;
  std::deque<sensor_msgs::PointCloud2::ConstPtr> pending_;
  ros_util::PerReasonThrottle drop_throttle_, input_throttle_;
  std::optional<Eigen::Vector3d> bubble_centre_;  ///< guarded by bubble_mutex_
  bool bubble_done_{false};
  uint64_t snapshot_revision_{0};  ///< guarded by modify_mutex_
  uint64_t published_revision_{0};
  ros::WallTime last_markers_;
  CorridorResult published_;
};

}  // namespace am_mapping

PLUGINLIB_EXPORT_CLASS(am_mapping::MappingNodelet, nodelet::Nodelet)
