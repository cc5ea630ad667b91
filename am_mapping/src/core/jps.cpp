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
#include <queue>
#include <tuple>
#include <unordered_map>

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

class Jps {
 public:
  Jps(const VoxelGrid& g, const Eigen::Vector3i& goal) : g_(g), t_(tables()), goal_(goal) {
    // The same rules as linear index offsets, for cells away from the grid's border.
    const int64_t sx = 1, sy = g.size.x(), sz = int64_t(g.size.x()) * g.size.y();
    auto off = [&](const Eigen::Vector3i& v) { return v.x() * sx + v.y() * sy + v.z() * sz; };
    fast_.resize(27);
    for (int di = 0; di < 27; ++di)
      for (const ForcedRule& r : t_.forced[di]) {
        FastRule f{off(r.move), {}};
        for (const auto& w : r.alts) f.alts.push_back(off(w));
        fast_[size_t(di)].push_back(std::move(f));
      }
  }

  bool hasForced(const Eigen::Vector3i& n, int di) const {
    // Rules look at most 2 cells away (the alternatives' intermediate cells).
    if ((n.array() >= 2).all() && (n.array() < g_.size.array() - 2).all()) {
      const uint8_t* c = g_.cells.data() + g_.index(n);
      for (const FastRule& r : fast_[size_t(di)]) {
        bool all_blocked = true;
        for (const int64_t w : r.alts)
          if (!c[w]) {
            all_blocked = false;
            break;
          }
        if (all_blocked && !c[r.move]) return true;
      }
      return false;
    }
    for (const ForcedRule& r : t_.forced[di])
      if (altsBlocked(n, r) && !g_.blocked(n + r.move)) return true;
    return false;
  }

  // True when every alternative route of rule r around n is blocked (bounds-checked).
  bool altsBlocked(const Eigen::Vector3i& n, const ForcedRule& r) const {
    for (const auto& w : r.alts)
      if (!g_.blocked(n + w)) return false;
    return true;
  }

  // Walks from c along dir; returns true with the jump point in out.
  bool jump(Eigen::Vector3i c, int di, Eigen::Vector3i& out) const {
    const Eigen::Vector3i d = t_.dirs[di];
    const bool diagonal = d.cwiseAbs().sum() >= 2;
    while (true) {
      c += d;
      if (g_.blocked(c)) return false;
      if (c == goal_ || hasForced(c, di)) {
        out = c;
        return true;
      }
      if (diagonal) {
        Eigen::Vector3i tmp;
        for (int sub : t_.natural[di])
          if (sub != di && jump(c, sub, tmp)) {
            out = c;
            return true;
          }
      }
    }
  }

  // Successor directions of n reached by di (-1: the start, every direction).
  void successors(const Eigen::Vector3i& n, int di, std::vector<int>& out) const {
    out.clear();
    if (di < 0) {
      for (int i = 0; i < 27; ++i)
        if (i != 13) out.push_back(i);
      return;
    }
    out = t_.natural[di];
    for (const ForcedRule& r : t_.forced[di])
      if (altsBlocked(n, r)) out.push_back(dirIndex(r.move));
  }

 private:
  struct FastRule {
    int64_t move;
    std::vector<int64_t> alts;
  };
  const VoxelGrid& g_;
  const DirTables& t_;
  Eigen::Vector3i goal_;
  std::vector<std::vector<FastRule>> fast_;
};

}  // namespace

std::vector<Eigen::Vector3i> jpsNaturalDirections(const Eigen::Vector3i& move) {
  std::vector<Eigen::Vector3i> out;
  for (int i : tables().natural[dirIndex(move)]) out.push_back(tables().dirs[i]);
  return out;
}

GridSearchResult jpsSearch(const VoxelGrid& grid, const Eigen::Vector3i& start, const Eigen::Vector3i& goal,
                           double time_limit_s) {
  const auto t0 = std::chrono::steady_clock::now();
  GridSearchResult res;
  if (grid.blocked(start) || grid.blocked(goal)) return res;
  if (start == goal) {
    res.found = true;
    res.cells = {start};
    return res;
  }
  struct Node {
    double g;
    int64_t parent;
    int dir;
    bool closed;
  };
  const Jps jps(grid, goal);
  const DirTables& t = tables();
  std::unordered_map<int64_t, Node> nodes;
  nodes.reserve(4096);
  using Entry = std::pair<double, int64_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const int64_t si = grid.index(start), gi = grid.index(goal);
  nodes[si] = Node{0.0, -1, -1, false};
  open.push({octile(start, goal), si});
  std::vector<int> dirs;
  while (!open.empty()) {
    const int64_t ni = open.top().second;
    open.pop();
    Node& node = nodes[ni];
    if (node.closed) continue;
    node.closed = true;
    ++res.expansions;
    if (ni == gi) break;
    if (time_limit_s > 0.0 && (res.expansions & 255) == 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > time_limit_s) {
      res.timed_out = true;
      return res;
    }
    const Eigen::Vector3i n = grid.cellOf(ni);
    const double gn = node.g;
    jps.successors(n, node.dir, dirs);
    for (int di : dirs) {
      Eigen::Vector3i jp;
      if (!jps.jump(n, di, jp)) continue;
      const int64_t ji = grid.index(jp);
      const double steps = (jp - n).cwiseAbs().maxCoeff();
      const double gj = gn + steps * stepCost(t.dirs[di]);
      auto it = nodes.find(ji);
      if (it == nodes.end()) {
        nodes.emplace(ji, Node{gj, ni, di, false});
      } else if (it->second.closed || gj >= it->second.g - 1e-12) {
        continue;
      } else {
        it->second = Node{gj, ni, di, false};
      }
      open.push({gj + octile(jp, goal), ji});
    }
  }
  auto git = nodes.find(gi);
  if (git == nodes.end() || !git->second.closed) return res;
  res.found = true;
  res.cost = git->second.g;
  for (int64_t i = gi; i >= 0; i = nodes[i].parent) res.cells.push_back(grid.cellOf(i));
  std::reverse(res.cells.begin(), res.cells.end());
  return res;
}

}  // namespace am_mapping
