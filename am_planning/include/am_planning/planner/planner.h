// The coupled planner: end-effector goal -> corridor -> one NLP (NLopt SLSQP) over the flat
// outputs of multirotor and arm -> verified trajectory. ROS-free; Eigen + NLopt + am_mapping core.
// Units: metres, radians, seconds (times in the stats: milliseconds).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "am_mapping/corridor_builder.h"
#include "am_mapping/occupancy_map.h"
#include "am_planning/model/plan_request.h"
#include "am_planning/model/robot_model.h"
#include "am_planning/safety/trajectory_audit.h"
#include "am_planning/trajectory/coupled_trajectory.h"

namespace am_planning {

/// Outcome of a plan. The numeric values equal the am_msgs/PlanResult status constants.
enum class PlanStatus {
  kSuccess = 0,
  kInvalidRequest = 1,
  kGoalOutOfWorkspace = 2,
  kGoalInCollision = 3,
  kStartInCollision = 4,
  kNoCorridor = 5,
  kSolverFailure = 6,
  kIterationLimit = 7,
  kTimeLimit = 8,
};
const char* toString(PlanStatus status);

enum class Envelope { kPolyhedron = 0, kSphere = 1 };  ///< = am_msgs/EeGoal ENVELOPE_*

/// Cost weights of paper eq. (20a): l1 on |jerk|^2, l2 on yaw_rate^2, l3 on |joint_rate|^2, l4 on T.
struct CostWeights {
  double jerk{10.0};
  double yaw_rate{10.0};
  double joint_rate{10.0};
  double time{1.0};
  /// Drawing the yaw to the direction of travel (flying into the unknown: the camera looks where
  /// the robot goes): weight of sum over interior waypoints of (1 - cos(yaw - bearing)), the
  /// bearing being the horizontal direction from the previous waypoint (NlpSetup::heading_ref).
  /// 0 (the default): the yaw is left free.
  double heading{0.0};
};

struct PlannerConfig {
  DynamicLimits limits;
  CostWeights weights;
  Envelope envelope{Envelope::kPolyhedron};
  double sphere_radius{0.60};       ///< m, baseline envelope around the CoM
  double safety_margin{0.0};        ///< m, extra clearance required of the hull to every face
  int position_degree{5};
  int yaw_degree{3};
  int joint_degree{3};
  int max_iterations{500};          ///< SLSQP evaluations per solve (one solve per refinement round)
  /// s, wall-clock cap of one planning call. The outcome then depends on the machine's speed
  /// and load: tests and tools that must be reproducible set it (and corridor.jps_time_limit_s)
  /// generously, e.g. am_plan --max-time.
  double max_solve_time_s{2.0};
  int max_extra_segments{3};        ///< retries with more segments when infeasible
  /// Windowed solve, so the NLP's cost grows about linearly with the corridor: a corridor of
  /// more than window_segments polyhedra is solved as a sequence of coupled NLPs over
  /// window_segments consecutive segments each. A window starts in the state the previous one
  /// reached, ends at rest at the guess waypoint after its last segment (a look-ahead that can
  /// always brake), and keeps only its first window_commit segments; the last window ends at
  /// the end-effector goal and keeps all. 0 = always one NLP over the whole corridor.
  /// The assembled trajectory is C^2 in position and C^1 in yaw and joints at the commit points
  /// (the continuity of the paper's eq. 20i-k), C^4 / C^2 elsewhere; plan() first tries the one
  /// MINCO spline through the same waypoints and durations (C^4 everywhere) and keeps it when it
  /// passes the same dense check. Must be 0 or >= 2, with 1 <= window_commit < window_segments.
  int window_segments{4};
  int window_commit{2};
  /// The exact audit that gates every success (every 10 ms and at T; see TrajectoryAudit).
  /// audit.separation_m is the clearance (m) the hull must keep from the true geometry
  /// (boxes and occupied voxels); a shortfall is repaired by re-solving with a larger margin.
  AuditTolerances audit;
  am_mapping::CorridorConfig corridor;
  /// m; the tightest path-search clearance the polyhedron tries (searchClearances()); 0 derives
  /// it from the robot hull; corridor.inflation_radius or more searches only once.
  double min_search_clearance{0.0};
  /// Empty when valid, else the reason naming the field and value.
  std::string validate() const;
};

/// The start state of a replan from a reference state of a trajectory (all its derivatives).
inline StartState startStateFrom(const CoupledState& s) {
  StartState start;
  start.position = s.position;
  start.velocity = s.velocity;
  start.acceleration = s.acceleration;
  start.yaw = s.yaw;
  start.yaw_rate = s.yaw_rate;
  start.joints = s.joints;
  start.joint_rates = s.joint_rates;
  return start;
}

struct PlanStats {
  double corridor_time_ms{0.0};
  double nlp_time_ms{0.0};
  double total_time_ms{0.0};
  int iterations{0};     ///< SLSQP evaluations over all rounds
  int segments{0};
  int refinements{0};    ///< dense-check refinement rounds
  double cost_x{0.0};      ///< integral |jerk|^2 dt (unweighted)
  double cost_psi{0.0};    ///< integral yaw_rate^2 dt
  double cost_theta{0.0};  ///< integral |joint_rate|^2 dt
  double arrival_time_s{0.0};
  double path_length_m{0.0};
  double min_clearance_m{0.0};  ///< smallest signed distance of the hull to the corridor faces
  double max_violation{0.0};    ///< largest violation of any constraint of the result
  /// m, the path-search clearance (corridor inflation) of the corridor used, or of the last
  /// one tried when none was found; see searchClearances().
  double search_clearance_m{0.0};
  int corridor_attempts{0};     ///< corridors searched (one per search clearance tried)
  /// True when the corridor was grown again holding the hull along its segments, because an
  /// overlap of the first one was too thin for the hull at any yaw (CorridorRequest::path_shapes).
  bool corridor_regrown{false};
  /// The exact audit of the returned trajectory (every 10 ms and at T; hull against the
  /// map's boxes and occupied voxels). A success always passed it; after a failure it is the
  /// audit of the last rejected candidate, if any (samples == 0 when none was audited).
  TrajectoryAudit audit;
  std::string audit_violation;  ///< the audit's first finding under config.audit ("" when it passed)
  int audit_repairs{0};  ///< re-solves with a larger margin after an audit finding
  double audit_time_ms{0.0};  ///< time spent in the exact audit(s), part of total_time_ms
  /// Windows of the windowed solve that produced the result (0: one NLP over the corridor).
  int windows{0};
  /// True when a windowed result was replaced by the single MINCO spline through its waypoints
  /// and durations (C^4 everywhere), which passed the same dense check.
  bool window_refit{false};
};

struct PlanResult {
  PlanStatus status{PlanStatus::kSolverFailure};
  std::string reason;
  CoupledTrajectory trajectory;          ///< valid only when ok()
  am_mapping::CorridorResult corridor;   ///< the corridor used (or the failed attempt)
  PlanStats stats;
  bool ok() const { return status == PlanStatus::kSuccess; }
};

/// The path-search clearances (m) plan() tries in order, generous to tight, until a corridor is
/// found (src/planner/planner_clearance.cpp). The sphere baseline searches at
/// max(corridor.inflation_radius, sphere_radius) only. The polyhedron starts at
/// corridor.inflation_radius and steps down by 0.05 m to the smallest clearance the hull can
/// pass with in some attitude: half the smaller of its narrowest horizontal width over yaw and
/// its height (hull at `joints`, level), plus the safety margin, and never below one map voxel
/// (`resolution`); a clearance under that could only yield corridors the hull does not fit.
/// A positive config.min_search_clearance replaces that tightest value.
std::vector<double> searchClearances(const RobotConfig& robot, const PlannerConfig& config, const JointVector& joints,
                                     double resolution);

/// Corridor builders, one per search clearance, made on first use and then kept: each caches
/// the grids it derives from a map (inflated, surface) per map revision. Thread-safe.
class CorridorBuilderSet {
 public:
  explicit CorridorBuilderSet(const am_mapping::CorridorConfig& base) : base_(base) {}
  /// The builder searching at `clearance` (m; rounded to 1 mm). Throws std::invalid_argument
  /// (CorridorConfig::validate()'s reason) for an invalid config.
  std::shared_ptr<const am_mapping::CorridorBuilder> get(double clearance) const;

 private:
  am_mapping::CorridorConfig base_;
  mutable std::mutex mutex_;
  mutable std::map<long, std::shared_ptr<const am_mapping::CorridorBuilder>> builders_;
};

/// plan() pipeline (src/planner/planner.cpp, coupled_nlp.cpp):
///  1. checks: config/request (kInvalidRequest), start hull in an occupied voxel or outside the
///     map (kStartInCollision), goal outside the map / unreachable direction (kGoalOutOfWorkspace),
///     goal point occupied or no collision-free hover pose reaching it (kGoalInCollision);
///  2. end configuration [yaw_T, theta_T] from closed-form 2-link IK, candidates scored by the
///     yaw/joint motion time and checked against the map, the cheapest accepted only when its
///     hull is clear and the corridor's last polyhedron can hold it (CorridorBuilder::holdsAround;
///     else the next; none left: kGoalInCollision); body goal x_ed - Rz(yaw_T) p_ee(theta_T);
///     a direction range is sampled with a margin inside its bounds except at a bound of -1 / 1
///     (so the axis of a range around it, e.g. into a recess, is a candidate);
///  3. corridor (CorridorBuilder) with the start and goal hulls as keep points (for the hull
///     envelope with a direction goal also the end hull moved back 0.25-0.6 m along the
///     approach axis when that straight move is free: the last polyhedron then holds the whole
///     entry into a recess; without it when that polyhedron cannot be grown), searched at each
///     of searchClearances() in turn until one is found (kNoCorridor / kTimeLimit when the
///     tightest fails too; PlanStats::search_clearance_m says which was used); a moving start also
///     keeps its hull 0.15-0.45 s ahead along the current motion in the first polyhedron (so no
///     face touches the start hull on the side it moves to), falling back to the plain start;
///  4. reduced NLP (CoupledNlp, MINCO splines; variables = waypoints, durations, free end
///     parameters) by NLopt LD_SLSQP on screened sampled rows, rows re-chosen and samples added
///     where a 10 ms dense check finds violations, re-solved; kSolverFailure / kIterationLimit /
///     kTimeLimit; a solve that ends infeasible is restarted on the same segments with the end
///     configuration pinned at the closed-form choice and a 1.5x slower time allocation (this
///     rescues e.g. in-flight replans near the goal, where the free end configuration lures
///     SLSQP into a too-short T with a rate limit violated), then retried with up to
///     max_extra_segments more segments. SLSQP works in log-durations with the objective
///     relative to its initial value. A corridor of more than window_segments polyhedra is
///     solved window by window (the same coupled NLP over window_segments segments each, from
///     the state the previous window kept to a rest pose that fits the look-ahead's last
///     polyhedron; the last window to the goal), so the work grows about linearly with the
///     corridor; the assembled trajectory is replaced by the one C^4 spline through its
///     waypoints and durations when that passes the same verification (PlanStats::windows,
///     window_refit);
///  5. final verification at 1 ms (limits, hull in the corridor, end-effector goal) and the
///     exact audit against the map (rotated hull every 10 ms against boxes and occupied voxels,
///     repaired by re-solving with a larger margin). Only an audited trajectory is a success.
/// plan() is const and keeps all state on its own stack: safe to call from several threads
/// on one map (the map must not change during the call). The only state kept across calls is
/// the corridor builder's grids derived from the map (inflated and surface voxels), cached per
/// map revision behind a mutex (revisions are process-wide unique, so any map may be passed).
class CoupledPlanner {
 public:
  /// Receives the solver's diagnostic lines (initial time allocation, each SLSQP round: exit
  /// code, evaluations, rows, dense-check violation and clearance, T; the violated rows).
  /// Called on the thread that runs plan().
  using DiagnosticsSink = std::function<void(const std::string& line)>;

  CoupledPlanner(const RobotConfig& robot, const PlannerConfig& config);
  /// Sets (or, with an empty function, clears) the sink of diagnostic lines; set it before
  /// plan() is called, not while it runs. Without a sink no diagnostics are formatted.
  void setDiagnostics(DiagnosticsSink sink) { diagnostics_ = std::make_shared<const DiagnosticsSink>(std::move(sink)); }
  /// Plans on `map` (read-only; the caller keeps it alive and unchanged during the call).
  PlanResult plan(const PlanRequest& request, const am_mapping::OccupancyMap& map) const;
  const RobotConfig& robot() const { return robot_; }
  const PlannerConfig& config() const { return config_; }
  /// A copy for one replan (sharing the corridor caches): its calls stop after
  /// `max_solve_time_s` of wall clock and its yaw is drawn to the direction of travel with
  /// `heading_weight` (CostWeights::heading); its safety margin is at least `min_safety_margin` (m).
  CoupledPlanner forReplan(double max_solve_time_s, double heading_weight, double min_safety_margin = 0.0) const {
    CoupledPlanner replanner(*this);
    replanner.config_.max_solve_time_s = max_solve_time_s;
    replanner.config_.weights.heading = heading_weight;
    replanner.config_.safety_margin = std::max(replanner.config_.safety_margin, min_safety_margin);
    return replanner;
  }

 private:
  RobotConfig robot_;
  PlannerConfig config_;
  /// One builder per search clearance, shared by every call (and by copies of the planner).
  std::shared_ptr<const CorridorBuilderSet> corridor_builders_;
  std::shared_ptr<const DiagnosticsSink> diagnostics_;  ///< null or empty: no diagnostics
};

}  // namespace am_planning
