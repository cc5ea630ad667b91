#include "am_mapping/occupancy_map.h"

#include "am_mapping/bt_check.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

namespace am_mapping {
namespace {

// Process-wide so that a revision number identifies one map content (see revision()).
std::atomic<uint64_t> g_revision_counter{0};

constexpr int kKeyCentre = 32768;  // octomap::OcTreeKey of global cell index 0

}  // namespace

OccupancyMap::OccupancyMap(const Eigen::Vector3d& bounds_min, const Eigen::Vector3d& bounds_max, double resolution)
    : tree_(std::make_shared<octomap::OcTree>(resolution)), bounds_min_(bounds_min), bounds_max_(bounds_max) {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) throw std::invalid_argument("OccupancyMap: resolution must be > 0");
  if (!bounds_min.allFinite() || !bounds_max.allFinite()) throw std::invalid_argument("OccupancyMap: bounds must be finite");
  if ((bounds_min.array() >= bounds_max.array()).any())
    throw std::invalid_argument("OccupancyMap: bounds min must be < max per axis");
  touch();
}

OccupancyMap::~OccupancyMap() = default;

OccupancyMap::OccupancyMap(const OccupancyMap& other)
    : tree_(std::make_shared<octomap::OcTree>(*other.tree_)),
      overlay_(other.overlay_),
      bounds_min_(other.bounds_min_),
      bounds_max_(other.bounds_max_),
      boxes_(other.boxes_),
      voxels_beyond_boxes_(other.voxels_beyond_boxes_),
      revision_(other.revision_) {
  std::lock_guard<std::mutex> lock(other.cache_mutex_);
  grid_cache_ = other.grid_cache_;
  grid_cache_revision_ = other.grid_cache_revision_;
  edt_cache_ = other.edt_cache_;
  edt_cache_revision_ = other.edt_cache_revision_;
  surface_cache_ = other.surface_cache_;
  surface_cache_revision_ = other.surface_cache_revision_;
}

void OccupancyMap::touch() { revision_ = ++g_revision_counter; }

void OccupancyMap::ownTree() {
  if (tree_.use_count() > 1) tree_ = std::make_shared<octomap::OcTree>(*tree_);
}

double OccupancyMap::resolution() const { return tree_->getResolution(); }

bool OccupancyMap::inBounds(const Eigen::Vector3d& p) const {
  return (p.array() >= bounds_min_.array()).all() && (p.array() <= bounds_max_.array()).all();
}

std::unique_ptr<OccupancyMap> OccupancyMap::fromSpec(const MapSpec& spec) {
  const std::string why = spec.validate();
  if (!why.empty()) throw std::invalid_argument("MapSpec: " + why);
  auto map = std::make_unique<OccupancyMap>(spec.bounds_min, spec.bounds_max, spec.resolution);
  for (const auto& box : spec.boxes) map->addBox(box);
  if (!spec.octomap_file.empty()) {
    // Resample the file's occupied leaves onto this map's voxels (the file may use
    // another resolution), conservatively: every voxel that shares a volume with an
    // occupied leaf.
    const auto file_map = loadBt(spec.octomap_file);
    const double res = spec.resolution;
    const VoxelGrid g = VoxelGrid::covering(spec.bounds_min, spec.bounds_max, res);
    const octomap::OcTree& ft = file_map->tree();
    for (auto it = ft.begin_leafs(), end = ft.end_leafs(); it != end; ++it) {
      if (!ft.isNodeOccupied(*it)) continue;
      const double s = it.getSize();
      const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
      Eigen::Vector3i lo, hi;
      for (int a = 0; a < 3; ++a) {
        overlappingCells(c(a) - 0.5 * s, c(a) + 0.5 * s, res, &lo(a), &hi(a));
        lo(a) = std::max(lo(a), g.offset(a));
        hi(a) = std::min(hi(a), g.offset(a) + g.size(a) - 1);
      }
      for (int z = lo.z(); z <= hi.z(); ++z)
        for (int y = lo.y(); y <= hi.y(); ++y)
          for (int x = lo.x(); x <= hi.x(); ++x) {
            const octomap::OcTreeKey key(x + kKeyCentre, y + kKeyCentre, z + kKeyCentre);
            map->tree_->setNodeValue(key, map->tree_->getClampingThresMaxLog(), true);
          }
    }
    map->tree_->updateInnerOccupancy();
    map->voxels_beyond_boxes_ = true;
    map->touch();
    if (spec.unknown_occupied) map->markUnknownOccupied(ft);
  }
  return map;
}

std::unique_ptr<OccupancyMap> OccupancyMap::loadBt(const std::string& path) {
  const std::string bad = checkBtFile(path);  // octomap's reader would trust corrupted data
  if (!bad.empty()) throw std::runtime_error("cannot read OctoMap file: " + bad);
  auto tree = std::make_unique<octomap::OcTree>(0.1);
  if (!tree->readBinary(path)) throw std::runtime_error("cannot read OctoMap file '" + path + "'");
  double x0, y0, z0, x1, y1, z1;
  tree->getMetricMin(x0, y0, z0);
  tree->getMetricMax(x1, y1, z1);
  if (!(x1 > x0 && y1 > y0 && z1 > z0)) throw std::runtime_error("OctoMap file '" + path + "' is empty");
  auto map = std::make_unique<OccupancyMap>(Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1),
                                            tree->getResolution());
  map->tree_ = std::move(tree);
  map->voxels_beyond_boxes_ = true;
  map->touch();
  return map;
}

bool OccupancyMap::saveBt(const std::string& path) const { return tree_->writeBinaryConst(path); }

bool OccupancyMap::isOccupied(const Eigen::Vector3d& p) const {
  if (overlay_) {
    const Eigen::Vector3i c = overlay_->cellAt(p);
    if (overlay_->inside(c) && overlay_->cells[std::size_t(overlay_->index(c))]) return true;
  }
  octomap::OcTreeKey key;
  if (!tree_->coordToKeyChecked(octomap::point3d(float(p.x()), float(p.y()), float(p.z())), key)) return false;
  const octomap::OcTreeNode* node = tree_->search(key);
  return node != nullptr && tree_->isNodeOccupied(node);
}

double OccupancyMap::distanceToObstacle(const Eigen::Vector3d& p, double max_distance) const {
  const auto grid = occupancyGrid();
  const double res = grid->resolution, h = 0.5 * res;
  const Eigen::Vector3i cp = grid->cellAt(p);
  if (grid->inside(cp) && max_distance > 0.0) {
    const auto edt = distanceCells(grid);
    // D: centre-to-centre distance from p's cell to the nearest occupied cell. The nearest
    // cube to p is at most D + sqrt(3) h away, and any cube is at least its centre
    // distance minus 2 sqrt(3) h (p and the centre both within a half-diagonal).
    const double D = std::sqrt(double((*edt)[size_t(grid->index(cp))])) * res;
    const double diag = std::sqrt(3.0) * h;
    if (D - 2.0 * diag >= max_distance) return max_distance;
    const double reach = std::min(D + 2.0 * diag, max_distance + 2.0 * diag);
    const int r = int(std::ceil(reach / res)) + 1;
    double best2 = max_distance * max_distance;
    const Eigen::Vector3i lo = (cp.array() - r).max(0).matrix();
    const Eigen::Vector3i hi = (cp.array() + r).min(grid->size.array() - 1).matrix();
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y) {
        const int64_t row = grid->index({0, y, z});
        for (int x = lo.x(); x <= hi.x(); ++x) {
          if (!grid->cells[size_t(row + x)]) continue;
          const Eigen::Vector3d c = grid->centre({x, y, z});
          const Eigen::Vector3d d = ((p - c).cwiseAbs().array() - h).max(0.0).matrix();
          best2 = std::min(best2, d.squaredNorm());
        }
      }
    // Voxels outside the bounds (e.g. from clouds) do not count inside the grid; the
    // grid covers the whole map, so this is the map's answer.
    return std::sqrt(best2);
  }
  // Outside the bounds: search the tree itself.
  const octomap::point3d lo(float(p.x() - max_distance), float(p.y() - max_distance), float(p.z() - max_distance));
  const octomap::point3d hi(float(p.x() + max_distance), float(p.y() + max_distance), float(p.z() + max_distance));
  double best2 = max_distance * max_distance;
  for (auto it = tree_->begin_leafs_bbx(lo, hi), end = tree_->end_leafs_bbx(); it != end; ++it) {
    if (!tree_->isNodeOccupied(*it)) continue;
    const double hs = 0.5 * it.getSize();
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    const Eigen::Vector3d d = ((p - c).cwiseAbs().array() - hs).max(0.0).matrix();
    best2 = std::min(best2, d.squaredNorm());
    if (best2 == 0.0) return 0.0;
  }
  return std::sqrt(best2);
}

std::shared_ptr<const VoxelGrid> OccupancyMap::surfaceGrid() const {
  const auto grid = occupancyGrid();
  std::lock_guard<std::mutex> lock(cache_mutex_);
  if (!surface_cache_ || surface_cache_revision_ != revision_) {
    surface_cache_ = std::make_shared<const VoxelGrid>(surfaceCells(*grid));
    surface_cache_revision_ = revision_;
  }
  return surface_cache_;
}

std::shared_ptr<const std::vector<float>> OccupancyMap::distanceCells(const std::shared_ptr<const VoxelGrid>& grid) const {
  std::lock_guard<std::mutex> lock(cache_mutex_);
  if (!edt_cache_ || edt_cache_revision_ != revision_ || grid_cache_ != grid) {
    edt_cache_ = std::make_shared<const std::vector<float>>(squaredDistanceCells(*grid));
    edt_cache_revision_ = revision_;
  }
  return edt_cache_;
}

double OccupancyMap::distanceLowerBound(const Eigen::Vector3d& p) const {
  const auto grid = occupancyGrid();
  const Eigen::Vector3i cp = grid->cellAt(p);
  if (!grid->inside(cp)) return 0.0;
  const auto edt = distanceCells(grid);
  // p and the nearest occupied cube's centre are each within half a cell diagonal of the
  // cell centres whose distance the transform holds.
  const double D = std::sqrt(double((*edt)[size_t(grid->index(cp))])) * grid->resolution;
  return std::max(0.0, D - std::sqrt(3.0) * grid->resolution);
}

std::vector<Eigen::Vector3d> OccupancyMap::occupiedVoxelCentres() const {
  std::vector<Eigen::Vector3d> out;
  const double res = resolution();
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    if (!tree_->isNodeOccupied(*it)) continue;
    const double s = it.getSize();
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    const int n = std::max(1, int(std::lround(s / res)));
    const Eigen::Vector3d lo = c - Eigen::Vector3d::Constant(0.5 * s);
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) out.push_back(lo + (Eigen::Vector3d(x, y, z).array() + 0.5).matrix() * res);
  }
  return out;
}

std::size_t OccupancyMap::numOccupied() const {
  std::size_t count = 0;
  const double res = resolution();
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    if (!tree_->isNodeOccupied(*it)) continue;
    const long n = std::max(1L, std::lround(it.getSize() / res));
    count += std::size_t(n * n * n);
  }
  return count;
}

void OccupancyMap::addBox(const BoxObstacle& box) {
  ownTree();
  boxes_.push_back(box);
  // Conservative: every voxel (centre inside the bounds) that shares a volume with the box,
  // so the voxels cover the box completely and a hull kept out of occupied voxels is kept out
  // of the box itself. Candidates are the voxels overlapping the box's axis-aligned hull.
  const double res = resolution();
  const VoxelGrid g = VoxelGrid::covering(bounds_min_, bounds_max_, res);
  const Eigen::Vector3d centre = 0.5 * (box.min + box.max);
  const Eigen::Vector3d ext = box.alignedHalfExtents();
  Eigen::Vector3i lo, hi;
  for (int a = 0; a < 3; ++a) {
    overlappingCells(centre(a) - ext(a), centre(a) + ext(a), res, &lo(a), &hi(a));
    lo(a) = std::max(lo(a), g.offset(a));
    hi(a) = std::min(hi(a), g.offset(a) + g.size(a) - 1);
  }
  bool changed = false;
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Eigen::Vector3d cell_lo = Eigen::Vector3d(x, y, z) * res;
        if (!box.overlapsAlignedBox(cell_lo, cell_lo + Eigen::Vector3d::Constant(res))) continue;
        const octomap::OcTreeKey key(x + kKeyCentre, y + kKeyCentre, z + kKeyCentre);
        tree_->setNodeValue(key, tree_->getClampingThresMaxLog(), true);
        changed = true;
      }
  if (changed) tree_->updateInnerOccupancy();
  touch();  // the box list changed even when no voxel did
}

void OccupancyMap::clear() {
  ownTree();
  tree_->clear();
  overlay_.reset();
  boxes_.clear();
  voxels_beyond_boxes_ = false;
  touch();
}

void OccupancyMap::paintLeaves(bool occupied, uint8_t value, VoxelGrid* g) const {
  if (g->numCells() == 0) return;
  const double res = resolution();
  const octomap::point3d lo(float(bounds_min_.x()), float(bounds_min_.y()), float(bounds_min_.z()));
  const octomap::point3d hi(float(bounds_max_.x()), float(bounds_max_.y()), float(bounds_max_.z()));
  for (auto it = tree_->begin_leafs_bbx(lo, hi), end = tree_->end_leafs_bbx(); it != end; ++it) {
    if (tree_->isNodeOccupied(*it) != occupied) continue;
    // A leaf may be a pruned inner node: every grid cell it covers, clipped to the grid.
    const double s = it.getSize();
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    Eigen::Vector3i a, b;
    for (int k = 0; k < 3; ++k) {
      a(k) = std::max(int(std::lround((c(k) - 0.5 * s) / res)) - g->offset(k), 0);
      b(k) = std::min(int(std::lround((c(k) + 0.5 * s) / res)) - g->offset(k), g->size(k)) - 1;
    }
    for (int z = a.z(); z <= b.z(); ++z)
      for (int y = a.y(); y <= b.y(); ++y) {
        const int64_t row = g->index({0, y, z});
        if (a.x() <= b.x()) std::fill(g->cells.begin() + row + a.x(), g->cells.begin() + row + b.x() + 1, value);
      }
  }
}

std::shared_ptr<const VoxelGrid> OccupancyMap::occupancyGrid() const {
  std::lock_guard<std::mutex> lock(cache_mutex_);
  if (grid_cache_ && grid_cache_revision_ == revision_) return grid_cache_;
  auto g = std::make_shared<VoxelGrid>(VoxelGrid::covering(bounds_min_, bounds_max_, resolution()));
  paintLeaves(true, 1, g.get());
  if (overlay_)
    for (std::size_t i = 0; i < g->cells.size(); ++i) g->cells[i] |= overlay_->cells[i];
  grid_cache_ = g;
  grid_cache_revision_ = revision_;
  return grid_cache_;
}

}  // namespace am_mapping
