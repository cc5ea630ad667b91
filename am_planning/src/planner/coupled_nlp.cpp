#include "am_planning/planner/coupled_nlp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace am_planning {

namespace {
// Degree 2s-1 <-> minimised derivative s.
int orderFromDegree(int degree) { return (degree + 1) / 2; }

Eigen::Matrix3d rotZ(double yaw) {
  Eigen::Matrix3d R;
  const double c = std::cos(yaw), s = std::sin(yaw);
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}
Eigen::Matrix3d rotZDerivative(double yaw) {
  Eigen::Matrix3d R;
  const double c = std::cos(yaw), s = std::sin(yaw);
  R << -s, -c, 0, c, -s, 0, 0, 0, 0;
  return R;
}

}  // namespace

CoupledNlp::CoupledNlp(NlpSetup setup)
    : setup_(std::move(setup)),
      n_(static_cast<int>(setup_.polyhedra.size())),
      nj_(setup_.robot.dof()),
      np_(setup_.final_map.numParams()),
      nz_(n_ + (4 + nj_) * (n_ - 1) + np_),
      joint_min_(setup_.robot.jointMin()),
      joint_max_(setup_.robot.jointMax()),
      s_pos_(orderFromDegree(setup_.config.position_degree)),
      s_yaw_(orderFromDegree(setup_.config.yaw_degree)),
      s_joint_(orderFromDegree(setup_.config.joint_degree)),
      pos_(s_pos_, 3),
      yaw_(s_yaw_, 1),
      joint_(s_joint_, nj_) {
  if (n_ < 1) throw std::invalid_argument("CoupledNlp: no segments");
  if (nj_ < 1 || nj_ > kMaxJoints) throw std::invalid_argument("CoupledNlp: the arm needs 1 to kMaxJoints joints");
  if (setup_.start.joints.size() != nj_ || setup_.start.joint_rates.size() != nj_ ||
      setup_.config.limits.joint_rate_max.size() != nj_)
    throw std::invalid_argument("CoupledNlp: start joints, joint rates and joint rate limits need one entry per joint");
  if (setup_.window_end && (setup_.window_end->joints.size() != nj_ || setup_.window_end->joint_rates.size() != nj_))
    throw std::invalid_argument("CoupledNlp: the window's end joints and joint rates need one entry per joint");
  // The position spline must reach acceleration (s >= 3) so the start acceleration and the
  // end-at-rest acceleration are imposed; yaw and joints need their rates (s >= 2).
  if (s_pos_ < 3 || s_yaw_ < 2 || s_joint_ < 2) throw std::invalid_argument("CoupledNlp: degrees too low");
  if (setup_.window_end && np_ > 0)
    throw std::invalid_argument("CoupledNlp: a window that ends in a given state has no final-configuration parameters");
  // An empty map: the end configuration zero with no parameters (the window case below).
  if (setup_.final_map.offset.size() == 0) setup_.final_map.offset.setZero(1 + nj_);
  if (setup_.final_map.J.size() == 0) setup_.final_map.J.resize(1 + nj_, 0);
  if (setup_.window_end) {
    setup_.final_map.offset.setZero(1 + nj_);
    setup_.final_map.J.resize(1 + nj_, 0);
    setup_.final_map.p_lower.resize(0);
    setup_.final_map.p_upper.resize(0);
  }
  if (setup_.final_map.offset.size() != 1 + nj_ || setup_.final_map.J.rows() != 1 + nj_)
    throw std::invalid_argument("CoupledNlp: the final-configuration map needs 1 + joints rows");
}

Eigen::Vector3d CoupledNlp::endPosition(const Eigen::VectorXd& z, Eigen::Matrix<double, 3, Eigen::Dynamic>* dp) const {
  if (setup_.window_end) {
    if (dp) dp->resize(3, 0);
    return setup_.window_end->position;
  }
  const Eigen::VectorXd cfg = setup_.final_map.config(z.tail(np_));
  const ChainPoints arm = setup_.robot.arm.evaluate(cfg.tail(nj_), dp != nullptr);
  const Eigen::Vector3d& pee = arm.endEffector();
  const Eigen::Matrix3d Rz = rotZ(cfg(0));
  if (dp) {
    Eigen::Matrix<double, 3, Eigen::Dynamic> dcfg(3, 1 + nj_);
    dcfg.col(0) = -rotZDerivative(cfg(0)) * pee;
    dcfg.rightCols(nj_) = -Rz * arm.points_dq.back();
    *dp = dcfg * setup_.final_map.J;
  }
  return setup_.goal.position - Rz * pee;
}

void CoupledNlp::update(const Eigen::VectorXd& z, bool with_gradient) {
  if (z.size() != nz_) throw std::invalid_argument("CoupledNlp: wrong variable count");
  if (cached_z_.size() == nz_ && (cached_grad_ || !with_gradient) && cached_z_ == z) return;
  const StartState& st = setup_.start;
  const Eigen::VectorXd T = z.head(n_);
  for (int i = 0; i < n_; ++i)
    if (!(T(i) > 0.0) || !std::isfinite(T(i))) throw std::domain_error("CoupledNlp: non-positive duration");
  Eigen::MatrixXd wp(n_ - 1, 3), wy(n_ - 1, 1), wj(n_ - 1, nj_);
  for (int j = 0; j + 1 < n_; ++j) {
    for (int d = 0; d < 3; ++d) wp(j, d) = z(idxPos(j, d));
    wy(j, 0) = z(idxYaw(j));
    for (int d = 0; d < nj_; ++d) wj(j, d) = z(idxJoint(j, d));
  }
  const std::optional<StartState>& we = setup_.window_end;
  Eigen::VectorXd cfg(1 + nj_);
  if (we) cfg << we->yaw, we->joints;
  else cfg = setup_.final_map.config(z.tail(np_));
  Eigen::Matrix<double, 3, Eigen::Dynamic> dxT;
  const Eigen::Vector3d xT = endPosition(z, &dxT);
  dtail_pos_ = dxT;
  dtail_yaw_ = setup_.final_map.J.topRows(1);
  dtail_joint_ = setup_.final_map.J.bottomRows(nj_);

  Eigen::MatrixXd hp = Eigen::MatrixXd::Zero(s_pos_, 3), tp = Eigen::MatrixXd::Zero(s_pos_, 3);
  hp.row(0) = st.position.transpose();
  hp.row(1) = st.velocity.transpose();
  hp.row(2) = st.acceleration.transpose();
  tp.row(0) = xT.transpose();
  if (we) {
    tp.row(1) = we->velocity.transpose();
    tp.row(2) = we->acceleration.transpose();
  }
  Eigen::MatrixXd hy = Eigen::MatrixXd::Zero(s_yaw_, 1), ty = Eigen::MatrixXd::Zero(s_yaw_, 1);
  hy(0, 0) = st.yaw;
  hy(1, 0) = st.yaw_rate;
  ty(0, 0) = cfg(0);
  if (we) ty(1, 0) = we->yaw_rate;
  Eigen::MatrixXd hj = Eigen::MatrixXd::Zero(s_joint_, nj_), tj = Eigen::MatrixXd::Zero(s_joint_, nj_);
  hj.row(0) = st.joints.transpose();
  hj.row(1) = st.joint_rates.transpose();
  tj.row(0) = cfg.tail(nj_).transpose();
  if (we) tj.row(1) = we->joint_rates.transpose();
  pos_.build(hp, tp, wp, T, with_gradient);
  yaw_.build(hy, ty, wy, T, with_gradient);
  joint_.build(hj, tj, wj, T, with_gradient);
  cached_z_ = z;
  cached_grad_ = with_gradient;
}

void CoupledNlp::channel(const MincoSpline& sp, int which, int seg, double frac, int k, bool grad,
                         ChannelEval* out) const {
  // Hot path (every sample of every SLSQP evaluation): bases on the stack, plain loops.
  const int N = sp.numCoeffs();
  if (N > 16) throw std::invalid_argument("CoupledNlp: polynomial degree above 15");
  const double Ti = sp.durations()(seg);
  const double tau = frac * Ti;
  double beta[16] = {0.0}, beta1[16] = {0.0};
  {
    double p = 1.0;
    for (int j = k; j < N; ++j, p *= tau) {
      double f = 1.0;
      for (int m = 0; m < k; ++m) f *= static_cast<double>(j - m);
      beta[j] = f * p;
    }
    p = 1.0;
    for (int j = k + 1; j < N; ++j, p *= tau) {
      double f = 1.0;
      for (int m = 0; m < k + 1; ++m) f *= static_cast<double>(j - m);
      beta1[j] = f * p;
    }
  }
  const int dim = sp.dim();
  const int r0 = N * seg;
  const Eigen::MatrixXd& C = sp.coeffs();
  auto dotCol = [&](const double* b, const Eigen::MatrixXd& M, int col) {
    double acc = 0.0;
    const double* m = M.data() + static_cast<size_t>(col) * M.rows() + r0;  // column-major
    for (int j = 0; j < N; ++j) acc += b[j] * m[j];
    return acc;
  };
  out->value.resize(dim);
  for (int d = 0; d < dim; ++d) out->value(d) = dotCol(beta, C, d);
  if (!grad) return;
  out->jac.setZero(dim, nz_);
  const Eigen::MatrixXd& dtail = which == 0 ? dtail_pos_ : which == 1 ? dtail_yaw_ : dtail_joint_;
  double g_tail = 0.0;
  {
    const double* t = sp.dCdTailValue().data() + r0;
    for (int j = 0; j < N; ++j) g_tail += beta[j] * t[j];
  }
  for (int d = 0; d < dim; ++d) {
    for (int j = 0; j + 1 < n_; ++j) {
      const int idx = which == 0 ? idxPos(j, d) : which == 1 ? idxYaw(j) : idxJoint(j, d);
      out->jac(d, idx) = dotCol(beta, sp.dCdWaypoint(), j);
    }
    if (np_ > 0) out->jac.row(d).segment(idxParam(0), np_) += g_tail * dtail.row(d);
    for (int l = 0; l < n_; ++l) out->jac(d, idxT(l)) += dotCol(beta, sp.dCdDuration(l), d);
    // Direct dependence through tau = frac * T_seg.
    out->jac(d, idxT(seg)) += frac * dotCol(beta1, C, d);
  }
}

double CoupledNlp::cost(const Eigen::VectorXd& z, Eigen::VectorXd* grad, double* c_x, double* c_psi,
                        double* c_theta) {
  update(z, grad != nullptr);
  const CostWeights& w = setup_.config.weights;
  // l1 penalises the jerk x''' (3rd derivative of position), l2 the yaw rate psi' (1st
  // derivative), l3 the joint rates theta' (1st derivative), l4 the arrival time.
  Eigen::MatrixXd dCx, dCy, dCj;
  Eigen::VectorXd dTx, dTy, dTj;
  const double ex = pos_.effort(3, grad ? &dCx : nullptr, grad ? &dTx : nullptr);
  const double ey = yaw_.effort(1, grad ? &dCy : nullptr, grad ? &dTy : nullptr);
  const double ej = joint_.effort(1, grad ? &dCj : nullptr, grad ? &dTj : nullptr);
  if (c_x) *c_x = ex;
  if (c_psi) *c_psi = ey;
  if (c_theta) *c_theta = ej;
  const double Ttot = z.head(n_).sum();
  double J = w.jerk * ex + w.yaw_rate * ey + w.joint_rate * ej + w.time * Ttot;
  if (grad) grad->setZero(nz_);
  if (w.heading > 0.0) J += headingCost(z, w.heading, grad);
  if (!grad) return J;
  auto accumulate = [&](const MincoSpline& sp, int which, double weight, const Eigen::MatrixXd& dJdC,
                        const Eigen::VectorXd& dJdT) {
    const Eigen::MatrixXd& dtail = which == 0 ? dtail_pos_ : which == 1 ? dtail_yaw_ : dtail_joint_;
    for (int d = 0; d < sp.dim(); ++d) {
      const auto g = dJdC.col(d);
      for (int j = 0; j + 1 < n_; ++j) {
        const int idx = which == 0 ? idxPos(j, d) : which == 1 ? idxYaw(j) : idxJoint(j, d);
        (*grad)(idx) += weight * g.dot(sp.dCdWaypoint().col(j));
      }
      if (np_ > 0) grad->segment(idxParam(0), np_) += weight * g.dot(sp.dCdTailValue()) * dtail.row(d).transpose();
      for (int l = 0; l < n_; ++l) (*grad)(idxT(l)) += weight * g.dot(sp.dCdDuration(l).col(d));
    }
    grad->head(n_) += weight * dJdT;
  };
  accumulate(pos_, 0, w.jerk, dCx, dTx);
  accumulate(yaw_, 1, w.yaw_rate, dCy, dTy);
  accumulate(joint_, 2, w.joint_rate, dCj, dTj);
  grad->head(n_).array() += w.time;
  return J;
}

double CoupledNlp::headingCost(const Eigen::VectorXd& z, double weight, Eigen::VectorXd* grad) const {
  double c = 0.0;
  const int m = std::min<int>(static_cast<int>(setup_.heading_ref.size()), n_ - 1);
  for (int j = 0; j < m; ++j) {
    const double ref = setup_.heading_ref[j];
    if (!std::isfinite(ref)) continue;
    const double e = z(idxYaw(j)) - ref;
    c += weight * (1.0 - std::cos(e));
    if (grad) (*grad)(idxYaw(j)) += weight * std::sin(e);
  }
  return c;
}

std::vector<double> headingReferences(const Eigen::Vector3d& start, double start_yaw,
                                      const std::vector<Eigen::Vector3d>& waypoints, double min_step_m) {
  std::vector<double> refs;
  Eigen::Vector3d from = start;
  double previous = start_yaw;
  for (const Eigen::Vector3d& w : waypoints) {
    const Eigen::Vector2d step = (w - from).head<2>();
    from = w;
    const bool moves = step.norm() >= min_step_m;
    if (moves) previous += std::remainder(std::atan2(step.y(), step.x()) - previous, 2.0 * M_PI);
    refs.push_back(moves ? previous : std::numeric_limits<double>::quiet_NaN());
  }
  return refs;
}

int CoupledNlp::rowsPerSample(int segment) const {
  const int nf = setup_.polyhedra[segment].numFaces();
  const int nv = static_cast<int>(setup_.robot.body_vertices.size()) + nj_ + 1;
  return (setup_.config.envelope == Envelope::kPolyhedron ? nv * nf : nf) + limitRows();
}

RowKind CoupledNlp::rowKind(int segment, int r) const {
  const int geo = rowsPerSample(segment) - limitRows();
  if (r < geo) return RowKind::kHull;
  r -= geo;
  if (r < 6) return RowKind::kVelocity;
  if (r < 12) return RowKind::kAcceleration;
  if (r < 14) return RowKind::kYawRate;
  if (r < 14 + 2 * nj_) return RowKind::kJointRate;
  return RowKind::kJointLimit;
}

/// One sample of sampleRows: the channel evaluations (the persistent buffers, under the names
/// of the flat outputs), and the hull geometry and limit normalisation that the row values
/// leave to the row gradients.
struct CoupledNlp::SampleState {
  static constexpr int kMaxLimitPairs = kMaxLimitRows / 2;
  SampleState(ChannelEval* ce, std::vector<Eigen::Vector3d>* vertices, std::vector<PointJointJacobian>* d_dtheta,
              const am_mapping::Polyhedron& p, bool poly, int rows, int limit_rows)
      : x(ce[0]), v(ce[1]), a(ce[2]), y(ce[3]), yd(ce[4]), th(ce[5]), thd(ce[6]), verts(*vertices), dv(*d_dtheta),
        poly(p), poly_env(poly), nf(p.numFaces()), geo(rows - limit_rows), limit_pairs(limit_rows / 2) {}
  ChannelEval &x, &v, &a, &y, &yd, &th, &thd;
  std::vector<Eigen::Vector3d>& verts;  ///< body-frame hull vertices (the persistent buffer)
  std::vector<PointJointJacobian>& dv;  ///< their d / d theta
  const am_mapping::Polyhedron& poly;
  const bool poly_env;
  const int nf, geo, limit_pairs;
  AttitudeJacobian att;
  double lim_scale[kMaxLimitPairs];
  // Gradient sources of the limit rows: (channel Jacobian, row), no copies.
  const Eigen::MatrixXd* src[kMaxLimitPairs];
  int srow[kMaxLimitPairs];
};

void CoupledNlp::sampleRows(const Eigen::VectorXd& z, const SamplePoint& sp, Eigen::VectorXd* values,
                            Eigen::MatrixXd* jac, const std::vector<int>* rows) {
  const bool g = jac != nullptr;
  update(z, g);
  const int m = rowsPerSample(sp.segment);
  // Persistent buffers (this runs for every screened sample at every SLSQP evaluation).
  SampleState s(ce_, &verts_, &dverts_, setup_.polyhedra[sp.segment], setup_.config.envelope == Envelope::kPolyhedron, m,
                limitRows());
  channel(pos_, 0, sp.segment, sp.fraction, 0, g, &s.x);
  channel(pos_, 0, sp.segment, sp.fraction, 1, g, &s.v);
  channel(pos_, 0, sp.segment, sp.fraction, 2, g, &s.a);
  channel(yaw_, 1, sp.segment, sp.fraction, 0, g, &s.y);
  channel(yaw_, 1, sp.segment, sp.fraction, 1, g, &s.yd);
  channel(joint_, 2, sp.segment, sp.fraction, 0, g, &s.th);
  channel(joint_, 2, sp.segment, sp.fraction, 1, g, &s.thd);
  values->resize(m);
  // Values of every row.
  envelopeRowValues(g, &s, values);
  limitRowValues(&s, values);
  if (!g) return;
  limitGradientSources(&s);
  rowGradients(s, rows, jac);
}

void CoupledNlp::envelopeRowValues(bool grad, SampleState* s, Eigen::VectorXd* values) const {
  const PlannerConfig& cf = setup_.config;
  const am_mapping::Polyhedron& poly = s->poly;
  const double margin = cf.safety_margin + setup_.sample_margin;
  const int nf = s->nf;
  if (s->poly_env) {
    robotHullVerticesBody(setup_.robot, s->th.value, &s->verts, grad ? &s->dv : nullptr);
    s->att = attitudeWithJacobian(s->a.value, s->y.value(0));
    for (size_t k = 0; k < s->verts.size(); ++k) {
      const Eigen::Vector3d w = s->x.value + s->att.R * s->verts[k];
      values->segment(static_cast<int>(k) * nf, nf) = poly.A * w - (poly.b.array() - margin).matrix();
    }
  } else {
    values->head(nf) = poly.A * s->x.value - (poly.b.array() - cf.sphere_radius - margin).matrix();
  }
}

void CoupledNlp::limitRowValues(SampleState* s, Eigen::VectorXd* values) const {
  // Limit rows in pairs (+value, -value), normalised by the limit so that every row is
  // dimensionless and of order one. Joint limits are hard: sampled with a small inner margin
  // so the continuous trajectory stays inside (none where the start itself is closer).
  const DynamicLimits& L = setup_.config.limits;
  double* lim_scale = s->lim_scale;
  double lim_val[SampleState::kMaxLimitPairs], lim_hi[SampleState::kMaxLimitPairs], lim_lo[SampleState::kMaxLimitPairs];
  int q = 0;
  for (int d = 0; d < 3; ++d, ++q) lim_val[q] = s->v.value(d), lim_hi[q] = L.v_max(d), lim_lo[q] = -L.v_max(d), lim_scale[q] = L.v_max(d);
  for (int d = 0; d < 3; ++d, ++q) lim_val[q] = s->a.value(d), lim_hi[q] = L.a_max(d), lim_lo[q] = -L.a_max(d), lim_scale[q] = L.a_max(d);
  lim_val[q] = s->yd.value(0), lim_hi[q] = L.yaw_rate_max, lim_lo[q] = -L.yaw_rate_max, lim_scale[q] = L.yaw_rate_max, ++q;
  for (int d = 0; d < nj_; ++d, ++q)
    lim_val[q] = s->thd.value(d), lim_hi[q] = L.joint_rate_max(d), lim_lo[q] = -L.joint_rate_max(d), lim_scale[q] = L.joint_rate_max(d);
  for (int d = 0; d < nj_; ++d, ++q) {
    const double q0 = setup_.start.joints(d);
    lim_val[q] = s->th.value(d);
    lim_hi[q] = joint_max_(d) - std::clamp(0.5 * (joint_max_(d) - q0), 0.0, 2e-3);
    lim_lo[q] = joint_min_(d) + std::clamp(0.5 * (q0 - joint_min_(d)), 0.0, 2e-3);
    lim_scale[q] = 1.0;
  }
  const int geo = s->geo;
  for (int k = 0; k < s->limit_pairs; ++k) {
    (*values)(geo + 2 * k) = (lim_val[k] - lim_hi[k]) / lim_scale[k];
    (*values)(geo + 2 * k + 1) = (lim_lo[k] - lim_val[k]) / lim_scale[k];
  }
}

void CoupledNlp::limitGradientSources(SampleState* s) {
  int k = 0;
  for (int d = 0; d < 3; ++d, ++k) s->src[k] = &s->v.jac, s->srow[k] = d;
  for (int d = 0; d < 3; ++d, ++k) s->src[k] = &s->a.jac, s->srow[k] = d;
  s->src[k] = &s->yd.jac, s->srow[k] = 0, ++k;
  const int nj = static_cast<int>(s->th.value.size());
  for (int d = 0; d < nj; ++d, ++k) s->src[k] = &s->thd.jac, s->srow[k] = d;
  for (int d = 0; d < nj; ++d, ++k) s->src[k] = &s->th.jac, s->srow[k] = d;
}

void CoupledNlp::rowGradients(const SampleState& s, const std::vector<int>* rows, Eigen::MatrixXd* jac) {
  const int geo = s.geo, nf = s.nf;
  // d(world vertex)/dz, lazily per needed vertex, in persistent buffers.
  std::vector<Eigen::MatrixXd>& Jw = jw_;
  if (Jw.size() < s.verts.size()) Jw.resize(s.verts.size());
  jw_ok_.assign(s.verts.size(), 0);
  auto rowGrad = [&](int r, auto out) {  // out: a row block of jac, written through
    if (r < geo) {
      if (!s.poly_env) {
        out = s.poly.A.row(r) * s.x.jac;
        return;
      }
      const int k = r / nf, f = r % nf;
      if (!jw_ok_[k]) {
        jw_ok_[k] = 1;
        Jw[k] = s.x.jac;
        for (int c = 0; c < 3; ++c) Jw[k] += (s.att.dR_dacc[c] * s.verts[k]) * s.a.jac.row(c);
        Jw[k] += (s.att.dR_dyaw * s.verts[k]) * s.y.jac;
        // A coefficient-wise product: with the run-time joint count as its inner size, a plain
        // product would go through Eigen's general matrix kernel, slow at these sizes.
        Jw[k].noalias() += (s.att.R * s.dv[k]).lazyProduct(s.th.jac);
      }
      out = s.poly.A.row(f) * Jw[k];
      return;
    }
    const int k = (r - geo) / 2;
    const double sign = (r - geo) % 2 == 0 ? 1.0 : -1.0;
    out = (sign / s.lim_scale[k]) * s.src[k]->row(s.srow[k]);
  };
  if (rows) {
    jac->resize(static_cast<int>(rows->size()), nz_);
    for (size_t i = 0; i < rows->size(); ++i) rowGrad((*rows)[i], jac->row(static_cast<int>(i)));
  } else {
    const int m = geo + limitRows();
    jac->resize(m, nz_);
    for (int r = 0; r < m; ++r) rowGrad(r, jac->row(r));
  }
}

int CoupledNlp::numTerminalRows() const {
  return !setup_.window_end && setup_.goal.mode == DirectionMode::kRange ? 6 : 0;
}

void CoupledNlp::terminalRows(const Eigen::VectorXd& z, Eigen::VectorXd* values, Eigen::MatrixXd* jac) const {
  const int m = numTerminalRows();
  values->resize(m);
  if (jac) jac->setZero(m, nz_);
  if (m == 0) return;
  const Eigen::VectorXd cfg = setup_.final_map.config(z.tail(np_));
  // At rest R(T) = Rz(psi): a_e(T) = Rz(psi) a(theta), a the approach axis in the body frame.
  const ChainPoints arm = setup_.robot.arm.evaluate(cfg.tail(nj_), jac != nullptr);
  const Eigen::Matrix3d Rz = rotZ(cfg(0));
  const Eigen::Vector3d ae = Rz * arm.approach;
  Eigen::MatrixXd dae;  // 3 x np
  if (jac) {
    Eigen::Matrix<double, 3, Eigen::Dynamic> dae_dcfg(3, 1 + nj_);  // columns: d/dpsi, d/dtheta_i
    dae_dcfg.col(0) = rotZDerivative(cfg(0)) * arm.approach;
    dae_dcfg.rightCols(nj_) = Rz * arm.approach_dq;
    dae = dae_dcfg * setup_.final_map.J;
  }
  // Aim a hair inside the range, so that rounding never leaves a_e(T) just outside it; a
  // zero-width component (enforced exactly through p, e.g. a_z = 0) gets no inner margin.
  for (int c = 0; c < 3; ++c) {
    const double inner = std::min(1e-8, 0.25 * (setup_.goal.direction_max(c) - setup_.goal.direction_min(c)));
    (*values)(2 * c) = ae(c) - (setup_.goal.direction_max(c) - inner);
    (*values)(2 * c + 1) = (setup_.goal.direction_min(c) + inner) - ae(c);
    if (jac) {
      jac->row(2 * c).segment(idxParam(0), np_) = dae.row(c);
      jac->row(2 * c + 1).segment(idxParam(0), np_) = -dae.row(c);
    }
  }
}

CoupledTrajectory CoupledNlp::trajectory(const Eigen::VectorXd& z) {
  update(z, false);
  CoupledTrajectory traj;
  traj.position = pos_.toPolynomial();
  traj.yaw = yaw_.toPolynomial();
  traj.joints = joint_.toPolynomial();
  return traj;
}

}  // namespace am_planning
