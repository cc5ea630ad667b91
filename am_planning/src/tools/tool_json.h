// Small helpers shared by the command-line tools (am_plan, am_bench_planner): JSON text
// (strings, numbers with non-finite -> null, 3-vectors) and order statistics of timings.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace am_planning::tools {

inline std::string jstr(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\', o += c;
    else if (c == '\n') o += "\\n";
    else if (static_cast<unsigned char>(c) < 0x20) o += ' ';
    else o += c;
  }
  return o + "\"";
}

inline std::string jnum(double v) {
  if (!std::isfinite(v)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

inline std::string jvec(const Eigen::Vector3d& v) {
  return "[" + jnum(v.x()) + ", " + jnum(v.y()) + ", " + jnum(v.z()) + "]";
}

/// A JSON array of any vector's entries (e.g. one per joint).
inline std::string jlist(const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + jnum(v(i));
  return s + "]";
}

/// Quantile q in [0, 1] by linear interpolation between order statistics; NaN when empty.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

inline double median(const std::vector<double>& v) { return quantile(v, 0.5); }

}  // namespace am_planning::tools
