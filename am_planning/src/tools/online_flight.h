// One flight of am_bench_online (issue 18 §7), ROS-free: the closed loop of the stack with a
// sensor, in simulated time. The simulated world (the true boxes) is seen only by the sensor
// (DepthSensor at its mount); each cloud is ray-inserted into an OccupancyMap that starts
// unknown except a free bubble at the start (markFreeSphere, as the mapping nodelet);
// RecedingHorizon replans every replan_period and
// when a new cloud makes the optimistic plan meet the map, as the planning nodelet's
// OnlineFlight does (planning_online.cpp: t0 = now + max(lead_time, leadTime()), the start is
// the committed reference at t0 while it moves, a committed trajectory replaces the flown one
// through the bridge's SetpointSampler); the Simulator stands in for PX4 and the servos.
// Time: a replan's solve is measured on the wall clock and charged to simulated time: its
// result is delivered when simulated time reaches now + solve, and only if that is not later
// than its t0 while the robot moves (else it is late and refused). Sensing and insertion run
// in parallel with the planner in the stack; they are measured but not charged.
// The known-map baseline: one plan on the true map, flown whole, through the same loop.
// Units: metres, radians, seconds (ms where named).
#pragma once

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "am_mapping/occupancy_map.h"
#include "am_planning/execution/setpoint_sampler.h"
#include "am_planning/model/robot_model.h"
#include "am_planning/online/receding_horizon.h"
#include "am_planning/planner/planner.h"
#include "am_planning/safety/commitment.h"
#include "am_planning/safety/map_guard.h"
#include "am_planning/safety/trajectory_audit.h"
#include "am_planning/sim/depth_sensor.h"
#include "am_planning/sim/simulator.h"

namespace am_planning::tools {

/// A sensor model and its mount (config/sensor.yaml).
struct SensorSetup {
  std::string name;  ///< "camera" | "lidar"
  DepthSensorConfig config;
  Eigen::Isometry3d T_B_S{Eigen::Isometry3d::Identity()};  ///< sensor pose in base_link
};

/// Everything a flight is flown with (config/*.yaml's values; see am_bench_online.cpp).
struct FlightConfig {
  RobotConfig robot;
  PlannerConfig planner;
  RecedingHorizonConfig horizon;
  SimulatorConfig sim;
  SamplerConfig sampler;          ///< geofence = the world's map bounds (set per world)
  double reference_tolerance_m{1.0};  ///< planning.yaml: farther -> plan from the measured state at rest
  double bubble_radius_m{1.0};    ///< free bubble around the start (the launch files' 1.0 m)
  double map_resolution_m{0.1};
  double bridge_rate_hz{50.0};    ///< bridge.yaml rate_hz
  int arm_points{2};              ///< bridge.yaml arm_points (arm_point_dt 0: 0.75 / rate)
  double max_sim_s{60.0};         ///< simulated-time cap of one flight
  double ee_tolerance_m{0.05};    ///< planning.yaml action position_tolerance
  double settle_window_s{0.5};    ///< planning.yaml action settle_window
  double settle_motion_m{0.005};  ///< planning.yaml action settle_motion
  double settle_timeout_s{5.0};   ///< planning.yaml action settle_timeout
  double audit_dt_s{0.005};       ///< committed_into_unknown check: swept hull every 5 ms, margin 0
  bool verbose{false};            ///< every replan and delivery on stderr
};

/// One world to fly: the true boxes (and bounds), the start and the end-effector goal.
struct World {
  std::string name;    ///< e.g. "random_17", "window_1003"
  std::string family;  ///< "random" | "window" | "recess" | "slalom"
  uint32_t seed{0};
  am_mapping::MapSpec map;
  PlanRequest request;
};

/// The map and the plan at one accepted commit of the snapshot flight (for the figure).
struct Snapshot {
  double t{0.0};  ///< s, simulated time of the commit
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};  ///< m, CoM then
  std::vector<Eigen::Vector3d> occupied;              ///< occupied voxel centres
  std::vector<Eigen::Vector2d> known_free;            ///< xy of known-free cells in the CoM's layer
  std::vector<Eigen::Vector3d> committed, optimistic;  ///< CoM samples every 0.1 s
};

/// What one flight did.
struct FlightRecord {
  bool success{false};
  std::string outcome;  ///< "success", "NO_PROGRESS", "GOAL_OCCUPIED", "TIME_CAP", "EE_ERROR", "PLAN_FAILED"
  std::string reason;
  int contact_samples{0};  ///< flown hull samples (every bridge period) with separation <= 0 to a box
  double min_separation_m{TrajectoryAudit::kSeparationCap};
  int committed{0};               ///< committed trajectories accepted (flown)
  int committed_into_unknown{0};  ///< of those, whose swept hull meets a cell not known free on their map
  double arrival_s{NAN};          ///< s from the goal to the end of the last committed trajectory
  double ee_error_m{NAN};         ///< after settling
  int replans{0}, late{0}, refused{0}, no_commit{0};
  std::vector<double> replan_ms, insert_ms, sensor_ms;
  std::vector<double> replan_in_flight_ms;  ///< of the replans from a moving reference (a deadline: t0)
  double heading_deg{0.0};  ///< start yaw vs the horizontal direction to the goal, [0, 180]
  double sim_s{0.0};
  std::vector<Snapshot> snapshots;  ///< only when asked for
};

/// |start yaw - direction from the start to the EE goal| (deg, horizontal).
inline double startHeadingDeg(const PlanRequest& r) {
  const Eigen::Vector3d d = r.goal.position - r.start.position;
  double a = std::atan2(d.y(), d.x()) - r.start.yaw;
  a = std::atan2(std::sin(a), std::cos(a));
  return std::abs(a) * 180.0 / M_PI;
}

inline double wallMs(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

/// The simulator, the bridge's sampler and the flown-hull check against the true boxes.
class Vehicle {
 public:
  Vehicle(const FlightConfig& cfg, const World& w) : cfg_(cfg), boxes_(w.map.boxes) {
    SimulatorConfig sc = cfg.sim;
    sc.robot = cfg.robot;
    sc.initial_position = w.request.start.position;
    sc.initial_yaw = w.request.start.yaw;
    sc.initial_joints = w.request.start.joints;
    sim_ = std::make_unique<Simulator>(sc, 0.0);
    SamplerConfig smp = cfg.sampler;
    smp.guard.geofence_min = w.map.bounds_min;
    smp.guard.geofence_max = w.map.bounds_max;
    smp.guard.robot = cfg.robot;
    sampler_ = std::make_unique<SetpointSampler>(smp);
    for (const auto& b : robotHullVerticesBody(cfg.robot, sc.initial_joints)) hull_radius_ = std::max(hull_radius_, b.norm());
    hull_radius_ += 0.5;  // the arm moves: a generous bound for the sphere prefilter
    feed(0.0);
  }

  double period() const { return 1.0 / cfg_.bridge_rate_hz; }
  const SimState& state() const { return sim_->state(); }
  Eigen::Vector3d ee() const { return sim_->endEffectorPosition(); }
  Eigen::Isometry3d pose() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = state().orientation.toRotationMatrix();
    T.translation() = state().position;
    return T;
  }
  /// The flown hull now (simulated attitude + joints), world frame.
  std::vector<Eigen::Vector3d> hull() const {
    const Eigen::Matrix3d R = state().orientation.toRotationMatrix();
    std::vector<Eigen::Vector3d> points;
    for (const auto& b : robotHullVerticesBody(cfg_.robot, state().joints)) points.push_back(state().position + R * b);
    return points;
  }
  int contactSamples() const { return contacts_; }
  double minSeparation() const { return min_sep_; }

  /// Offers a trajectory to the bridge's sampler; "" when accepted.
  std::string offer(const CoupledTrajectory& traj, uint32_t id, double start, double now) {
    feed(now);
    return sampler_->offerTrajectory(traj, id, start, now);
  }

  /// One bridge period from `now`: setpoints to the simulator, integrate, check the hull.
  void tick(double now) {
    feed(now);
    const Setpoint sp = sampler_->sample(now);
    last_setpoint_ = sp.position;
    if (sp.valid) {
      MultirotorSetpoint m;
      m.use_velocity = m.use_acceleration = m.use_yaw_rate = true;  // bridge setpoint_mode raw
      m.position = sp.position;
      m.velocity = sp.velocity;
      m.acceleration = sp.acceleration;
      m.yaw = sp.yaw;
      m.yaw_rate = sp.yaw_rate;
      sim_->commandMultirotor(m, now);
    }
    JointCommand jc;
    const double arm_dt = 0.75 * period();
    for (int k = 1; k <= cfg_.arm_points; ++k) {
      JointPoint jp;
      if (!sampler_->jointsAt(now + k * arm_dt, &jp)) break;
      jc.times.push_back(k * arm_dt);
      jc.positions.push_back(jp.position);
      jc.velocities.push_back(jp.velocity);
    }
    if (!jc.times.empty()) sim_->commandJoints(jc, now);
    sim_->advance(now + period());
    checkHull();
  }

 private:
  void feed(double now) {
    sampler_->updateOdometry(state().position, state().yaw, now);
    sampler_->updateJoints(state().joints, now);
  }

  /// The flown hull (simulated attitude + joints) against every true box, exactly.
  void checkHull() {
    const std::vector<Eigen::Vector3d> points = hull();
    bool touching = false;
    for (const auto& box : boxes_) {
      const Eigen::Vector3d c = 0.5 * (box.min + box.max);
      const double r = 0.5 * (box.max - box.min).norm();
      if ((c - state().position).norm() > r + hull_radius_ + 1.0) continue;  // cannot be nearer than 1 m
      const double s = hullBoxSeparation(points, box);
      min_sep_ = std::min(min_sep_, s);
      touching = touching || s <= 0.0;
    }
    if (touching && cfg_.verbose && contacts_ == 0)
      std::fprintf(stderr, "  CONTACT at (%.3f %.3f %.3f) yaw %.3f joints %.3f %.3f, setpoint %.3f m away\n",
                   state().position.x(), state().position.y(), state().position.z(), state().yaw, state().joints(0),
                   state().joints(1), (last_setpoint_ - state().position).norm());
    if (touching) ++contacts_;
  }

  const FlightConfig& cfg_;
  std::vector<am_mapping::BoxObstacle> boxes_;
  std::unique_ptr<Simulator> sim_;
  std::unique_ptr<SetpointSampler> sampler_;
  double hull_radius_{0.0};
  Eigen::Vector3d last_setpoint_{Eigen::Vector3d::Zero()};
  int contacts_{0};
  double min_sep_{TrajectoryAudit::kSeparationCap};
};

/// Waits (ticking) for the end-effector to settle after `arrival` and measures its error.
inline double settleAndMeasure(Vehicle& v, const FlightConfig& cfg, const Eigen::Vector3d& goal, double arrival,
                               double* now) {
  std::vector<std::pair<double, Eigen::Vector3d>> window;
  while (*now < arrival + cfg.settle_timeout_s && *now < cfg.max_sim_s + cfg.settle_timeout_s) {
    v.tick(*now);
    *now += v.period();
    if (*now < arrival) continue;
    window.emplace_back(*now, v.ee());
    while (!window.empty() && window.front().first < *now - cfg.settle_window_s) window.erase(window.begin());
    if (*now - arrival < cfg.settle_window_s) continue;
    double moved = 0.0;
    for (const auto& s : window) moved = std::max(moved, (s.second - v.ee()).norm());
    if (moved < cfg.settle_motion_m) break;
  }
  return (v.ee() - goal).norm();
}

/// Finishes a record whose goal was committed (or planned, known map) and flown to `arrival`.
inline void finishFlight(Vehicle& v, const FlightConfig& cfg, const World& w, double arrival, double* now,
                         FlightRecord* rec) {
  rec->arrival_s = arrival;
  rec->ee_error_m = settleAndMeasure(v, cfg, w.request.goal.position, arrival, now);
  rec->success = rec->ee_error_m <= cfg.ee_tolerance_m;
  if (rec->success) {
    rec->outcome = "success";
  } else if (arrival + cfg.settle_window_s > cfg.max_sim_s + cfg.settle_timeout_s) {
    // Measured before the robot could arrive (the settling wait ends at the cap): the time cap,
    // not an end-effector error.
    rec->outcome = "TIME_CAP";
    rec->reason = "arrival at " + std::to_string(arrival) + " s, beyond the simulated-time cap " +
                  std::to_string(cfg.max_sim_s) + " s (+ the settle timeout)";
  } else {
    rec->outcome = "EE_ERROR";
    rec->reason = "end-effector " + std::to_string(rec->ee_error_m) + " m from the goal after settling";
  }
}

/// The known-map baseline: one plan on the true map from the start at rest, flown whole.
inline FlightRecord flyKnownMap(const FlightConfig& cfg, const World& w) {
  FlightRecord rec;
  rec.heading_deg = startHeadingDeg(w.request);
  Vehicle v(cfg, w);
  const auto map = am_mapping::OccupancyMap::fromSpec(w.map);
  const CoupledPlanner planner(cfg.robot, cfg.planner);
  const auto wall = std::chrono::steady_clock::now();
  const PlanResult plan = planner.plan(w.request, *map);
  const double solve_s = wallMs(wall) / 1000.0;
  rec.replans = 1;
  rec.replan_ms.push_back(solve_s * 1000.0);
  double now = 0.0;
  if (!plan.ok()) {
    rec.outcome = "PLAN_FAILED";
    rec.reason = std::string(toString(plan.status)) + ": " + plan.reason;
    return rec;
  }
  const double stamp = solve_s + 0.05;  // at rest: as the nodelet stamps a plan from rest
  while (now + v.period() <= solve_s) {
    v.tick(now);
    now += v.period();
  }
  const std::string why = v.offer(plan.trajectory, 1, stamp, now);
  if (!why.empty()) {
    rec.outcome = "REFUSED";
    rec.reason = why;
    return rec;
  }
  rec.committed = 1;
  finishFlight(v, cfg, w, stamp + plan.trajectory.duration(), &now, &rec);
  rec.contact_samples = v.contactSamples();
  rec.min_separation_m = v.minSeparation();
  rec.sim_s = now;
  return rec;
}

}  // namespace am_planning::tools
