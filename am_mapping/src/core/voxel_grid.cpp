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

VoxelGrid inflate(const VoxelGrid& grid, double radius) {
  VoxelGrid out = grid;
  if (radius <= 0.0) return out;
  const std::vector<float> d2 = squaredDistanceCells(grid);
  // Squared distances between cell centres are integers; the tolerance keeps a radius
  // that is an exact multiple of the resolution inclusive.
  const double r = radius / grid.resolution;
  const float limit = float(r * r + 1e-6);
  for (size_t i = 0; i < d2.size(); ++i) out.cells[i] = d2[i] <= limit ? 1 : 0;
  return out;
}

VoxelGrid surfaceCells(const VoxelGrid& grid) {
  // A blocked cell is interior when its whole 3x3x3 neighbourhood is blocked (out-of-grid
  // counts as blocked): a separable erosion, one 3-wide AND per axis.
  const int nx = grid.size.x(), ny = grid.size.y(), nz = grid.size.z();
  std::vector<uint8_t> a = grid.cells, b(a.size());
  const int64_t sx = 1, sy = nx, sz = int64_t(nx) * ny;
  const int n[3] = {nx, ny, nz};
  const int64_t stride[3] = {sx, sy, sz};
  for (int axis = 0; axis < 3; ++axis) {
    for (int64_t i = 0; i < int64_t(a.size()); ++i) {
      const Eigen::Vector3i c = grid.cellOf(i);
      uint8_t v = a[size_t(i)];
      if (v && c(axis) > 0) v = a[size_t(i - stride[axis])];
      if (v && c(axis) + 1 < n[axis]) v = a[size_t(i + stride[axis])];
      b[size_t(i)] = v;
    }
    std::swap(a, b);
  }
  VoxelGrid out = grid;
  for (size_t i = 0; i < a.size(); ++i) out.cells[i] = (grid.cells[i] && !a[i]) ? 1 : 0;
  return out;
}

}  // namespace am_mapping
