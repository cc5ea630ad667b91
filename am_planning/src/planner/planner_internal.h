// Planner internals (private to src/planner, not installed): the PlanRun class that runs one
// CoupledPlanner::plan() call stage by stage, the end-configuration types, and the small helpers
// the stage files share. Stages: 1 planner_checks.cpp, 2 planner_end_config.cpp, 3
// planner_corridor.cpp (+ planner_clearance.cpp), 4 planner_solve.cpp (+ planner_nlp_solve.cpp,
// planner_slsqp.cpp, planner_time_allocation.cpp), 5 planner_verify.cpp; the pipeline itself is
// in planner.cpp.
#pragma once

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "am_planning/planner/coupled_nlp.h"
#include "am_planning/planner/planner.h"
#include "am_planning/safety/trajectory_audit.h"

namespace am_planning::detail {

using Clock = std::chrono::steady_clock;
inline double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

inline double wrapToPi(double a) { return std::atan2(std::sin(a), std::cos(a)); }

inline Eigen::Matrix3d rotZ(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

inline bool finite(const Eigen::MatrixXd& m) { return m.allFinite(); }

/// World hull points at one state: vertices, plus points along every vertex pair (a web that
/// covers edges and diagonals of the hull), spaced at most `spacing`. (planner_end_config.cpp)
std::vector<Eigen::Vector3d> hullProbePoints(const RobotConfig& robot, const Eigen::Vector3d& x, const Eigen::Matrix3d& R,
                                             const JointVector& theta, double spacing);

/// "[x, y, z]" with three decimals, for the reasons (planner_checks.cpp).
std::string vecStr(const Eigen::Vector3d& v);

// Obstacle queries (planner_geometry.cpp): against the map's boxes when its geometry is exact
// (OccupancyMap::exactGeometry), else against its occupied voxels.
/// Whether p lies in an obstacle.
bool occupiedAt(const am_mapping::OccupancyMap& map, const Eigen::Vector3d& p);
/// Distance (m) from p to the nearest obstacle, capped at `cap`.
double obstacleDistance(const am_mapping::OccupancyMap& map, const Eigen::Vector3d& p, double cap);
/// Whether the hull at body position x, attitude R and joints theta meets an obstacle: exact
/// geometry, the hull against each box (exact); voxels, a probe point (hullProbePoints, half a
/// voxel apart) in an occupied voxel. *where gets a point of the contact.
bool hullMeetsObstacle(const am_mapping::OccupancyMap& map, const RobotConfig& robot, const Eigen::Vector3d& x,
                       const Eigen::Matrix3d& R, const JointVector& theta, Eigen::Vector3d* where);

/// A candidate end configuration of the pitch-pitch arm (hover at the goal; the closed form).
struct EndCandidate {
  double yaw, theta1, theta2;
  double score;  ///< s, time the slowest of the yaw/joint moves needs at its rate limit
  double tie;    ///< s, sum of those times: among equal scores, the smaller total move
};

struct EndChoice {
  PlanStatus status{PlanStatus::kSuccess};
  std::string reason;
  FinalConfigMap map;
  Eigen::VectorXd p0;  ///< initial parameters
  Eigen::Vector3d body_goal;
  double yaw{0.0};
  JointVector theta;  ///< rad
};

/// The initial guess of an NLP over the whole corridor (PlanRun::initialGuess).
struct InitialGuess {
  std::vector<double> durations;           ///< s, one per segment
  std::vector<Eigen::Vector3d> waypoints;  ///< m, the n - 1 interior waypoints
  std::vector<double> yaws;                ///< rad, at the interior waypoints
  std::vector<JointVector> joints;     ///< rad, at the interior waypoints
  double T_total{0.0};                     ///< s
};

/// One coupled NLP: a run of corridor segments with its guess, from `head` to the end-effector
/// goal or, for a look-ahead window, to `window_end` (see NlpSetup::window_end).
struct NlpProblem {
  std::vector<am_mapping::Polyhedron> polys;
  std::vector<double> durations;           ///< s, guess, one per segment
  std::vector<Eigen::Vector3d> waypoints;  ///< m, guess, interior
  std::vector<double> yaws;                ///< rad, guess, interior
  std::vector<JointVector> joints;     ///< rad, guess, interior
  StartState head;
  std::optional<StartState> window_end;
  int keep{0};  ///< with window_end: the leading segments that are kept (and verified)
};

/// A verified NLP solution.
struct NlpSolution {
  CoupledTrajectory trajectory;
  Eigen::VectorXd z;
  DenseCheck dense;  ///< its 1 ms dense check
  double cost_x{0.0}, cost_psi{0.0}, cost_theta{0.0};
};

struct SolveWindow;

class PlanRun {
 public:
  PlanRun(const RobotConfig& robot, const PlannerConfig& cfg, const PlanRequest& req, const am_mapping::OccupancyMap& map,
          const CorridorBuilderSet* builders, const CoupledPlanner::DiagnosticsSink* diagnostics = nullptr)
      : robot_(robot),
        cfg_(cfg),
        req_(req),
        map_(map),
        builders_(builders),
        diagnostics_(diagnostics != nullptr && *diagnostics ? diagnostics : nullptr),
        t0_(Clock::now()) {}

  /// The whole pipeline (planner.cpp): stages 1-5 in order, more segments on a failed solve.
  PlanResult run();

 private:
  PlanResult fail(PlanStatus s, const std::string& why) {
    result_.status = s;
    result_.reason = why;
    result_.trajectory = CoupledTrajectory();
    result_.stats.total_time_ms = msSince(t0_);
    return result_;
  }
  double remaining() const { return cfg_.max_solve_time_s - msSince(t0_) / 1000.0; }
  /// True when a diagnostics sink is set (format nothing otherwise).
  bool diagnosing() const { return diagnostics_ != nullptr; }
  /// One printf-style diagnostic line to the sink, if any (planner.cpp).
  void diagnose(const char* format, ...) const __attribute__((format(printf, 2, 3)));

  // Stage 1 (planner_checks.cpp). checkInputs() returns kSuccess, or the status and in *why
  // the reason of the first check that refuses the input.
  PlanStatus checkInputs(std::string* why) const;
  std::string checkRequest() const;
  // Stage 2 (planner_end_config.cpp).
  EndChoice chooseEnd() const;
  class EndChooser;  ///< chooseEnd()'s state and steps (the pitch-pitch arm's closed form)
  /// The end configuration of any other arm, by numeric search (planner_end_search.cpp).
  EndChoice searchEnd() const;
  /// Whether the end pose (yaw, joints th; *body gets its multirotor position) is clear
  /// (endPoseClear) and its hull, with the end-effector goal, can be held by the corridor's
  /// last polyhedron (CorridorBuilder::holdsAround). `why` (optional) gets the reason if not.
  bool endPoseFree(double yaw, const JointVector& th, double clearance, Eigen::Vector3d* body,
                   std::string* why = nullptr) const;
  /// In the map bounds, no hull probe in an occupied voxel, every hull vertex `clearance` plus
  /// the safety margin from obstacles (the sphere envelope: its radius instead).
  bool endPoseClear(double yaw, const JointVector& th, double clearance, Eigen::Vector3d* body,
                    std::string* why) const;
  /// The points the last polyhedron must hold: the hull at the end pose and the EE goal.
  std::vector<Eigen::Vector3d> goalKeepPoints(const Eigen::Vector3d& body, double yaw, const JointVector& theta) const;
  // Stage 3 (planner_corridor.cpp): fills result_.corridor and its stats; kSuccess, or the
  // status and in *why the reason.
  PlanStatus buildCorridor(const EndChoice& end, std::string* why);
  /// The corridor requests to try in turn (buildCorridor): with the pre-approach, then without.
  std::vector<am_mapping::CorridorRequest> corridorRequests(const EndChoice& end) const;
  /// result_.corridor from the first of `requests` whose decomposition does not fail (each
  /// with a moving start's predicted hulls first); returns the request it was built from.
  am_mapping::CorridorRequest buildFirstCorridor(const am_mapping::CorridorBuilder& builder,
                                                 const std::vector<am_mapping::CorridorRequest>& requests);
  /// result_.corridor grown again from `used` with `shapes` when that leaves fewer overlaps
  /// too thin for the hull at the start joints.
  void regrowThinCorridor(const am_mapping::CorridorBuilder& builder, am_mapping::CorridorRequest used,
                          const std::vector<std::vector<Eigen::Vector3d>>& shapes, double hull_margin);
  /// The plan status and in *why the reason of a failed result_.corridor.
  PlanStatus corridorFailure(const std::vector<double>& clearances, std::string* why) const;
  /// Interior waypoints: one inside the overlap of each pair of consecutive polyhedra.
  std::vector<Eigen::Vector3d> wayPoints(const std::vector<am_mapping::Polyhedron>& polys) const;
  // Stage 4 (planner_solve.cpp).
  /// solveOnCorridor(), and on a solver failure once more with the end configuration pinned
  /// (*restarted). *fs / *fr get the status and reason of a failure.
  bool solveWithRestart(const std::vector<am_mapping::Polyhedron>& polys, const std::vector<Eigen::Vector3d>& wps,
                        const EndChoice& end, PlanStatus* fs, std::string* fr, bool* restarted);
  bool solveOnCorridor(const std::vector<am_mapping::Polyhedron>& polys, const std::vector<Eigen::Vector3d>& wps,
                       const EndChoice& end, bool restart, PlanStatus* fail_status, std::string* fail_reason);
  /// The 1 ms check of a solution (of its first `segments` segments when >= 0: a window's kept
  /// part) and of the end-effector goal; empty when it passes, else the reason.
  std::string verify(CoupledNlp& nlp, const Eigen::VectorXd& z, DenseCheck* dc, int segments = -1) const;
  /// Durations from a trapezoidal profile (or the limits, or the cost's optimum, whichever is
  /// slowest; 1.5x slower on a restart), yaw and joints by path length to the end choice.
  InitialGuess initialGuess(const std::vector<Eigen::Vector3d>& wps, const EndChoice& end, bool restart) const;
  /// One coupled NLP: screened sampled rows, SLSQP rounds with dense refinement, verify()
  /// (planner_nlp_solve.cpp).
  bool solveNlp(const NlpProblem& prob, const EndChoice& end, NlpSolution* sol, PlanStatus* fail_status,
                std::string* fail_reason);
  class NlpSolve;  ///< solveNlp()'s state and steps
  /// The NLP setup of this run (robot, config, goal) over `polys` from `start`.
  NlpSetup nlpSetup(const StartState& start, const std::vector<am_mapping::Polyhedron>& polys) const;
  /// The windows in turn, each from the state the previous one kept; then the assembled
  /// trajectory, or the single spline through its waypoints when that verifies too.
  bool solveWindowed(const std::vector<am_mapping::Polyhedron>& polys, const InitialGuess& guess, const EndChoice& end,
                     const std::vector<SolveWindow>& windows, const std::vector<StartState>& rests, PlanStatus* fail_status,
                     std::string* fail_reason);
  /// The single spline through the assembled windows' waypoints and durations (and the last
  /// window's end parameters) into result_ when it verifies; false when it does not.
  bool refitWindows(const std::vector<am_mapping::Polyhedron>& polys, const EndChoice& end,
                    const CoupledTrajectory& assembled, const Eigen::VectorXd& end_params);
  /// The assembled windows into result_, with their own clearance and violation figures.
  void keepAssembled(const CoupledTrajectory& assembled, double min_clearance, double max_violation);
  /// A rest state near interior waypoint j whose level envelope fits `poly` (polyhedron j) with
  /// the NLP's margins; false when none of the tried positions and yaws fits.
  bool restPose(const am_mapping::Polyhedron& poly, const InitialGuess& guess, int j, StartState* rest) const;

  // Stage 5 (planner_verify.cpp).
  /// The exact audit of a solved trajectory (see trajectory_audit.h); empty when it passes.
  std::string auditResult(const CoupledTrajectory& traj, TrajectoryAudit* audit) const;
  /// The audit gate on result_.trajectory, with up to two repairing re-solves; false (and
  /// *fs / *fr set) when the trajectory is refused.
  bool auditAndRepair(const std::vector<am_mapping::Polyhedron>& polys, const std::vector<Eigen::Vector3d>& wps,
                      const EndChoice& end, bool restarted, PlanStatus* fs, std::string* fr);
  /// More segments after a failed solve (planner.cpp).
  void splitLongestSegment(std::vector<am_mapping::Polyhedron>* polys, std::vector<Eigen::Vector3d>* wps,
                           const EndChoice& end) const;

  const RobotConfig& robot_;
  PlannerConfig cfg_;  ///< a copy: an audit repair raises its safety margin for a re-solve
  const PlanRequest& req_;
  const am_mapping::OccupancyMap& map_;
  const CorridorBuilderSet* builders_;  ///< one per search clearance, shared across calls
  const CoupledPlanner::DiagnosticsSink* diagnostics_;  ///< null: no diagnostics
  Clock::time_point t0_;
  PlanResult result_;
};

}  // namespace am_planning::detail
