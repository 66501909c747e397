#include "fsi/coupling_qn.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace fsi {

LoadCoupler::LoadCoupler(int n, std::vector<double> scale, CouplerOptions opt)
    : n_(n), scale_(std::move(scale)), opt_(opt) {
  if (n_ < 1) throw std::invalid_argument("LoadCoupler: need at least one unknown");
  if (static_cast<int>(scale_.size()) != n_) throw std::invalid_argument("LoadCoupler: need one scale per unknown");
  for (double s : scale_)
    if (!(s > 0.0) || !std::isfinite(s)) throw std::invalid_argument("LoadCoupler: scales must be finite and > 0");
  if (!(opt_.first_weight > 0.0 && opt_.first_weight <= 1.0))
    throw std::invalid_argument("LoadCoupler: first_weight must be in (0, 1]");
  if (opt_.reuse_steps < 0) throw std::invalid_argument("LoadCoupler: reuse_steps must be >= 0");
}

void LoadCoupler::begin_step() {
  if (!now_.empty()) kept_.push_front(std::move(now_));
  while (static_cast<int>(kept_.size()) > opt_.reuse_steps) kept_.pop_back();
  now_.clear();
  have_prev_ = false;
  use_kept_ = true;
}

double LoadCoupler::update(const double* x, const double* h, double* next) {
  const auto n = static_cast<Eigen::Index>(n_);
  Eigen::VectorXd z(n), r(n);
  double hh = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double s = scale_[static_cast<std::size_t>(i)];
    z[i] = x[i] / s;
    r[i] = (h[i] - x[i]) / s;
    hh += (h[i] / s) * (h[i] / s);
  }
  answer_norm_ = std::sqrt(hh);
  const double res = r.norm();
  if (have_prev_ && res > 0.5 * res_prev_) use_kept_ = false;
  if (have_prev_) {
    Column c;
    c.dr.resize(static_cast<std::size_t>(n));
    c.dx.resize(static_cast<std::size_t>(n));
    double norm = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      c.dr[static_cast<std::size_t>(i)] = r[i] - r_prev_[static_cast<std::size_t>(i)];
      c.dx[static_cast<std::size_t>(i)] = z[i] - x_prev_[static_cast<std::size_t>(i)];
      norm += c.dr[static_cast<std::size_t>(i)] * c.dr[static_cast<std::size_t>(i)];
    }
    if (norm > 0.0 && std::isfinite(norm)) now_.insert(now_.begin(), std::move(c));  // newest first
  }
  // the columns, newest first, at most n of them
  std::vector<const Column*> cols;
  for (const Column& c : now_) cols.push_back(&c);
  if (use_kept_)
    for (const auto& step : kept_)
      for (const Column& c : step) cols.push_back(&c);
  if (static_cast<Eigen::Index>(cols.size()) > n) cols.resize(static_cast<std::size_t>(n));

  Eigen::VectorXd dz = opt_.first_weight * r;
  if (!cols.empty()) {
    const auto m = static_cast<Eigen::Index>(cols.size());
    Eigen::MatrixXd V(n, m), X(n, m);
    for (Eigen::Index j = 0; j < m; ++j)
      for (Eigen::Index i = 0; i < n; ++i) {
        V(i, j) = cols[static_cast<std::size_t>(j)]->dr[static_cast<std::size_t>(i)];
        X(i, j) = cols[static_cast<std::size_t>(j)]->dx[static_cast<std::size_t>(i)];
      }
    // least squares with column pivoting: columns that repeat others (nearly) are left out
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(V);
    qr.setThreshold(1e-10);
    const Eigen::VectorXd c = qr.solve(-r);
    if (c.allFinite()) dz = X * c + opt_.first_weight * (r + V * c);
  }
  for (Eigen::Index i = 0; i < n; ++i) next[i] = (z[i] + dz[i]) * scale_[static_cast<std::size_t>(i)];
  x_prev_.assign(z.data(), z.data() + n);
  r_prev_.assign(r.data(), r.data() + n);
  have_prev_ = true;
  res_prev_ = res;
  return res;
}

}  // namespace fsi
