// The online flight of am_bench_online (see online_flight.h for the loop and what is charged
// to simulated time): sensor -> map -> RecedingHorizon -> sampler -> simulator, ROS-free.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "online_flight.h"

namespace am_planning::tools {

/// One goal flown from an empty map with one sensor. fly() once.
class OnlineRun {
 public:
  OnlineRun(const FlightConfig& cfg, const SensorSetup& sensor, const World& w, bool snapshots)
      : cfg_(cfg),
        setup_(sensor),
        world_(w),
        vehicle_(cfg, w),
        map_(w.map.bounds_min, w.map.bounds_max, cfg.map_resolution_m),
        truth_(w.map.boxes, nullptr),
        sensor_(sensor.config, 1),
        planner_(cfg.robot, cfg.planner),
        horizon_(cfg.robot, horizonFor(cfg.horizon, sensor)),
        snapshots_(snapshots) {
    insert_.max_range = sensor.config.max_range;
    rec_.heading_deg = startHeadingDeg(w.request);
  }

  /// The receding horizon of the planning nodelet with this sensor: its view (online/sensor/,
  /// sensor.yaml's model as the launch files load it).
  static RecedingHorizonConfig horizonFor(RecedingHorizonConfig h, const SensorSetup& sensor) {
    h.view = sensor.config.view(sensor.T_B_S);
    return h;
  }

  FlightRecord fly() {
    const auto wall = std::chrono::steady_clock::now();
    markBubble();
    horizon_.start(1, world_.request.goal, 0.0);
    double now = 0.0;
    while (now < cfg_.max_sim_s && !failed_ && !goal_committed_) {
      if (has_pending_ && now >= pending_done_) deliverPending(now);
      if (goal_committed_) break;
      if (now >= next_scan_) scan(now);
      if (!has_pending_ && (now >= next_replan_ || changed_in_front_)) startReplan(now);
      std::string why;
      if (!failed_ && horizon_.check(now, &why) == OnlineOutcome::kNoProgress) fail("NO_PROGRESS", why);
      const int contacts_before = vehicle_.contactSamples();
      vehicle_.tick(now);
      if (cfg_.verbose && contacts_before == 0 && vehicle_.contactSamples() > 0) explainContact(now);
      now += vehicle_.period();
    }
    if (goal_committed_) {
      finishFlight(vehicle_, cfg_, world_, arrival_, &now, &rec_);
    } else if (!failed_) {
      fail("TIME_CAP", "simulated time cap " + std::to_string(cfg_.max_sim_s) + " s reached");
    }
    rec_.contact_samples = vehicle_.contactSamples();
    rec_.min_separation_m = vehicle_.minSeparation();
    rec_.sim_s = now;
    if (cfg_.verbose) {
      double sum[3] = {0, 0, 0};
      for (double v : rec_.sensor_ms) sum[0] += v;
      for (double v : rec_.insert_ms) sum[1] += v;
      for (double v : rec_.replan_ms) sum[2] += v;
      std::fprintf(stderr, "%s %s: %s, %.1f s simulated in %.1f s wall: sensor %.1f s, insert %.1f s, replans %.1f s\n",
                   world_.name.c_str(), setup_.name.c_str(), rec_.outcome.c_str(), now, wallMs(wall) / 1000.0,
                   sum[0] / 1000, sum[1] / 1000, sum[2] / 1000);
    }
    return std::move(rec_);
  }

 private:
  void fail(const std::string& outcome, const std::string& why) {
    failed_ = true;
    rec_.outcome = outcome;
    rec_.reason = why;
  }

  /// --verbose: the first contact of the flown hull, against the map the robot flies on.
  void explainContact(double now) {
    const CoupledState ref = horizon_.committed().sample(cfg_.robot, now - horizon_.committedStart());
    std::fprintf(stderr, "  contact at t %.2f: reference joints %.3f %.3f, measured %.3f %.3f\n", now, ref.joints(0),
                 ref.joints(1), vehicle_.state().joints(0), vehicle_.state().joints(1));
    const auto grid = map_.blockedGrid();
    const std::vector<Eigen::Vector3d> hull = vehicle_.hull();
    for (const auto& box : world_.map.boxes) {
      if (hullBoxSeparation(hull, box) > 0.0) continue;
      std::fprintf(stderr, "  box (%.3f %.3f %.3f)-(%.3f %.3f %.3f) touched; its points (2 cm grid) in the hull:\n",
                   box.min.x(),
                   box.min.y(), box.min.z(), box.max.x(), box.max.y(), box.max.z());
      const Eigen::Vector3d c = vehicle_.state().position;
      int shown = 0;
      for (double x = box.min.x(); x <= box.max.x() && shown < 12; x += 0.02)
        for (double y = box.min.y(); y <= box.max.y() && shown < 12; y += 0.02)
          for (double z = box.min.z(); z <= box.max.z() && shown < 12; z += 0.02) {
            const Eigen::Vector3d q(x, y, z);
            if ((q - c).norm() > 0.8) continue;
            am_mapping::BoxObstacle tiny{q - Eigen::Vector3d::Constant(1e-3), q + Eigen::Vector3d::Constant(1e-3)};
            if (hullBoxSeparation(hull, tiny) > 0.0) continue;
            ++shown;
            std::fprintf(stderr, "    box point (%.3f %.3f %.3f) in the hull: cell blocked %d occupied %d\n", x, y, z,
                         int(grid->blockedAt(q)), int(map_.isOccupied(q)));
          }
    }
  }

  /// The free bubble, as the mapping nodelet marks it at the first odometry (free_bubble_radius,
  /// stack.launch's 1.0 m with sensing): every unobserved voxel within the radius of the body.
  /// The bubble is the operator's word that the take-off space is free, so here it holds only
  /// voxels that share no volume with a true box (a box within it would be marked free, and a
  /// lidar, which sees nothing below -7 deg, would never correct that).
  void markBubble() {
    const double half = 0.5 * cfg_.map_resolution_m;
    map_.markFreeSphere(world_.request.start.position, cfg_.bubble_radius_m, [&](const Eigen::Vector3d& c) {
      std::vector<Eigen::Vector3d> cube;
      for (int k = 0; k < 8; ++k)
        cube.push_back(c + half * Eigen::Vector3d(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1));
      for (const auto& box : world_.map.boxes)
        if (hullBoxSeparation(cube, box) <= 0.0) return true;
      return false;
    });
  }

  /// One sensor frame from the simulated pose, inserted at once; then the nodelet's
  /// map-change check: does the rest of the optimistic plan meet the map now?
  void scan(double now) {
    const double period = 1.0 / setup_.config.rate_hz;
    next_scan_ = std::max(next_scan_ + period, now + 0.5 * period);
    const Eigen::Isometry3d T_W_S = vehicle_.pose() * setup_.T_B_S;
    auto wall = std::chrono::steady_clock::now();
    const SensorFrame frame = sensor_.scan(T_W_S, truth_);
    rec_.sensor_ms.push_back(wallMs(wall));
    std::vector<Eigen::Vector3d> pts;
    pts.reserve(frame.points.size());
    for (const auto& p : frame.points) pts.push_back(T_W_S * p.cast<double>());
    wall = std::chrono::steady_clock::now();
    map_.insertCloud(pts, T_W_S.translation(), insert_);
    rec_.insert_ms.push_back(wallMs(wall));
    if (optimistic_.empty() || !horizon_.active()) return;
    const double t = now - optimistic_start_;
    if (t >= optimistic_.duration()) return;
    if (firstMapCollision(cfg_.robot, optimistic_, std::max(0.0, t), optimistic_.duration(), map_).collides)
      changed_in_front_ = true;
  }

  struct Start {
    StartState start;
    bool in_motion{false};
  };

  /// planning_messages.cpp chooseStart: the committed reference at t0 while the robot is near
  /// it (at rest exactly once it has ended), else the measured state at rest.
  Start startAt(double t0) const {
    Start c;
    const CoupledTrajectory& flown = horizon_.committed();
    const SimState& s = vehicle_.state();
    if (!flown.empty()) {
      const double t = std::max(0.0, t0 - horizon_.committedStart());
      const CoupledState ref = flown.sample(cfg_.robot, t);
      if ((ref.position - s.position).norm() <= cfg_.reference_tolerance_m) {
        c.in_motion = t < flown.duration();
        c.start = startStateFrom(ref);
        if (!c.in_motion) {
          c.start.velocity.setZero();
          c.start.acceleration.setZero();
          c.start.yaw_rate = 0.0;
          c.start.joint_rates.setZero();
        }
        return c;
      }
    }
    c.start.position = s.position;
    c.start.yaw = s.yaw;
    c.start.joints = s.joints;
    return c;
  }

  /// planning_online.cpp replan(): plans (wall clock measured), its result due at now + solve.
  void startReplan(double now) {
    next_replan_ = now + cfg_.horizon.replan_period_s;
    changed_in_front_ = false;
    const double t0 = now + std::max(cfg_.horizon.lead_time_s, horizon_.leadTime());
    const Start start = startAt(t0);
    const auto wall = std::chrono::steady_clock::now();
    OnlineStep step = horizon_.replan(planner_, start.start, t0, map_);
    const double ms = wallMs(wall);
    if (!step.planned) return;  // a move to look is flown: nothing was planned
    horizon_.recordLatency(ms / 1000.0);  // planning_online.cpp: the whole replan's latency
    ++rec_.replans;
    rec_.replan_ms.push_back(ms);
    if (start.in_motion) rec_.replan_in_flight_ms.push_back(ms);
    if (cfg_.verbose && rec_.replans == 1)
      std::fprintf(stderr, "%s: start (%.2f %.2f %.2f) goal (%.2f %.2f %.2f)\n", world_.name.c_str(),
                   world_.request.start.position.x(), world_.request.start.position.y(), world_.request.start.position.z(),
                   world_.request.goal.position.x(), world_.request.goal.position.y(), world_.request.goal.position.z());
    if (cfg_.verbose)
      std::fprintf(stderr, "  plan %s: corridor %.1f ms (%d searches) nlp %.1f ms audit %.1f ms, %d windows\n",
                   toString(step.plan.status), step.plan.stats.corridor_time_ms, step.plan.stats.corridor_attempts,
                   step.plan.stats.nlp_time_ms, step.plan.stats.audit_time_ms, step.plan.stats.windows);
    if (cfg_.verbose)
      std::fprintf(stderr, "%s %s t %.2f t0 %.2f %s ms %.1f at (%.2f %.2f %.2f) commit %d t_c %.2f/%.2f cell (%.2f %.2f %.2f)%s: %s\n",
                   world_.name.c_str(), setup_.name.c_str(), now, t0, start.in_motion ? "moving" : "rest", ms,
                   vehicle_.state().position.x(), vehicle_.state().position.y(), vehicle_.state().position.z(),
                   int(step.commit), step.commitment.t_commit,
                   step.plan.ok() ? step.plan.trajectory.duration() : 0.0, step.commitment.contact_cell.x(),
                   step.commitment.contact_cell.y(), step.commitment.contact_cell.z(),
                   map_.isOccupied(step.commitment.contact_cell) ? " occupied" : "", step.reason.c_str());
    if (step.outcome == OnlineOutcome::kGoalOccupied) return fail("GOAL_OCCUPIED", step.reason);
    if (!step.commit) {
      ++rec_.no_commit;
      return;
    }
    pending_grid_ = map_.blockedGrid();  // the revision it was committed on (unchanged since)
    pending_ = std::move(step);
    pending_done_ = now + ms / 1000.0;
    pending_in_motion_ = start.in_motion;
    has_pending_ = true;
  }

  /// planning_online.cpp deliver(): late results are refused while the robot moves; from rest
  /// the start is moved to 50 ms after the result.
  void deliverPending(double now) {
    has_pending_ = false;
    if (pending_in_motion_ && pending_done_ > pending_.t0) {
      ++rec_.late;
      if (cfg_.verbose) std::fprintf(stderr, "  late: done %.3f > t0 %.3f\n", pending_done_, pending_.t0);
      return;
    }
    if (!pending_in_motion_) pending_.t0 = std::max(pending_.t0, pending_done_ + 0.05);
    const std::string why = vehicle_.offer(pending_.commitment.trajectory, ++plan_id_, pending_.t0, now);
    if (cfg_.verbose && !why.empty()) std::fprintf(stderr, "  refused: %s\n", why.c_str());
    if (!why.empty()) {
      ++rec_.refused;
      rec_.reason = "bridge refused plan " + std::to_string(plan_id_) + ": " + why;
      return;
    }
    horizon_.accept(pending_);
    ++rec_.committed;
    const CoupledTrajectory& c = pending_.commitment.trajectory;
    if (firstBlockedContact(cfg_.robot, c, 0.0, c.duration(), *pending_grid_, cfg_.audit_dt_s, 0.0).collides)
      ++rec_.committed_into_unknown;
    optimistic_ = pending_.plan.trajectory;
    optimistic_start_ = pending_.t0;
    if (snapshots_) snapshot(now);
    if (pending_.outcome == OnlineOutcome::kCommittedToGoal) {
      goal_committed_ = true;
      arrival_ = pending_.t0 + c.duration();
      horizon_.finish();
    }
  }

  /// The map and the plan now (for the map-growth figure).
  void snapshot(double now) {
    Snapshot s;
    s.t = now;
    s.position = vehicle_.state().position;
    s.occupied = map_.occupiedVoxelCentres();
    const am_mapping::VoxelGrid& g = *pending_grid_;
    const Eigen::Vector3i cc = g.cellAt(s.position);
    for (int y = 0; y < g.size.y(); ++y)
      for (int x = 0; x < g.size.x(); ++x)
        if (!g.blocked(Eigen::Vector3i(x, y, cc.z()))) s.known_free.push_back(g.centre(Eigen::Vector3i(x, y, cc.z())).head<2>());
    const CoupledTrajectory& c = pending_.commitment.trajectory;
    for (double t = 0.0; t <= c.duration(); t += 0.1) s.committed.push_back(c.sample(cfg_.robot, t).position);
    const CoupledTrajectory& p = pending_.plan.trajectory;
    if (!pending_.commitment.whole_plan)
      for (double t = pending_.commitment.t_commit; t <= p.duration(); t += 0.1)
        s.optimistic.push_back(p.sample(cfg_.robot, t).position);
    rec_.snapshots.push_back(std::move(s));
  }

  const FlightConfig& cfg_;
  const SensorSetup& setup_;
  const World& world_;
  Vehicle vehicle_;
  am_mapping::OccupancyMap map_;
  SimulatedWorld truth_;
  DepthSensor sensor_;
  CoupledPlanner planner_;
  RecedingHorizon horizon_;
  am_mapping::CloudInsertConfig insert_;
  bool snapshots_;
  FlightRecord rec_;

  double next_scan_{0.0}, next_replan_{0.0};
  bool changed_in_front_{false}, failed_{false}, goal_committed_{false};
  double arrival_{0.0};
  bool has_pending_{false}, pending_in_motion_{false};
  OnlineStep pending_;
  double pending_done_{0.0};
  std::shared_ptr<const am_mapping::VoxelGrid> pending_grid_;
  CoupledTrajectory optimistic_;
  double optimistic_start_{0.0};
  uint32_t plan_id_{0};
};

}  // namespace am_planning::tools
