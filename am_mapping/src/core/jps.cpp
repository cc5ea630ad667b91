// Jump point search in 3-D (Harabor & Grastien's pruning generalised to 26 neighbours).
//
// The pruning rules are derived at start-up rather than typed in: arriving at n from
// p = n - d, a neighbour x = n + m is dominated when some path p -> w -> x that avoids n
// is shorter, or equally long and canonically preferred (its first move has a larger
// L1 norm, ties broken lexicographically). A total order on first moves makes the
// lexicographically smallest optimal path free of dominated steps, so pruning keeps
// optimality. x is "natural" when no such w exists at all, and "forced" when every such
// w is blocked. Paths via more than one intermediate cell are ignored: that only prunes
// less, never wrongly.
#include "am_mapping/jps.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>
#include <tuple>

namespace am_mapping {
namespace {

struct ForcedRule {
  Eigen::Vector3i move;                // x - n
  std::vector<Eigen::Vector3i> alts;   // w - n; x is forced when all are blocked
};

struct DirTables {
  std::vector<Eigen::Vector3i> dirs;              // 26 moves
  std::vector<std::vector<int>> natural;          // per dir: indices into dirs
  std::vector<std::vector<ForcedRule>> forced;    // per dir
};

int dirIndex(const Eigen::Vector3i& d) { return (d.x() + 1) + 3 * (d.y() + 1) + 9 * (d.z() + 1); }
double stepCost(const Eigen::Vector3i& v) { return std::sqrt(double(v.cwiseAbs().sum())); }
bool adjacent(const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
  return a != b && (a - b).cwiseAbs().maxCoeff() <= 1;
}
// Canonical preference of first moves: more diagonal first, then lexicographic.
bool preferred(const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
  const int na = a.cwiseAbs().sum(), nb = b.cwiseAbs().sum();
  if (na != nb) return na > nb;
  return std::make_tuple(a.x(), a.y(), a.z()) < std::make_tuple(b.x(), b.y(), b.z());
}

DirTables buildTables() {
  DirTables t;
  t.dirs.resize(27, Eigen::Vector3i::Zero());
  t.natural.resize(27);
  t.forced.resize(27);
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) t.dirs[dirIndex({dx, dy, dz})] = Eigen::Vector3i(dx, dy, dz);
  for (int di = 0; di < 27; ++di) {
    const Eigen::Vector3i d = t.dirs[di];
    if (d.isZero()) continue;
    const Eigen::Vector3i p = -d;
    for (int mi = 0; mi < 27; ++mi) {
      const Eigen::Vector3i m = t.dirs[mi];
      if (m.isZero() || m == p) continue;
      const double via = stepCost(d) + stepCost(m);
      if (adjacent(p, m) && stepCost(m - p) < via - 1e-9) continue;  // p -> x directly: always pruned
      ForcedRule rule{m, {}};
      for (int wz = -2; wz <= 2; ++wz)
        for (int wy = -2; wy <= 2; ++wy)
          for (int wx = -2; wx <= 2; ++wx) {
            const Eigen::Vector3i w(wx, wy, wz);
            if (w.isZero() || w == m || w == p || !adjacent(p, w) || !adjacent(w, m)) continue;
            const double alt = stepCost(w - p) + stepCost(m - w);
            if (alt < via - 1e-9 || (std::abs(alt - via) <= 1e-9 && preferred(w - p, d))) rule.alts.push_back(w);
          }
      if (rule.alts.empty()) {
        t.natural[di].push_back(mi);
      } else {
        t.forced[di].push_back(rule);
      }
    }
    // Jumping along d first, then its sub-directions, finds jump points sooner.
    std::stable_sort(t.natural[di].begin(), t.natural[di].end(),
                     [&](int a, int b) { return t.dirs[a].cwiseAbs().sum() > t.dirs[b].cwiseAbs().sum(); });
  }
  return t;
}

const DirTables& tables() {
  static const DirTables t = buildTables();
  return t;
}

double octile(const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
  int v[3] = {std::abs(a.x() - b.x()), std::abs(a.y() - b.y()), std::abs(a.z() - b.z())};
  std::sort(v, v + 3);  // v[0] <= v[1] <= v[2]
  return std::sqrt(3.0) * v[0] + std::sqrt(2.0) * (v[1] - v[0]) + (v[2] - v[1]);
}

// Open-addressing map from padded cell index to search node (linear probing, capacity a
// power of two): only jump points get a node, so it stays small on large grids.
struct Node {
  double g;
  int64_t parent;
  int dir;
  bool closed;
};
class NodeMap {
 public:
  NodeMap() { rehash(4096); }
  // The node of key k, inserted (with `fresh`) when absent; second = true when inserted.
  std::pair<Node*, bool> insert(int64_t k, const Node& fresh) {
    if (2 * (count_ + 1) > keys_.size()) rehash(2 * keys_.size());
    size_t h = slot(k);
    while (keys_[h] != -1) {
      if (keys_[h] == k) return {&vals_[h], false};
      h = (h + 1) & (keys_.size() - 1);
    }
    keys_[h] = k;
    vals_[h] = fresh;
    ++count_;
    return {&vals_[h], true};
  }
  Node* find(int64_t k) {
    for (size_t h = slot(k); keys_[h] != -1; h = (h + 1) & (keys_.size() - 1))
      if (keys_[h] == k) return &vals_[h];
    return nullptr;
  }

 private:
  size_t slot(int64_t k) const { return size_t((uint64_t(k) * 0x9E3779B97F4A7C15ull) >> shift_); }
  void rehash(size_t cap) {
    std::vector<int64_t> keys(cap, -1);
    std::vector<Node> vals(cap);
    shift_ = 64;
    for (size_t c = cap; c > 1; c >>= 1) --shift_;
    keys.swap(keys_);
    vals.swap(vals_);
    count_ = 0;
    for (size_t i = 0; i < keys.size(); ++i)
      if (keys[i] != -1) insert(keys[i], vals[i]);
  }
  std::vector<int64_t> keys_;
  std::vector<Node> vals_;
  size_t count_{0};
  int shift_{64};
};

// 0..5 (+x, -x, +y, -y, +z, -z) for an axis move, -1 for any other.
int axisDirection(const Eigen::Vector3i& d) {
  if (d.cwiseAbs().sum() != 1) return -1;
  const int axis = d.x() != 0 ? 0 : d.y() != 0 ? 1 : 2;
  return 2 * axis + (d(axis) > 0 ? 0 : 1);
}

// The pruning rules as linear offsets of a JpsGrid (valid everywhere: a jump only stands on
// free cells, which lie inside the source grid, and the rules look at most kPad cells away).
class Jps {
 public:
  Jps(const JpsGrid& g, int64_t goal) : c_(g.cells()), t_(tables()), goal_(goal) {
    const int64_t sy = g.strideY(), sz = g.strideZ();
    for (int di = 0; di < 27; ++di) axis_[di] = axisDirection(t_.dirs[size_t(di)]);
    for (int a = 0; a < 6; ++a) straight_[a] = g.straightJumps(a);
    auto off = [&](const Eigen::Vector3i& v) { return v.x() + v.y() * sy + v.z() * sz; };
    for (int di = 0; di < 27; ++di) {
      step_[di] = off(t_.dirs[size_t(di)]);
      diagonal_[di] = t_.dirs[size_t(di)].cwiseAbs().sum() >= 2;
      rule_begin_[di] = rules_.size();
      for (const ForcedRule& r : t_.forced[size_t(di)]) {
        Rule f{off(r.move), dirIndex(r.move), alts_.size(), alts_.size() + r.alts.size()};
        for (const auto& w : r.alts) alts_.push_back(off(w));
        rules_.push_back(f);
      }
      rule_end_[di] = rules_.size();
    }
  }

  // True when every alternative route of rule r around cell n is blocked.
  bool altsBlocked(int64_t n, size_t r) const {
    for (size_t k = rules_[r].alt_begin; k < rules_[r].alt_end; ++k)
      if (!c_[n + alts_[k]]) return false;
    return true;
  }

  bool hasForced(int64_t n, int di) const {
    for (size_t r = rule_begin_[di]; r < rule_end_[di]; ++r)
      if (altsBlocked(n, r) && !c_[n + rules_[r].move]) return true;
    return false;
  }

  // Walks from c along di; returns the jump point (and its distance in steps) or -1.
  int64_t jump(int64_t c, int di, int* steps) const {
    const int64_t d = step_[di];
    if (axis_[di] >= 0 && straight_[axis_[di]]) return straightJump(c, d, straight_[axis_[di]][c], steps);
    for (int k = 1;; ++k) {
      c += d;
      if (c_[c]) return -1;
      if (c == goal_ || hasForced(c, di) || (diagonal_[di] && subJump(c, di))) {
        *steps = k;
        return c;
      }
    }
  }

  // A straight jump from the table: `k` as JpsGrid::straightJumps(); the goal, when it lies
  // on the free part of the line, ends the jump there. (Padding is blocked, so a line that
  // meets no blocked cell before the goal's offset stays in the goal's row, column or pillar.)
  int64_t straightJump(int64_t c, int64_t d, int k, int* steps) const {
    const int64_t to_goal = goal_ - c;
    if (goal_ >= 0 && to_goal % d == 0) {
      const int64_t kg = to_goal / d;
      if (kg >= 1 && kg <= std::abs(k)) {
        *steps = static_cast<int>(kg);
        return goal_;
      }
    }
    if (k < 0) return -1;
    *steps = k;
    return c + k * d;
  }

  // Successor directions of node n reached by di (-1: the start, every direction).
  void successors(int64_t n, int di, std::vector<int>& out) const {
    out.clear();
    if (di < 0) {
      for (int i = 0; i < 27; ++i)
        if (i != 13) out.push_back(i);
      return;
    }
    out = t_.natural[size_t(di)];
    for (size_t r = rule_begin_[di]; r < rule_end_[di]; ++r)
      if (altsBlocked(n, r)) out.push_back(rules_[r].move_dir);
  }

 private:
  // A diagonal move's natural sub-directions from c reach a jump point.
  bool subJump(int64_t c, int di) const {
    int steps;
    for (int sub : t_.natural[size_t(di)])
      if (sub != di && jump(c, sub, &steps) >= 0) return true;
    return false;
  }
  struct Rule {
    int64_t move;
    int move_dir;
    size_t alt_begin, alt_end;
  };
  const uint8_t* c_;
  const DirTables& t_;
  int64_t goal_;
  int axis_[27];                  // 0..5 for the six straight moves, -1 otherwise
  const int16_t* straight_[6];    // the grid's straight-jump tables (nullptr: none)
  int64_t step_[27];
  bool diagonal_[27];
  size_t rule_begin_[27], rule_end_[27];
  std::vector<Rule> rules_;
  std::vector<int64_t> alts_;
};

}  // namespace

std::vector<Eigen::Vector3i> jpsNaturalDirections(const Eigen::Vector3i& move) {
  std::vector<Eigen::Vector3i> out;
  for (int i : tables().natural[dirIndex(move)]) out.push_back(tables().dirs[i]);
  return out;
}

JpsGrid::JpsGrid(const VoxelGrid& grid, int64_t straight_table_min_cells) : size_(grid.size) {
  const Eigen::Vector3i p = size_.array() + 2 * kPad;
  sy_ = p.x();
  sz_ = int64_t(p.x()) * p.y();
  cells_.assign(size_t(sz_ * p.z()), 1);
  for (int z = 0; z < size_.z(); ++z)
    for (int y = 0; y < size_.y(); ++y) {
      const uint8_t* src = grid.cells.data() + grid.index({0, y, z});
      std::copy(src, src + size_.x(), cells_.begin() + index({0, y, z}));
    }
  const bool fits = (p.array() < 32000).all();  // the tables hold steps as int16
  if (grid.numCells() >= straight_table_min_cells && fits) buildStraightJumps();
}

void JpsGrid::buildStraightJumps() {
  const Jps rules(*this, -1);  // no goal: the tables are the grid's own
  const DirTables& t = tables();
  const int64_t n = static_cast<int64_t>(cells_.size());
  const uint8_t* c = cells_.data();
  for (int di = 0; di < 27; ++di) {
    const int a = axisDirection(t.dirs[size_t(di)]);
    if (a < 0) continue;
    const Eigen::Vector3i& v = t.dirs[size_t(di)];
    const int64_t d = v.x() + v.y() * sy_ + v.z() * sz_;
    std::vector<int16_t>& table = straight_[a];
    table.assign(size_t(n), 0);
    // Against the direction of the move, so that the next cell's entry is known: the jump
    // from i goes one step to i + d, then on as the jump from i + d does.
    const auto fill = [&](int64_t i) {
      if (c[i]) return;
      const int64_t next = i + d;
      if (c[next]) table[size_t(i)] = -1;
      else if (rules.hasForced(next, di)) table[size_t(i)] = 1;
      else table[size_t(i)] = static_cast<int16_t>(table[size_t(next)] + (table[size_t(next)] > 0 ? 1 : -1));
    };
    if (d > 0) {
      for (int64_t i = n - 1; i >= 0; --i) fill(i);
    } else {
      for (int64_t i = 0; i < n; ++i) fill(i);
    }
  }
}

GridSearchResult jpsSearch(const VoxelGrid& grid, const Eigen::Vector3i& start, const Eigen::Vector3i& goal,
                           double time_limit_s) {
  if (grid.blocked(start) || grid.blocked(goal)) return GridSearchResult{};
  return jpsSearch(JpsGrid(grid), start, goal, time_limit_s);
}

namespace {

// The search; h(cell) estimates the cost (cells) from a cell to the goal.
template <class Heuristic>
GridSearchResult search(const JpsGrid& grid, const Eigen::Vector3i& start, const Eigen::Vector3i& goal,
                        double time_limit_s, const Heuristic& h) {
  const auto t0 = std::chrono::steady_clock::now();
  GridSearchResult res;
  if (grid.blocked(start) || grid.blocked(goal)) return res;
  if (start == goal) {
    res.found = true;
    res.cells = {start};
    return res;
  }
  const int64_t si = grid.index(start), gi = grid.index(goal);
  const Jps jps(grid, gi);
  const DirTables& t = tables();
  NodeMap nodes;
  // (f, padded index): the padded index orders cells like the grid's linear index.
  using Entry = std::pair<double, int64_t>;
  std::vector<Entry> heap;
  heap.reserve(4096);
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open(std::greater<Entry>(), std::move(heap));
  nodes.insert(si, Node{0.0, -1, -1, false});
  open.push({h(start), si});
  std::vector<int> dirs;
  bool reached = false;
  while (!open.empty()) {
    const int64_t ni = open.top().second;
    open.pop();
    Node* node = nodes.find(ni);
    if (node->closed) continue;
    node->closed = true;
    ++res.expansions;
    if (ni == gi) {
      reached = true;
      break;
    }
    if (time_limit_s > 0.0 && (res.expansions & 255) == 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > time_limit_s) {
      res.timed_out = true;
      return res;
    }
    const double gn = node->g;
    jps.successors(ni, node->dir, dirs);
    for (int di : dirs) {
      int steps = 0;
      const int64_t ji = jps.jump(ni, di, &steps);
      if (ji < 0) continue;
      const double gj = gn + double(steps) * stepCost(t.dirs[size_t(di)]);
      const auto [jn, inserted] = nodes.insert(ji, Node{gj, ni, di, false});  // may move `node`
      if (!inserted) {
        if (jn->closed || gj >= jn->g - 1e-12) continue;
        *jn = Node{gj, ni, di, false};
      }
      open.push({gj + h(grid.cellOf(ji)), ji});
    }
  }
  if (!reached) return res;
  res.found = true;
  res.cost = nodes.find(gi)->g;
  for (int64_t i = gi; i >= 0; i = nodes.find(i)->parent) res.cells.push_back(grid.cellOf(i));
  std::reverse(res.cells.begin(), res.cells.end());
  return res;
}

}  // namespace

GridSearchResult jpsSearch(const JpsGrid& grid, const Eigen::Vector3i& start, const Eigen::Vector3i& goal,
                           double time_limit_s) {
  return search(grid, start, goal, time_limit_s, [&](const Eigen::Vector3i& c) { return octile(c, goal); });
}

VoxelGrid coarsenFree(const VoxelGrid& fine, int factor) {
  VoxelGrid c;
  c.resolution = fine.resolution * factor;
  c.offset = Eigen::Vector3i::Zero();  // local indices only: coarse b covers fine factor * b ..
  c.size = (fine.size + Eigen::Vector3i::Constant(factor - 1)) / factor;
  c.cells.assign(size_t(c.numCells()), 1);
  for (int z = 0; z < fine.size.z(); ++z)
    for (int y = 0; y < fine.size.y(); ++y) {
      const uint8_t* row = fine.cells.data() + fine.index({0, y, z});
      uint8_t* crow = c.cells.data() + c.index({0, y / factor, z / factor});
      for (int x = 0; x < fine.size.x(); ++x)
        if (!row[x]) crow[x / factor] = 0;
    }
  return c;
}

GridSearchResult jpsSearchGuided(const JpsGrid& fine, const JpsGrid& coarse, int factor, const Eigen::Vector3i& start,
                                 const Eigen::Vector3i& goal, double time_limit_s) {
  if (factor <= 1 || fine.blocked(start) || fine.blocked(goal) || start == goal)
    return jpsSearch(fine, start, goal, time_limit_s);
  auto down = [&](const Eigen::Vector3i& c) {
    return Eigen::Vector3i(c.x() / factor, c.y() / factor, c.z() / factor);  // local cells are >= 0
  };
  // Coarse distances to the goal's block (Dijkstra, 26-connected, in coarse cells).
  const int64_t n = coarse.strideZ() * (coarse.size().z() + 2 * JpsGrid::kPad);
  std::vector<float> dist(size_t(n), std::numeric_limits<float>::infinity());
  const DirTables& t = tables();
  int64_t off[27];
  float len[27];
  for (int di = 0; di < 27; ++di) {
    const Eigen::Vector3i& d = t.dirs[size_t(di)];
    off[di] = d.x() + d.y() * coarse.strideY() + d.z() * coarse.strideZ();
    len[di] = float(stepCost(d));
  }
  using Entry = std::pair<float, int64_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> q;
  const int64_t g0 = coarse.index(down(goal));
  dist[size_t(g0)] = 0.0f;
  q.push({0.0f, g0});
  const uint8_t* cc = coarse.cells();
  while (!q.empty()) {
    const auto [d, i] = q.top();
    q.pop();
    if (d > dist[size_t(i)]) continue;
    for (int di = 0; di < 27; ++di) {
      if (di == 13) continue;
      const int64_t j = i + off[di];
      if (cc[j]) continue;
      const float nd = d + len[di];
      if (nd < dist[size_t(j)]) {
        dist[size_t(j)] = nd;
        q.push({nd, j});
      }
    }
  }
  // Coarse distance in fine cells, less a block (a fine cell may lie anywhere in its block): a
  // close estimate of the detours that the straight-line octile bound ignores. Not strictly a
  // lower bound (coarse moves between blocks can cost more than the fine moves), hence near-
  // shortest rather than shortest paths.
  const double slack = factor;
  return search(fine, start, goal, time_limit_s, [&](const Eigen::Vector3i& c) {
    const double hc = factor * double(dist[size_t(coarse.index(down(c)))]) - slack;
    return std::max(octile(c, goal), hc);
  });
}

}  // namespace am_mapping
