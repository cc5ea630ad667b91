#include "am_planning/trajectory/minco_spline.h"

#include <cmath>
#include <stdexcept>

namespace am_planning {

namespace {
// j! / (j-k)!  (falling factorial), the factor of d^k/dtau^k tau^j.
double falling(int j, int k) {
  double f = 1.0;
  for (int m = 0; m < k; ++m) f *= static_cast<double>(j - m);
  return f;
}
}  // namespace

Eigen::RowVectorXd monomialBasis(int num_coeffs, double tau, int derivative) {
  Eigen::RowVectorXd b = Eigen::RowVectorXd::Zero(num_coeffs);
  double p = 1.0;  // tau^(j - derivative), built up by multiplication (pow is slow here)
  for (int j = derivative; j < num_coeffs; ++j) {
    b(j) = falling(j, derivative) * p;
    p *= tau;
  }
  return b;
}

Eigen::MatrixXd derivativeGram(int num_coeffs, int k, double T, Eigen::MatrixXd* dQ) {
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(num_coeffs, num_coeffs);
  if (dQ) *dQ = Eigen::MatrixXd::Zero(num_coeffs, num_coeffs);
  for (int j = k; j < num_coeffs; ++j)
    for (int l = k; l < num_coeffs; ++l) {
      const int p = j + l - 2 * k;  // integrand tau^p
      const double f = falling(j, k) * falling(l, k);
      Q(j, l) = f * std::pow(T, p + 1) / (p + 1);
      if (dQ) (*dQ)(j, l) = f * std::pow(T, p);
    }
  return Q;
}

void MincoSpline::build(const Eigen::MatrixXd& head, const Eigen::MatrixXd& tail, const Eigen::MatrixXd& waypoints,
                        const Eigen::VectorXd& durations, bool with_sensitivity) {
  n_ = static_cast<int>(durations.size());
  if (n_ < 1 || waypoints.rows() != n_ - 1 || head.rows() != s_ || tail.rows() != s_)
    throw std::invalid_argument("MincoSpline::build: inconsistent sizes");
  T_ = durations;
  const int N = 2 * s_;  // coefficients per segment
  const int rows = N * n_;
  M_ = Eigen::MatrixXd::Zero(rows, rows);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(rows, dim_);
  // Start: derivatives 0..s-1 of segment 0 at tau = 0.
  for (int k = 0; k < s_; ++k) {
    M_(k, k) = falling(k, k);
    rhs.row(k) = head.row(k);
  }
  // Interior joint j between segments j and j+1: end value = waypoint, then continuity of
  // derivatives 0..2s-2 (2s rows), which makes the optimal spline C^(2s-2).
  for (int j = 0; j + 1 < n_; ++j) {
    const int r = s_ + N * j;
    M_.block(r, N * j, 1, N) = monomialBasis(N, T_(j), 0);
    rhs.row(r) = waypoints.row(j);
    for (int k = 0; k <= N - 2; ++k) {
      M_.block(r + 1 + k, N * j, 1, N) = monomialBasis(N, T_(j), k);
      M_(r + 1 + k, N * (j + 1) + k) = -falling(k, k);
    }
  }
  // End: derivatives 0..s-1 of the last segment at tau = T_n.
  for (int k = 0; k < s_; ++k) {
    M_.block(rows - s_ + k, N * (n_ - 1), 1, N) = monomialBasis(N, T_(n_ - 1), k);
    rhs.row(rows - s_ + k) = tail.row(k);
  }
  lu_.compute(M_);
  C_ = lu_.solve(rhs);
  if (!with_sensitivity) return;

  // Waypoint j enters only row r = s + 2s j: dC/dq_j = M^-1 e_r (same for every dimension).
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(rows, std::max(n_ - 1, 0));
  for (int j = 0; j + 1 < n_; ++j) E(s_ + N * j, j) = 1.0;
  Gq_ = n_ > 1 ? Eigen::MatrixXd(lu_.solve(E)) : Eigen::MatrixXd(rows, 0);
  Eigen::VectorXd et = Eigen::VectorXd::Zero(rows);
  et(rows - s_) = 1.0;
  Gtail_ = lu_.solve(et);
  // dC/dT_l = -M^-1 (dM/dT_l) C; dM/dT_l only touches the rows that evaluate segment l at T_l,
  // where d beta_k(T)/dT = beta_(k+1)(T).
  GT_.assign(n_, Eigen::MatrixXd());
  for (int l = 0; l < n_; ++l) {
    Eigen::MatrixXd R = Eigen::MatrixXd::Zero(rows, dim_);
    const auto Cl = C_.middleRows(N * l, N);
    if (l + 1 < n_) {
      const int r = s_ + N * l;
      R.row(r) = monomialBasis(N, T_(l), 1) * Cl;
      for (int k = 0; k <= N - 2; ++k) R.row(r + 1 + k) = monomialBasis(N, T_(l), k + 1) * Cl;
    } else {
      for (int k = 0; k < s_; ++k) R.row(rows - s_ + k) = monomialBasis(N, T_(l), k + 1) * Cl;
    }
    GT_[l] = -lu_.solve(R);
  }
}

double MincoSpline::effort(int derivative, Eigen::MatrixXd* dJdC, Eigen::VectorXd* dJdT) const {
  const int N = 2 * s_;
  double J = 0.0;
  if (dJdC) *dJdC = Eigen::MatrixXd::Zero(C_.rows(), C_.cols());
  if (dJdT) *dJdT = Eigen::VectorXd::Zero(n_);
  for (int i = 0; i < n_; ++i) {
    Eigen::MatrixXd dQ;
    const Eigen::MatrixXd Q = derivativeGram(N, derivative, T_(i), dJdT ? &dQ : nullptr);
    const auto Ci = C_.middleRows(N * i, N);
    const Eigen::MatrixXd QC = Q * Ci;
    J += (Ci.transpose() * QC).trace();
    if (dJdC) dJdC->middleRows(N * i, N) = 2.0 * QC;
    if (dJdT) (*dJdT)(i) = (Ci.transpose() * dQ * Ci).trace();
  }
  return J;
}

PiecewisePolynomial MincoSpline::toPolynomial() const {
  const int N = 2 * s_;
  std::vector<PolynomialSegment> segs;
  for (int i = 0; i < n_; ++i) segs.push_back({T_(i), C_.middleRows(N * i, N).transpose()});
  return PiecewisePolynomial(std::move(segs));
}

}  // namespace am_planning
