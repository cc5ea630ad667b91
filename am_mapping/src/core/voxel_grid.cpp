#include "am_mapping/voxel_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace am_mapping {

VoxelGrid VoxelGrid::covering(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double resolution) {
  VoxelGrid g;
  g.resolution = resolution;
  for (int a = 0; a < 3; ++a) {
    // Cells whose centre (k + 0.5) * res lies in [lo, hi]; the epsilon absorbs the
    // rounding of bounds that sit exactly on voxel faces.
    const int kmin = int(std::ceil(lo(a) / resolution - 0.5 - 1e-6));
    const int kmax = int(std::floor(hi(a) / resolution - 0.5 + 1e-6));
    g.offset(a) = kmin;
    g.size(a) = std::max(0, kmax - kmin + 1);
  }
  g.cells.assign(size_t(g.numCells()), 0);
  return g;
}

Eigen::Vector3i VoxelGrid::cellAt(const Eigen::Vector3d& p) const {
  Eigen::Vector3i c;
  for (int a = 0; a < 3; ++a) c(a) = int(std::floor(p(a) / resolution)) - offset(a);
  return c;
}

int64_t VoxelGrid::countBlocked() const {
  return std::count_if(cells.begin(), cells.end(), [](uint8_t v) { return v != 0; });
}

namespace {

constexpr float kInf = 1e20f;

// Felzenszwalb & Huttenlocher's 1-D lower envelope of parabolas: d[q] = min_p (q-p)^2 + f[p].
void edt1d(const float* f, int n, float* d, int* v, float* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -kInf;
  z[1] = kInf;
  for (int q = 1; q < n; ++q) {
    if (f[q] >= kInf) continue;  // free everywhere so far: no parabola to add
    if (f[v[k]] >= kInf) {       // first finite value replaces the infinite start
      v[0] = q;
      k = 0;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    float s;
    while (true) {
      const int p = v[k];
      s = ((f[q] + float(q) * q) - (f[p] + float(p) * p)) / (2.0f * (q - p));
      if (s <= z[k] && k > 0) {
        --k;
      } else {
        break;
      }
    }
    if (s <= z[k]) {  // k == 0 and the new parabola dominates everywhere
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  if (f[v[0]] >= kInf) {
    for (int q = 0; q < n; ++q) d[q] = kInf;
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const float dq = float(q - v[k]);
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

std::vector<float> squaredDistanceCells(const VoxelGrid& grid) {
  const int nx = grid.size.x(), ny = grid.size.y(), nz = grid.size.z();
  std::vector<float> dist(grid.cells.size());
  for (size_t i = 0; i < dist.size(); ++i) dist[i] = grid.cells[i] ? 0.0f : kInf;
  const int nmax = std::max({nx, ny, nz, 1});
  std::vector<float> f(nmax), d(nmax), z(nmax + 1);
  std::vector<int> v(nmax);
  // Pass along x (contiguous), then y, then z.
  for (int zz = 0; zz < nz; ++zz)
    for (int yy = 0; yy < ny; ++yy) {
      float* row = &dist[size_t((int64_t(zz) * ny + yy) * nx)];
      std::copy(row, row + nx, f.begin());
      edt1d(f.data(), nx, row, v.data(), z.data());
    }
  for (int zz = 0; zz < nz; ++zz)
    for (int xx = 0; xx < nx; ++xx) {
      const int64_t base = int64_t(zz) * ny * nx + xx;
      for (int yy = 0; yy < ny; ++yy) f[yy] = dist[size_t(base + int64_t(yy) * nx)];
      edt1d(f.data(), ny, d.data(), v.data(), z.data());
      for (int yy = 0; yy < ny; ++yy) dist[size_t(base + int64_t(yy) * nx)] = d[yy];
    }
  const int64_t plane = int64_t(nx) * ny;
  for (int64_t base = 0; base < plane; ++base) {
    for (int zz = 0; zz < nz; ++zz) f[zz] = dist[size_t(base + zz * plane)];
    edt1d(f.data(), nz, d.data(), v.data(), z.data());
    for (int zz = 0; zz < nz; ++zz) dist[size_t(base + zz * plane)] = d[zz];
  }
  return dist;
}

namespace {

// Rows along x packed 64 cells per word: dilations and erosions become word operations.
struct BitRows {
  int nx{0}, ny{0}, nz{0}, words{0};
  std::vector<uint64_t> bits;  // row (y, z) at ((z * ny + y) * words)

  explicit BitRows(const VoxelGrid& g)
      : nx(g.size.x()), ny(g.size.y()), nz(g.size.z()), words((g.size.x() + 63) / 64),
        bits(size_t(int64_t(words) * ny * nz), 0) {
    for (int z = 0; z < nz; ++z)
      for (int y = 0; y < ny; ++y) {
        const uint8_t* src = &g.cells[size_t(g.index({0, y, z}))];
        uint64_t* dst = row(y, z);
        for (int x = 0; x < nx; ++x)
          if (src[x]) dst[x >> 6] |= uint64_t(1) << (x & 63);
      }
  }
  uint64_t* row(int y, int z) { return &bits[size_t((int64_t(z) * ny + y) * words)]; }
  const uint64_t* row(int y, int z) const { return &bits[size_t((int64_t(z) * ny + y) * words)]; }
  void unpack(VoxelGrid* g) const {
    for (int z = 0; z < nz; ++z)
      for (int y = 0; y < ny; ++y) {
        const uint64_t* src = row(y, z);
        uint8_t* dst = &g->cells[size_t(g->index({0, y, z}))];
        for (int x = 0; x < nx; ++x) dst[x] = uint8_t((src[x >> 6] >> (x & 63)) & 1);
      }
  }
};

// out = in shifted by k cells towards +x (k > 0) or -x (k < 0), zero fill.
void shiftRow(const uint64_t* in, int words, int k, uint64_t* out) {
  const int ws = std::abs(k) / 64, bs = std::abs(k) % 64;
  for (int i = 0; i < words; ++i) {
    uint64_t v = 0;
    if (k >= 0) {
      const int j = i - ws;
      if (j >= 0) v = in[j] << bs;
      if (bs && j - 1 >= 0) v |= in[j - 1] >> (64 - bs);
    } else {
      const int j = i + ws;
      if (j < words) v = in[j] >> bs;
      if (bs && j + 1 < words) v |= in[j + 1] << (64 - bs);
    }
    out[i] = v;
  }
}

}  // namespace

VoxelGrid inflate(const VoxelGrid& grid, double radius) {
  VoxelGrid out = grid;
  if (radius <= 0.0 || grid.numCells() == 0) return out;
  // Ball dilation, exact on cell centres: (x,y,z) is blocked when some blocked cell lies at
  // (dx,dy,dz) with dx^2+dy^2+dz^2 <= r^2. For each (dy,dz) of the disc that is a 1-D
  // dilation of the row (y+dy, z+dz) by w = floor(sqrt(r^2-dy^2-dz^2)) cells.
  const double r = radius / grid.resolution;
  const double r2 = r * r + 1e-6;  // squared distances are integers: keep r inclusive
  const int R = int(std::floor(r + 1e-9));
  const BitRows in(grid);
  const int W = in.words;
  // dil[w]: every row dilated along x by w cells.
  std::vector<BitRows> dil(size_t(R) + 1, in);
  std::vector<uint64_t> tmp(static_cast<size_t>(W));
  for (int w = 1; w <= R; ++w) {
    dil[size_t(w)] = dil[size_t(w) - 1];
    for (int z = 0; z < in.nz; ++z)
      for (int y = 0; y < in.ny; ++y) {
        uint64_t* d = dil[size_t(w)].row(y, z);
        for (int k : {w, -w}) {
          shiftRow(in.row(y, z), W, k, tmp.data());
          for (int i = 0; i < W; ++i) d[i] |= tmp[size_t(i)];
        }
      }
  }
  struct Off {
    int dy, dz, w;
  };
  std::vector<Off> disc;
  for (int dz = -R; dz <= R; ++dz)
    for (int dy = -R; dy <= R; ++dy) {
      const double rest = r2 - double(dy * dy + dz * dz);
      if (rest >= 0.0) disc.push_back({dy, dz, int(std::floor(std::sqrt(rest)))});
    }
  BitRows res = in;
  for (int z = 0; z < in.nz; ++z)
    for (int y = 0; y < in.ny; ++y) {
      uint64_t* o = res.row(y, z);
      for (const Off& f : disc) {
        const int yy = y + f.dy, zz = z + f.dz;
        if (yy < 0 || yy >= in.ny || zz < 0 || zz >= in.nz) continue;
        const uint64_t* src = dil[size_t(f.w)].row(yy, zz);
        for (int i = 0; i < W; ++i) o[i] |= src[i];
      }
    }
  res.unpack(&out);
  return out;
}

VoxelGrid surfaceCells(const VoxelGrid& grid) {
  // A blocked cell is interior when its whole 3x3x3 neighbourhood is blocked (out-of-grid
  // counts as blocked); surface = blocked and not interior.
  VoxelGrid out = grid;
  if (grid.numCells() == 0) return out;
  const BitRows in(grid);
  const int W = in.words;
  // Erode along x: a cell survives when it and both x-neighbours are blocked; beyond the
  // row ends counts as blocked, hence the padding bits.
  BitRows ex = in;
  std::vector<uint64_t> pad(static_cast<size_t>(W)), a(static_cast<size_t>(W)), b(static_cast<size_t>(W));
  for (int z = 0; z < in.nz; ++z)
    for (int y = 0; y < in.ny; ++y) {
      const uint64_t* src = in.row(y, z);
      for (int i = 0; i < W; ++i) pad[size_t(i)] = src[i];
      for (int x = in.nx; x < W * 64; ++x) pad[size_t(x >> 6)] |= uint64_t(1) << (x & 63);
      shiftRow(pad.data(), W, 1, a.data());
      a[0] |= 1;  // cell -1 is out of grid: blocked
      shiftRow(pad.data(), W, -1, b.data());
      uint64_t* d = ex.row(y, z);
      for (int i = 0; i < W; ++i) d[i] = src[i] & a[size_t(i)] & b[size_t(i)];
    }
  BitRows interior = ex;
  for (int z = 0; z < in.nz; ++z)
    for (int y = 0; y < in.ny; ++y) {
      uint64_t* o = interior.row(y, z);
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy) {
          const int yy = y + dy, zz = z + dz;
          if (yy < 0 || yy >= in.ny || zz < 0 || zz >= in.nz) continue;  // out of grid: blocked
          const uint64_t* src = ex.row(yy, zz);
          for (int i = 0; i < W; ++i) o[i] &= src[i];
        }
      const uint64_t* src = in.row(y, z);
      for (int i = 0; i < W; ++i) o[i] = src[i] & ~o[i];
    }
  interior.unpack(&out);
  return out;
}

FreeComponents::FreeComponents(const VoxelGrid& grid) : size_(grid.size) {
  const int nx = size_.x(), ny = size_.y(), nz = size_.z();
  const int64_t rows = int64_t(ny) * nz;
  row_begin_.assign(size_t(rows) + 1, 0);
  for (int64_t r = 0; r < rows; ++r) {
    row_begin_[size_t(r)] = int64_t(runs_.size());
    const uint8_t* c = grid.cells.data() + r * nx;
    for (int x = 0; x < nx;) {
      if (c[x]) {
        ++x;
        continue;
      }
      const int x0 = x;
      while (x < nx && !c[x]) ++x;
      runs_.push_back({x0, x - 1, -1});
    }
  }
  row_begin_[size_t(rows)] = int64_t(runs_.size());
  // Union-find over runs: two runs of rows that differ by at most one in y and z touch
  // (26-connected) when their x ranges, one widened by a cell, overlap.
  std::vector<int64_t> parent(runs_.size());
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = int64_t(i);
  auto find = [&](int64_t a) {
    while (parent[size_t(a)] != a) a = parent[size_t(a)] = parent[size_t(parent[size_t(a)])];
    return a;
  };
  auto unite = [&](int64_t a, int64_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[size_t(std::max(a, b))] = std::min(a, b);  // the root is the first run
  };
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y) {
      const int64_t r = int64_t(z) * ny + y;
      // The earlier neighbour rows: (y-1, z) and (y-1 .. y+1, z-1).
      const int nb[4][2] = {{y - 1, z}, {y - 1, z - 1}, {y, z - 1}, {y + 1, z - 1}};
      for (const auto& q : nb) {
        if (q[0] < 0 || q[0] >= ny || q[1] < 0) continue;
        const int64_t o = int64_t(q[1]) * ny + q[0];
        int64_t i = row_begin_[size_t(r)], j = row_begin_[size_t(o)];
        const int64_t ie = row_begin_[size_t(r) + 1], je = row_begin_[size_t(o) + 1];
        while (i < ie && j < je) {
          const Run &a = runs_[size_t(i)], &b = runs_[size_t(j)];
          if (a.x1 + 1 >= b.x0 && b.x1 + 1 >= a.x0) unite(i, j);
          if (a.x1 < b.x1) ++i; else ++j;
        }
      }
    }
  // Ids in the order of the components' first runs (= first cells in linear order).
  for (size_t i = 0; i < runs_.size(); ++i) {
    const int64_t root = find(int64_t(i));
    if (root == int64_t(i)) {
      runs_[i].id = int(sizes_.size());
      sizes_.push_back(0);
    } else {
      runs_[i].id = runs_[size_t(root)].id;
    }
    sizes_[size_t(runs_[i].id)] += runs_[i].x1 - runs_[i].x0 + 1;
  }
}

int FreeComponents::label(const Eigen::Vector3i& c) const {
  if (!((c.array() >= 0).all() && (c.array() < size_.array()).all())) return -1;
  const int64_t r = int64_t(c.z()) * size_.y() + c.y();
  const auto b = runs_.begin() + row_begin_[size_t(r)], e = runs_.begin() + row_begin_[size_t(r) + 1];
  const auto it = std::upper_bound(b, e, c.x(), [](int x, const Run& run) { return x < run.x0; });
  if (it == b) return -1;
  const Run& run = *(it - 1);
  return c.x() <= run.x1 ? run.id : -1;
}

std::vector<int64_t> labelFreeComponents(const VoxelGrid& grid, std::vector<int>* labels) {
  const FreeComponents fc(grid);
  labels->assign(grid.cells.size(), -1);
  const int nx = grid.size.x();
  for (size_t r = 0; r + 1 < fc.row_begin_.size(); ++r)
    for (int64_t i = fc.row_begin_[r]; i < fc.row_begin_[r + 1]; ++i) {
      const FreeComponents::Run& run = fc.runs_[size_t(i)];
      std::fill(labels->begin() + int64_t(r) * nx + run.x0, labels->begin() + int64_t(r) * nx + run.x1 + 1, run.id);
    }
  return fc.sizes_;
}

}  // namespace am_mapping
