// Scene-family generators (issue 12): each scene is built around a known collision-free motion
// of the robot hull, verified with the exact hull-vs-box test before the scene is returned.
#include "am_planning/scenes/scene_families.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "am_mapping/jps.h"
#include "am_planning/safety/trajectory_audit.h"

namespace am_planning::families {

bool hullClear(const std::vector<Eigen::Vector3d>& hull, const ObstacleSet& obs, double clearance) {
  for (am_mapping::BoxObstacle b : obs.boxes) {
    b.min.array() -= clearance;
    b.max.array() += clearance;
    if (hullIntersectsBox(hull, b)) return false;
  }
  if (!obs.voxels) return true;
  Eigen::Vector3d lo = hull.front(), hi = hull.front();
  for (const auto& p : hull) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const auto grid = obs.voxels->occupancyGrid();
  const double half = 0.5 * grid->resolution + clearance;
  const Eigen::Vector3i c0 = grid->cellAt(lo.array() - half), c1 = grid->cellAt(hi.array() + half);
  for (int z = c0.z(); z <= c1.z(); ++z)
    for (int y = c0.y(); y <= c1.y(); ++y)
      for (int x = c0.x(); x <= c1.x(); ++x) {
        const Eigen::Vector3i c(x, y, z);
        if (!grid->inside(c)) return false;  // the hull (grown) leaves the map
        if (!grid->blocked(c)) continue;
        am_mapping::BoxObstacle cube;
        cube.min = grid->centre(c).array() - half;
        cube.max = grid->centre(c).array() + half;
        if (hullIntersectsBox(hull, cube)) return false;
      }
  return true;
}

ObstacleSet SceneInstance::obstacles() const {
  ObstacleSet o;
  o.boxes = map.boxes;
  if (map.boxes.empty()) o.voxels = occupancy;
  return o;
}

namespace {

using Rng = std::mt19937;
double uni(Rng& r, double a, double b) { return std::uniform_real_distribution<double>(a, b)(r); }

Eigen::Matrix3d rotZ(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

std::vector<Eigen::Vector3d> levelHull(const RobotConfig& robot, const Eigen::Vector3d& x, double yaw,
                                       const JointVector& joints) {
  std::vector<Eigen::Vector3d> w;
  const Eigen::Matrix3d R = rotZ(yaw);
  for (const auto& v : robotHullVerticesBody(robot, joints)) w.push_back(x + R * v);
  return w;
}

/// A scene frame: world = R(heading) local + origin. Boxes given in the local frame are
/// placed with the heading as their yaw (axis-aligned extents for multiples of pi/2).
struct Frame {
  double heading{0.0};
  Eigen::Vector3d origin{Eigen::Vector3d::Zero()};
  Eigen::Vector3d toWorld(const Eigen::Vector3d& p) const { return rotZ(heading) * p + origin; }
  Eigen::Vector3d dirToWorld(const Eigen::Vector3d& d) const { return rotZ(heading) * d; }
  /// The world-aligned bounds of the local box [lmin, lmax] into spec.
  void worldBounds(const Eigen::Vector3d& lmin, const Eigen::Vector3d& lmax, am_mapping::MapSpec* spec) const {
    spec->bounds_min = spec->bounds_max = toWorld(lmin);
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d p = toWorld({(c & 1) ? lmax.x() : lmin.x(), (c & 2) ? lmax.y() : lmin.y(), (c & 4) ? lmax.z() : lmin.z()});
      spec->bounds_min = spec->bounds_min.cwiseMin(p);
      spec->bounds_max = spec->bounds_max.cwiseMax(p);
    }
  }
  am_mapping::BoxObstacle box(const Eigen::Vector3d& lmin, const Eigen::Vector3d& lmax) const {
    const Eigen::Vector3d c = toWorld(0.5 * (lmin + lmax));
    Eigen::Vector3d h = 0.5 * (lmax - lmin);
    am_mapping::BoxObstacle b;
    const double q = heading / (0.5 * M_PI);
    if (std::abs(q - std::round(q)) < 1e-9) {
      if (static_cast<long>(std::lround(q)) % 2 != 0) std::swap(h.x(), h.y());
    } else {
      b.yaw = heading;
    }
    b.min = c - h;
    b.max = c + h;
    return b;
  }
};

/// Checks the known motion: the level hull at the given yaw and joints every `step` along the
/// polyline keeps `clearance` from the obstacles and stays `bound_margin` inside the bounds.
bool motionClear(const FamilyConfig& cfg, const std::vector<Eigen::Vector3d>& path, double yaw,
                 const JointVector& joints, const ObstacleSet& obs, double clearance,
                 const am_mapping::MapSpec& spec, double bound_margin = 0.4) {
  for (size_t k = 0; k + 1 < path.size(); ++k) {
    const double len = (path[k + 1] - path[k]).norm();
    const int m = std::max(1, static_cast<int>(std::ceil(len / cfg.witness_step)));
    for (int i = (k == 0 ? 0 : 1); i <= m; ++i) {
      const Eigen::Vector3d x = path[k] + (path[k + 1] - path[k]) * (static_cast<double>(i) / m);
      if ((x.array() - bound_margin < spec.bounds_min.array()).any() ||
          (x.array() + bound_margin > spec.bounds_max.array()).any())
        return false;
      if (!hullClear(levelHull(cfg.robot, x, yaw, joints), obs, clearance)) return false;
    }
  }
  return true;
}

double pathLength(const std::vector<Eigen::Vector3d>& p) {
  double l = 0.0;
  for (size_t k = 1; k < p.size(); ++k) l += (p[k] - p[k - 1]).norm();
  return l;
}

/// Fills the request from the known motion: start at rest at its first point, EE goal where
/// the arm is at its last point (direction as given by `mode`).
void setRequest(const FamilyConfig& cfg, SceneInstance* s, double yaw, const JointVector& joints, DirectionMode mode) {
  s->request.start = StartState();
  s->request.start.position = s->witness.front();
  s->request.start.yaw = yaw;
  s->request.start.joints = joints;
  s->request.start.joint_rates = JointVector::Zero(joints.size());
  const ChainPoints k = armForwardKinematics(cfg.robot, joints);
  s->request.goal = EeGoal();
  s->request.goal.position = s->witness.back() + rotZ(yaw) * k.endEffector();
  s->request.goal.mode = mode;
  s->request.goal.direction = (rotZ(yaw) * k.approach).normalized();
  s->route_length_m = pathLength(s->witness);
}

/// The request, and the map rasterized from the scene's boxes.
void finish(const FamilyConfig& cfg, SceneInstance* s, double yaw, const JointVector& joints, DirectionMode mode) {
  setRequest(cfg, s, yaw, joints, mode);
  s->occupancy = am_mapping::OccupancyMap::fromSpec(s->map);
}

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}


SceneInstance blank(const char* family, uint32_t seed, const FamilyConfig& cfg) {
  SceneInstance s;
  s.family = family;
  s.seed = seed;
  s.map.resolution = cfg.resolution;
  return s;
}

[[noreturn]] void giveUp(const char* family, uint32_t seed) {
  throw std::runtime_error(std::string(family) + ": no feasible instance for seed " + std::to_string(seed));
}

/// Local y and z extent of the level hull at yaw `rel` relative to the route heading.
void crossSection(const RobotConfig& robot, double rel, const JointVector& joints, Eigen::Vector2d* ylim,
                  Eigen::Vector2d* zlim) {
  *ylim = Eigen::Vector2d(1e9, -1e9);
  *zlim = Eigen::Vector2d(1e9, -1e9);
  for (const auto& v : levelHull(robot, Eigen::Vector3d::Zero(), rel, joints)) {
    *ylim = Eigen::Vector2d(std::min((*ylim)(0), v.y()), std::max((*ylim)(1), v.y()));
    *zlim = Eigen::Vector2d(std::min((*zlim)(0), v.z()), std::max((*zlim)(1), v.z()));
  }
}

}  // namespace

SceneInstance makeWindow(const FamilyConfig& cfg, uint32_t seed, double sweep) {
  Rng rng(seed);
  const JointVector& joints = cfg.carry_joints;
  // The yaw (relative to the route) with the narrowest cross-section.
  double rel = 0.0, best_w = 1e9;
  Eigen::Vector2d ylim, zlim;
  for (double r : {0.0, M_PI / 4, -M_PI / 4, M_PI / 2}) {
    crossSection(cfg.robot, r, joints, &ylim, &zlim);
    if (ylim(1) - ylim(0) < best_w) best_w = ylim(1) - ylim(0), rel = r;
  }
  crossSection(cfg.robot, rel, joints, &ylim, &zlim);
  const double pad = 2.0 * (cfg.clearance + cfg.resolution) + 0.02;
  const double w_min = ylim(1) - ylim(0) + pad, h_min = zlim(1) - zlim(0) + pad;
  for (int attempt = 0; attempt < cfg.max_attempts; ++attempt) {
    SceneInstance s = blank("window", seed, cfg);
    s.map.bounds_min = Eigen::Vector3d(-3.0, -3.0, 0.0);
    s.map.bounds_max = Eigen::Vector3d(3.0, 3.0, 2.6);
    Frame f;
    f.heading = uni(rng, -M_PI, M_PI);
    f.origin = Eigen::Vector3d(uni(rng, -0.4, 0.4), uni(rng, -0.4, 0.4), 0.0);
    const double sw = std::clamp(sweep + uni(rng, -0.05, 0.05), 0.0, 1.0);
    const double w = 1.2 - sw * (1.2 - w_min);
    const double h = 1.2 - std::clamp(sweep + uni(rng, -0.05, 0.05), 0.0, 1.0) * (1.2 - h_min);
    const double wy = uni(rng, -0.3, 0.3), wz = uni(rng, 0.9, 1.5);
    const double t = 0.1;  // wall half thickness
    const double L = 6.0, top = 2.8;
    s.map.boxes = {f.box({-t, -L, -0.2}, {t, wy - w / 2, top}), f.box({-t, wy + w / 2, -0.2}, {t, L, top}),
                   f.box({-t, wy - w / 2, -0.2}, {t, wy + w / 2, wz - h / 2}),
                   f.box({-t, wy - w / 2, wz + h / 2}, {t, wy + w / 2, top})};
    const double by = wy - 0.5 * (ylim(0) + ylim(1)), bz = wz - 0.5 * (zlim(0) + zlim(1));
    s.witness = {f.toWorld({-2.0, by + uni(rng, -0.4, 0.4), bz + uni(rng, -0.3, 0.3)}), f.toWorld({-0.7, by, bz}),
                 f.toWorld({0.7, by, bz}), f.toWorld({2.0, by + uni(rng, -0.4, 0.4), bz + uni(rng, -0.3, 0.3)})};
    const double yaw = f.heading + rel;
    ObstacleSet obs;
    obs.boxes = s.map.boxes;
    if (!motionClear(cfg, s.witness, yaw, joints, obs, cfg.clearance + cfg.resolution, s.map)) continue;
    s.label = fmt("window %.2fx%.2f m", w, h);
    finish(cfg, &s, yaw, joints, DirectionMode::kNone);
    return s;
  }
  giveUp("window", seed);
}

SceneInstance makeYawedWindow(const FamilyConfig& cfg, double width, double wall_yaw) {
  const JointVector& joints = cfg.carry_joints;
  Eigen::Vector2d ylim, zlim;
  crossSection(cfg.robot, 0.0, joints, &ylim, &zlim);
  SceneInstance s = blank("window_yawed", static_cast<uint32_t>(std::lround(wall_yaw * 1000.0)), cfg);
  Frame f;
  f.heading = wall_yaw;
  f.worldBounds({-3.0, -2.5, 0.0}, {3.0, 2.5, 2.4}, &s.map);
  const double t = 0.15, h = 0.8, wz = 1.2, L = 6.0, top = 2.6;  // wall half thickness, window height and centre
  s.map.boxes = {f.box({-t, -L, -0.2}, {t, -width / 2, top}), f.box({-t, width / 2, -0.2}, {t, L, top}),
                 f.box({-t, -width / 2, -0.2}, {t, width / 2, wz - h / 2}),
                 f.box({-t, -width / 2, wz + h / 2}, {t, width / 2, top})};
  const double by = -0.5 * (ylim(0) + ylim(1)), bz = wz - 0.5 * (zlim(0) + zlim(1));
  const double ee_x = armForwardKinematics(cfg.robot, joints).endEffector().x();
  s.witness = {f.toWorld({-t - 1.5, by, bz}), f.toWorld({t + 1.6 - ee_x, by, bz})};
  const double room = 0.5 * std::min(width - (ylim(1) - ylim(0)), h - (zlim(1) - zlim(0)));
  ObstacleSet obs;
  obs.boxes = s.map.boxes;
  const double clearance = std::min(cfg.clearance, room - 0.005);
  if (clearance < 0.01 || !motionClear(cfg, s.witness, wall_yaw, joints, obs, clearance, s.map, 0.3))
    throw std::runtime_error(fmt("window_yawed: the level hull does not pass a %.2f m window", width));
  s.label = fmt("window %.2fx%.2f m, wall yaw %.3f rad", width, h, wall_yaw);
  finish(cfg, &s, wall_yaw, joints, DirectionMode::kNone);
  return s;
}

const char* toString(RecessKind k) {
  switch (k) {
    case RecessKind::kShelfBay: return "bay";
    case RecessKind::kDeepBay: return "deep bay";
    case RecessKind::kWallHole: return "wall hole";
    case RecessKind::kUnderTable: return "under table";
  }
  return "?";
}

namespace {

/// The boxes of one recess kind in the local frame (the opening at x = 0, the robot on x < 0),
/// the end effector (local) and the label; false when the kind's sizes leave no room.
struct RecessScene {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes;  ///< local (min, max)
  Eigen::Vector3d ee{Eigen::Vector3d::Zero()};
  Eigen::Vector3d lmax{Eigen::Vector3d::Zero()};  ///< local bounds max (min is (-4, -2, 0))
  std::string label;
};

/// Shelf bay, deep bay or wall hole: an opening of W x H at height zb in a block of depth X;
/// a back wall at D (none for a hole through the block).
RecessScene bayScene(double W, double H, double D, double X, double zb, bool back_wall) {
  const double Y = 2.5, top = 2.8;
  RecessScene r;
  r.boxes = {{{0, -Y, -0.2}, {X, Y, zb}}, {{0, -Y, zb + H}, {X, Y, top}}, {{0, -Y, zb}, {X, -W / 2, zb + H}},
             {{0, W / 2, zb}, {X, Y, zb + H}}};
  if (back_wall) r.boxes.push_back({{D, -W / 2, zb}, {X, W / 2, zb + H}});
  r.lmax = Eigen::Vector3d(X + 0.3, 2.0, 2.6);
  return r;
}

const char* recessFamily(RecessKind kind) {
  return kind == RecessKind::kShelfBay   ? "recess"
         : kind == RecessKind::kDeepBay  ? "recess_deep"
         : kind == RecessKind::kWallHole ? "recess_hole"
                                         : "recess_table";
}

/// One random recess in its scene frame, with the arm the robot reaches into it with.
struct RecessDraw {
  Frame f;
  RecessScene rs;
  JointVector joints;
  Eigen::Vector3d pee;  ///< the end effector in the body frame
  // Arm straight out (FamilyConfig::straight_arm: a horizontal approach along the body x axis).
  void straightArm(const FamilyConfig& cfg, double th1) {
    const RobotConfig& robot = cfg.robot;
    joints = th1 * cfg.straight_arm;
    pee = armForwardKinematics(robot, joints).endEffector();
  }
};

void drawShelfBay(const FamilyConfig& cfg, Rng& rng, RecessDraw* d) {
  const double W = uni(rng, 0.45, 0.9), H = uni(rng, 0.3, 0.6), D = uni(rng, 0.3, 0.6), e = uni(rng, 0.0, 0.2);
  d->f.heading = 0.5 * M_PI * std::uniform_int_distribution<int>(0, 3)(rng);
  const double zb = uni(rng, 0.6, 1.4);
  d->rs = bayScene(W, H, D, D + 0.4, zb, true);
  d->straightArm(cfg, uni(rng, 0.4, 0.8));
  const double zee = zb + 0.5 * H + 0.5 * d->pee.z();  // EE .. rotor plane centred in the bay
  d->rs.ee = Eigen::Vector3d(e, uni(rng, -0.1, 0.1) * W, zee);
  d->rs.label = fmt("bay %.2fx%.2fx%.2f m, EE %.2f m in", W, H, D, e);
}

/// The opening the level hull enters (local y and z extents ylim, zlim): W x H, at least
/// w_min x h_min; the end effector e inside.
struct Opening {
  Eigen::Vector2d ylim, zlim;
  double w_min, h_min, W, H, e;
};

void drawUnderTable(Rng& rng, const Opening& o, double pad, RecessDraw* d) {
  // A table top (0.05 m thick) on four legs; the robot flies under it at 0.45-0.8 m, the
  // EE e inside its edge, the hull top (H - h_min) + clearance + one voxel under the top.
  const double Wt = std::max(1.2, o.W + 0.3), Dt = uni(rng, 0.8, 1.2);
  const double zbody = uni(rng, 0.45, 0.8);
  const double zt = zbody + o.zlim(1) + 0.5 * pad + (o.H - o.h_min);
  const double leg = 0.05;
  RecessScene& rs = d->rs;
  rs.boxes = {{{0, -Wt / 2, zt}, {Dt, Wt / 2, zt + 0.05}},
              {{0, -Wt / 2, -0.2}, {leg, -Wt / 2 + leg, zt}},
              {{0, Wt / 2 - leg, -0.2}, {leg, Wt / 2, zt}},
              {{Dt - leg, -Wt / 2, -0.2}, {Dt, -Wt / 2 + leg, zt}},
              {{Dt - leg, Wt / 2 - leg, -0.2}, {Dt, Wt / 2, zt}}};
  rs.lmax = Eigen::Vector3d(Dt + 1.0, 2.0, 2.6);
  rs.ee = Eigen::Vector3d(o.e, uni(rng, -0.1, 0.1), zbody + d->pee.z());
  rs.label = fmt("table %.2fx%.2f m top at %.2f m, EE %.2f m in", Wt, Dt, zt, o.e);
}

void drawDeepBayOrHole(Rng& rng, const Opening& o, bool hole, RecessDraw* d) {
  const double W = o.W, H = o.H, e = o.e;
  const double D = hole ? e + uni(rng, 0.2, 0.5) : e + uni(rng, 0.2, 0.35);
  const double zb = uni(rng, 0.6, 1.2);
  d->rs = bayScene(W, H, D, hole ? D : D + 0.4, zb, !hole);
  if (hole) d->rs.lmax.x() = D + 1.5;  // room behind the wall
  const double zc = zb + 0.5 * H - 0.5 * (o.zlim(0) + o.zlim(1));  // hull centred in the opening
  d->rs.ee = Eigen::Vector3d(e, uni(rng, -0.3, 0.3) * (W - o.w_min), zc + d->pee.z());
  d->rs.label = fmt(hole ? "hole %.2fx%.2f m in a %.2f m wall, EE %.2f m in" : "deep bay %.2fx%.2fx%.2f m, EE %.2f m in",
                    W, H, D, e);
}

void drawOpening(const FamilyConfig& cfg, Rng& rng, RecessKind kind, double sweep, double pad, RecessDraw* d) {
  // The hull enters the opening: sizes from generous (sweep 0) to the smallest the level
  // hull passes with the clearance + one voxel each side (sweep 1); EE 0.2-0.45 m inside.
  d->f.heading = 0.5 * M_PI * std::uniform_int_distribution<int>(0, 3)(rng);
  d->straightArm(cfg, uni(rng, 0.4, 0.8));
  Opening o;
  crossSection(cfg.robot, 0.0, d->joints, &o.ylim, &o.zlim);
  const double sw = std::clamp(sweep + uni(rng, -0.05, 0.05), 0.0, 1.0);
  o.w_min = o.ylim(1) - o.ylim(0) + pad;
  o.h_min = o.zlim(1) - o.zlim(0) + pad;
  o.W = o.w_min + (1.0 - sw) * 0.4;
  o.H = o.h_min + (1.0 - std::clamp(sweep + uni(rng, -0.05, 0.05), 0.0, 1.0)) * 0.3;
  o.e = uni(rng, 0.2, 0.45);
  if (kind == RecessKind::kUnderTable) drawUnderTable(rng, o, pad, d);
  else drawDeepBayOrHole(rng, o, kind == RecessKind::kWallHole, d);
}

/// The goal direction's range (range_direction) or fixed direction, in the label too.
void setRecessDirection(bool range_direction, SceneInstance* s) {
  if (range_direction) {
    // Along the heading within [0.8, 1]; the other two components within +-0.4.
    const Eigen::Vector3d a = s->request.goal.direction;
    for (int c = 0; c < 3; ++c) {
      const bool along = std::abs(a(c)) > 0.5;
      s->request.goal.direction_min(c) = along ? (a(c) > 0 ? 0.8 : -1.0) : -0.4;
      s->request.goal.direction_max(c) = along ? (a(c) > 0 ? 1.0 : -0.8) : 0.4;
    }
    s->label += ", range";
  } else {
    s->label += ", fixed";
  }
}

}  // namespace

SceneInstance makeRecess(const FamilyConfig& cfg, uint32_t seed, bool range_direction, RecessKind kind, double sweep) {
  Rng rng(seed);
  const double slack = cfg.clearance + (cfg.voxel_slack ? cfg.resolution : 0.0);  // m, kept from the boxes
  const double pad = 2.0 * slack + 0.02;
  for (int attempt = 0; attempt < cfg.max_attempts; ++attempt) {
    SceneInstance s = blank(recessFamily(kind), seed, cfg);
    RecessDraw d;
    if (kind == RecessKind::kShelfBay) drawShelfBay(cfg, rng, &d);
    else drawOpening(cfg, rng, kind, sweep, pad, &d);
    const Eigen::Vector3d lmin(-4.0, -2.0, 0.0);
    // Local: the opening at x = 0, the robot on x < 0; world bounds from the local ones.
    d.f.worldBounds(lmin, d.rs.lmax, &s.map);
    for (const auto& [a, b] : d.rs.boxes) s.map.boxes.push_back(d.f.box(a, b));
    const Eigen::Vector3d body = d.rs.ee - d.pee;
    // The known motion: from a random start to a pre-approach 1 m out on the approach axis,
    // then straight in along it.
    s.witness = {d.f.toWorld({uni(rng, -3.4, -2.6), uni(rng, -1.2, 1.2), uni(rng, 0.7, 1.8)}),
                 d.f.toWorld(body - Eigen::Vector3d(1.0, 0, 0)), d.f.toWorld(body)};
    ObstacleSet obs;
    obs.boxes = s.map.boxes;
    if (!motionClear(cfg, s.witness, d.f.heading, d.joints, obs, slack, s.map)) continue;
    s.label = d.rs.label;
    finish(cfg, &s, d.f.heading, d.joints, range_direction ? DirectionMode::kRange : DirectionMode::kFixed);
    setRecessDirection(range_direction, &s);
    return s;
  }
  giveUp("recess", seed);
}

SceneInstance makePillars(const FamilyConfig& cfg, uint32_t seed, double density) {
  Rng rng(seed);
  const JointVector& joints = cfg.carry_joints;
  for (int attempt = 0; attempt < cfg.max_attempts; ++attempt) {
    SceneInstance s = blank("pillars", seed, cfg);
    s.map.bounds_min = Eigen::Vector3d(0, 0, 0);
    s.map.bounds_max = Eigen::Vector3d(8, 8, 2.6);
    const double z0 = uni(rng, 0.8, 1.6), z1 = uni(rng, 0.8, 1.6);
    const Eigen::Vector2d perp(-1, 1);
    const Eigen::Vector2d q1 = Eigen::Vector2d(8.0 / 3, 8.0 / 3) + perp * uni(rng, -0.8, 0.8);
    const Eigen::Vector2d q2 = Eigen::Vector2d(16.0 / 3, 16.0 / 3) + perp * uni(rng, -0.8, 0.8);
    s.witness = {{0.7, 0.7, z0}, {q1.x(), q1.y(), uni(rng, 0.8, 1.6)}, {q2.x(), q2.y(), uni(rng, 0.8, 1.6)}, {7.3, 7.3, z1}};
    const double yaw = uni(rng, -M_PI, M_PI);
    ObstacleSet none;
    if (!motionClear(cfg, s.witness, yaw, joints, none, 0.0, s.map)) continue;
    // The witness hull samples, for a quick per-pillar check.
    std::vector<std::vector<Eigen::Vector3d>> hulls;
    std::vector<Eigen::Vector3d> centres;
    for (size_t k = 0; k + 1 < s.witness.size(); ++k) {
      const int m = std::max(1, static_cast<int>(std::ceil((s.witness[k + 1] - s.witness[k]).norm() / cfg.witness_step)));
      for (int i = 0; i <= m; ++i) {
        centres.push_back(s.witness[k] + (s.witness[k + 1] - s.witness[k]) * (static_cast<double>(i) / m));
        hulls.push_back(levelHull(cfg.robot, centres.back(), yaw, joints));
      }
    }
    const int want = static_cast<int>(std::lround(density * 64.0));
    for (int tries = 0; static_cast<int>(s.map.boxes.size()) < want && tries < 50 * want; ++tries) {
      Frame f;
      f.heading = uni(rng, 0.0, 0.5 * M_PI);
      f.origin = Eigen::Vector3d(uni(rng, 0.0, 8.0), uni(rng, 0.0, 8.0), 0.0);
      const am_mapping::BoxObstacle b = f.box({-0.15, -0.15, -0.2}, {0.15, 0.15, 2.8});
      if ((f.origin.head<2>() - Eigen::Vector2d(0.7, 0.7)).norm() < 0.2 || (f.origin.head<2>() - Eigen::Vector2d(7.3, 7.3)).norm() < 0.2)
        continue;
      ObstacleSet one;
      one.boxes = {b};
      bool ok = true;
      for (size_t i = 0; i < hulls.size() && ok; ++i)
        if ((centres[i].head<2>() - f.origin.head<2>()).norm() < 1.2)
          ok = hullClear(hulls[i], one, cfg.clearance + cfg.resolution);
      if (ok) s.map.boxes.push_back(b);
    }
    s.label = fmt("%.2f pillars/m2 (%.0f pillars)", density, static_cast<double>(s.map.boxes.size()));
    finish(cfg, &s, yaw, joints, DirectionMode::kNone);
    return s;
  }
  giveUp("pillars", seed);
}

SceneInstance makeSlalom(const FamilyConfig& cfg, uint32_t seed, int walls) {
  const JointVector& joints = cfg.carry_joints;
  Rng rng(seed);
  for (int attempt = 0; attempt < cfg.max_attempts; ++attempt) {
    SceneInstance s = blank("slalom", seed, cfg);
    Frame f;
    f.heading = 0.5 * M_PI * std::uniform_int_distribution<int>(0, 3)(rng);
    const double sp = uni(rng, 1.7, 2.0), a = 0.6, half_y = 2.0, gap = 1.2, top = 2.8;
    const double len = sp * (walls + 1);
    const Eigen::Vector3d lmin(-0.8, -half_y, 0.0), lmax(len + 0.8, half_y, 2.6);
    f.worldBounds(lmin, lmax, &s.map);
    const double z = uni(rng, 0.9, 1.5);
    const double first = std::uniform_int_distribution<int>(0, 1)(rng) ? 1.0 : -1.0;
    s.witness = {f.toWorld({0.0, 0.0, z})};
    for (int i = 0; i < walls; ++i) {
      const double x = sp * (i + 1), yc = (i % 2 == 0 ? first : -first) * (0.65 + uni(rng, -0.05, 0.05));
      s.map.boxes.push_back(f.box({x - 0.1, -half_y - 0.5, -0.2}, {x + 0.1, yc - gap / 2, top}));
      s.map.boxes.push_back(f.box({x - 0.1, yc + gap / 2, -0.2}, {x + 0.1, half_y + 0.5, top}));
      s.witness.push_back(f.toWorld({x - a, yc, z}));
      s.witness.push_back(f.toWorld({x + a, yc, z}));
    }
    s.witness.push_back(f.toWorld({len, 0.0, z}));
    const double yaw = f.heading + M_PI / 4;
    ObstacleSet obs;
    obs.boxes = s.map.boxes;
    if (!motionClear(cfg, s.witness, yaw, joints, obs, cfg.clearance + cfg.resolution, s.map)) continue;
    s.label = "slalom k=" + std::to_string(walls);
    finish(cfg, &s, yaw, joints, DirectionMode::kNone);
    return s;
  }
  giveUp("slalom", seed);
}

/// Route families fly with the arm folded under the body (elbow down, forearm back): the hull
/// is then no wider than the rotors.
const Eigen::Vector2d kRouteJoints(1.57, 1.5);

RouteGenerator::RouteGenerator(const FamilyConfig& cfg, std::string family, am_mapping::MapSpec spec,
                               std::shared_ptr<const am_mapping::OccupancyMap> map, double min_distance,
                               const Eigen::Vector3d& anchor, double z_band)
    : cfg_(cfg), family_(std::move(family)), spec_(std::move(spec)), map_(std::move(map)), min_distance_(min_distance) {
  // One search clearance: the folded hull's horizontal radius plus the clearance (and the
  // voxel slack of rasterized boxes) plus half a voxel diagonal (the path runs through voxel
  // centres), so that a quarter-turn-symmetric hull clears at any yaw.
  double reach = 0.0;
  for (const auto& v : robotHullVerticesBody(cfg_.robot, kRouteJoints)) reach = std::max(reach, v.head<2>().norm());
  const double res = map_->resolution();
  const double r = reach + cfg_.clearance + (spec_.boxes.empty() ? 0.0 : res) + 0.5 * std::sqrt(3.0) * res;
  searches_.emplace_back(r, am_mapping::inflate(*map_->occupancyGrid(), r));
  // Draw from the anchor's free component at the tightest search clearance: every pair is
  // then connected at that clearance (the search never has to exhaust a region).
  const am_mapping::VoxelGrid& infl = searches_.back().second;
  std::vector<int> labels;
  am_mapping::labelFreeComponents(infl, &labels);
  const Eigen::Vector3i ca = infl.cellAt(anchor);
  if (infl.blocked(ca))
    throw std::runtime_error(family_ + ": the anchor point is not free at " + std::to_string(searches_.back().first) + " m");
  const int comp = labels[static_cast<size_t>(infl.index(ca))];
  for (int64_t i = 0; i < infl.numCells(); ++i)
    if (labels[static_cast<size_t>(i)] == comp) {
      const Eigen::Vector3d p = infl.centre(infl.cellOf(i));
      if (std::abs(p.z() - anchor.z()) <= z_band) cells_.push_back(p);
    }
}

SceneInstance RouteGenerator::make(uint32_t seed, bool fixed_direction) const {
  Rng rng(seed);
  const Eigen::Vector2d joints = kRouteJoints;
  ObstacleSet obs;
  obs.boxes = spec_.boxes;
  if (spec_.boxes.empty()) obs.voxels = map_;
  // Boxes are rasterized (one voxel of slack); voxels are the truth themselves.
  const double clr = cfg_.clearance + (spec_.boxes.empty() ? 0.0 : map_->resolution());
  auto randomFree = [&](double yaw, Eigen::Vector3d* p) {
    for (int k = 0; k < 50 && !cells_.empty(); ++k) {
      *p = cells_[std::uniform_int_distribution<size_t>(0, cells_.size() - 1)(rng)];
      if (hullClear(levelHull(cfg_.robot, *p, yaw, joints), obs, clr)) return true;
    }
    return false;
  };
  for (int attempt = 0; attempt < cfg_.max_attempts; ++attempt) {
    const double yaw0 = uni(rng, -M_PI, M_PI);
    Eigen::Vector3d a, b;
    if (!randomFree(yaw0, &a) || !randomFree(yaw0, &b) || (a - b).norm() < min_distance_) continue;
    for (const auto& [radius, grid] : searches_) {
      const am_mapping::GridSearchResult r = am_mapping::jpsSearch(grid, grid.cellAt(a), grid.cellAt(b), 2.0);
      if (!r.found) continue;
      std::vector<Eigen::Vector3d> path;
      for (const auto& c : r.cells) path.push_back(grid.centre(c));
      path.front() = a;
      path.back() = b;
      if (path.size() < 2) path.push_back(b);
      // The hull with the arm folded down is nearly symmetric under quarter turns: four yaws.
      for (int k = 0; k < 4; ++k) {
        const double yaw = yaw0 + k * M_PI / 8;
        if (!motionClear(cfg_, path, yaw, joints, obs, clr, spec_, 0.4)) continue;
        SceneInstance s;
        s.family = family_;
        s.seed = seed;
        s.map = spec_;
        s.witness = path;
        s.label = fmt("route %.1f m (searched at %.2f m)", pathLength(path), radius);
        setRequest(cfg_, &s, yaw, joints, fixed_direction ? DirectionMode::kFixed : DirectionMode::kNone);
        s.occupancy = map_;
        if (fixed_direction) s.label += ", fixed direction";
        return s;
      }
    }
  }
  giveUp(family_.c_str(), seed);
}

}  // namespace am_planning::families
