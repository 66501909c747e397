// Implementation of ibm::Forcing<Exec>; included by forcing.cpp (CPU) and forcing.cu (CUDA) only.
#pragma once

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "ibm/forcing.h"

namespace ibm {

namespace detail {
// the IB weights of n markers of domain b: finite and ≥ 0 (0: the marker spreads nothing)
inline void check_weights(const char* who, int b, int n, const float* ds) {
  for (int j = 0; j < n; ++j)
    if (!(ds[j] >= 0.0f) || !std::isfinite(ds[j]))
      throw std::invalid_argument(std::string(who) + ": marker " + std::to_string(j) + " of domain " +
                                  std::to_string(b) + " has ds < 0 or not finite");
}
}  // namespace detail

template <class Exec>
Forcing<Exec>::Forcing(int domains, int nx, int ny, int marker_capacity, IbOptions opt, std::int64_t box_capacity)
    : B_(domains), nx_(nx), ny_(ny), M_(marker_capacity), opt_(opt),
      box_cap_(box_capacity > 0 ? box_capacity : static_cast<std::int64_t>(nx) * ny) {
  if (B_ < 1 || nx_ < 1 || ny_ < 1 || M_ < 1)
    throw std::invalid_argument("ibm::Forcing: domains, nx, ny and marker capacity must be >= 1");
  if (opt_.iterations < 1) throw std::invalid_argument("ibm::Forcing: iterations must be >= 1");
  const std::size_t nm = static_cast<std::size_t>(B_) * M_;
  const std::size_t nb = static_cast<std::size_t>(B_) * box_cap_;
  for (auto* b : {&x_, &y_, &u_, &v_, &ds_, &Fx_, &Fy_, &dFx_, &dFy_, &rho_m_, &iu_, &iv_}) {
    b->resize(nm);
    b->zero();
  }
  group_.resize(nm);
  group_.zero();
  count_.resize(B_);
  count_.zero();
  for (auto* b : {&ox_, &oy_, &w_, &h_}) {
    b->resize(B_);
    b->zero();
  }
  for (auto* b : {&rho_, &ux_, &uy_, &fx_, &fy_}) {
    b->resize(nb);
    b->zero();
  }
  counts_.assign(B_, 0);
  rects_.assign(B_, BoxRect{});
  hx_.assign(nm, 0.0f);
  hy_.assign(nm, 0.0f);
  hu_.assign(nm, 0.0f);
  hv_.assign(nm, 0.0f);
  cx_.assign(B_, 0.0f);
  cy_.assign(B_, 0.0f);
  dcx_.resize(B_);
  dcy_.resize(B_);
  gsum_.resize(static_cast<std::size_t>(B_) * 6);
  fixed_ = opt_.spreading == Spreading::fixed_point ||
           (opt_.spreading == Spreading::automatic && !std::is_same_v<Exec, ts::CpuExec>);
  if (fixed_) {
    for (auto* q : {&qx_, &qy_}) {
      q->resize(nb);
      q->zero();
    }
    bad_.resize(B_);
    bad_.zero();
  }
}

template <class Exec>
void Forcing<Exec>::set_layout(int b, int n, const float* ds, const int* group, int groups) {
  if (b < 0 || b >= B_) throw std::out_of_range("ibm::Forcing::set_layout: domain " + std::to_string(b));
  if (n < 0 || n > M_)
    throw std::invalid_argument("ibm::Forcing::set_layout: " + std::to_string(n) +
                                " markers exceed the capacity of " + std::to_string(M_));
  if (groups < 1) throw std::invalid_argument("ibm::Forcing::set_layout: groups must be >= 1");
  for (int j = 0; j < n; ++j)
    if (group[j] < 0 || group[j] >= groups)
      throw std::invalid_argument("ibm::Forcing::set_layout: marker " + std::to_string(j) + " has group " +
                                  std::to_string(group[j]) + ", expected 0.." + std::to_string(groups - 1));
  detail::check_weights("ibm::Forcing::set_layout", b, n, ds);
  if (groups > G_) {
    // grow the per-(b, g) torque points, keeping those already set
    std::vector<float> ncx(static_cast<std::size_t>(B_) * groups, 0.0f), ncy(ncx.size(), 0.0f);
    for (int d = 0; d < B_; ++d)
      for (int g = 0; g < G_; ++g) {
        ncx[static_cast<std::size_t>(d) * groups + g] = cx_[static_cast<std::size_t>(d) * G_ + g];
        ncy[static_cast<std::size_t>(d) * groups + g] = cy_[static_cast<std::size_t>(d) * G_ + g];
      }
    cx_.swap(ncx);
    cy_.swap(ncy);
    G_ = groups;
    dcx_.resize(cx_.size());
    dcy_.resize(cy_.size());
    gsum_.resize(static_cast<std::size_t>(B_) * G_ * 6);
  }
  const std::size_t off = static_cast<std::size_t>(b) * M_;
  if (n > 0) {
    ds_.upload(ds, n, off);
    group_.upload(group, n, off);
  }
  counts_[b] = n;
  count_.upload(counts_.data(), B_);
  // a new layout has no previous forces to start from
  std::vector<float> zero(static_cast<std::size_t>(M_), 0.0f);
  Fx_.upload(zero.data(), M_, off);
  Fy_.upload(zero.data(), M_, off);
}

template <class Exec>
void Forcing<Exec>::set_weights(int b, const float* ds) {
  if (b < 0 || b >= B_) throw std::out_of_range("ibm::Forcing::set_weights: domain " + std::to_string(b));
  const int n = counts_[b];
  detail::check_weights("ibm::Forcing::set_weights", b, n, ds);
  if (n > 0) ds_.upload(ds, n, static_cast<std::size_t>(b) * M_);
}

template <class Exec>
void Forcing<Exec>::reset_forces(int b, int first, int count) {
  if (b < 0 || b >= B_ || first < 0 || count < 0 || first + count > counts_[b])
    throw std::out_of_range("ibm::Forcing::reset_forces: markers " + std::to_string(first) + " + " +
                            std::to_string(count) + " of domain " + std::to_string(b));
  if (count == 0) return;
  const std::vector<float> zero(static_cast<std::size_t>(count), 0.0f);
  const std::size_t off = static_cast<std::size_t>(b) * M_ + static_cast<std::size_t>(first);
  Fx_.upload(zero.data(), count, off);
  Fy_.upload(zero.data(), count, off);
  // and the step's saved start, which a repeated force() goes back to
  if (Fx0_.size() == Fx_.size() && Fx0_.size() > 0) {
    Fx0_.upload(zero.data(), count, off);
    Fy0_.upload(zero.data(), count, off);
  }
}

template <class Exec>
void Forcing<Exec>::set_markers(int b, const float* x, const float* y, const float* u, const float* v) {
  if (b < 0 || b >= B_) throw std::out_of_range("ibm::Forcing::set_markers: domain " + std::to_string(b));
  const int n = counts_[b];
  const std::size_t off = static_cast<std::size_t>(b) * M_;
  for (int j = 0; j < n; ++j) {
    if (!std::isfinite(x[j]) || !std::isfinite(y[j]) || !std::isfinite(u[j]) || !std::isfinite(v[j]))
      throw std::invalid_argument("ibm::Forcing::set_markers: marker " + std::to_string(j) + " of domain " +
                                  std::to_string(b) + " is not finite");
  }
  std::copy(x, x + n, hx_.begin() + off);
  std::copy(y, y + n, hy_.begin() + off);
  std::copy(u, u + n, hu_.begin() + off);
  std::copy(v, v + n, hv_.begin() + off);
  if (n > 0) {
    x_.upload(x, n, off);
    y_.upload(y, n, off);
    u_.upload(u, n, off);
    v_.upload(v, n, off);
  }
  const BoxRect r = box_for_markers(opt_.kernel, nx_, ny_, x, y, n);
  if (static_cast<std::int64_t>(r.w) * r.h > box_cap_)
    throw std::runtime_error("ibm::Forcing::set_markers: the force box of domain " + std::to_string(b) + " (" +
                             std::to_string(r.w) + " x " + std::to_string(r.h) + " nodes) exceeds its capacity of " +
                             std::to_string(box_cap_) + " nodes");
  rects_[b] = r;
  rects_dirty_ = true;
}

template <class Exec>
void Forcing<Exec>::set_torque_point(int b, int g, float cx, float cy) {
  if (b < 0 || b >= B_ || g < 0 || g >= G_)
    throw std::out_of_range("ibm::Forcing::set_torque_point: domain " + std::to_string(b) + " group " +
                            std::to_string(g));
  cx_[static_cast<std::size_t>(b) * G_ + g] = cx;
  cy_[static_cast<std::size_t>(b) * G_ + g] = cy;
}

template <class Exec>
void Forcing<Exec>::upload_rects() {
  if (!rects_dirty_) return;
  std::vector<int> ox(B_), oy(B_), w(B_), h(B_);
  for (int b = 0; b < B_; ++b) {
    ox[b] = rects_[b].ox;
    oy[b] = rects_[b].oy;
    w[b] = rects_[b].w;
    h[b] = rects_[b].h;
  }
  ox_.upload(ox.data(), B_);
  oy_.upload(oy.data(), B_);
  w_.upload(w.data(), B_);
  h_.upload(h.data(), B_);
  rects_dirty_ = false;
}

template <class Exec>
BoxView Forcing<Exec>::box() {
  upload_rects();
  return BoxView{ox_.data(),  oy_.data(), w_.data(),  h_.data(), nx_, ny_, rho_.data(), ux_.data(), uy_.data(),
                 fx_ext_ ? fx_ext_ : fx_.data(), fy_ext_ ? fy_ext_ : fy_.data(), box_cap_};
}

template <class Exec>
MarkerView Forcing<Exec>::markers() {
  return MarkerView{x_.data(),  y_.data(),  u_.data(),   v_.data(),   ds_.data(), group_.data(), count_.data(),
                    Fx_.data(), Fy_.data(), dFx_.data(), dFy_.data(), rho_m_.data(), M_};
}

template <class Exec>
void Forcing<Exec>::spread(bool total, std::int64_t area) {
  if (!fixed_) {
    Exec::for_each(B_, SpreadDomain{markers(), box(), opt_.kernel, total});
    return;
  }
  const FixedView q{qx_.data(), qy_.data(), bad_.data()};
  Exec::for_each(static_cast<ts::index_t>(B_) * M_, SpreadMarkerFixed{markers(), box(), q, opt_.kernel, total});
  Exec::for_each(static_cast<ts::index_t>(B_) * area, ResolveFixed{box(), q, area});
}

template <class Exec>
std::int64_t Forcing<Exec>::max_area() const {
  std::int64_t a = 0;
  for (const BoxRect& r : rects_) a = std::max(a, static_cast<std::int64_t>(r.w) * r.h);
  return a;
}

template <class Exec>
void Forcing<Exec>::solve() {
  const std::int64_t area = max_area();
  Exec::for_each(static_cast<ts::index_t>(B_) * area, ZeroBox{box(), area, fixed_ ? bad_.data() : nullptr});
  if (opt_.warm_start) {
    spread(true, area);
  } else {
    Fx_.zero();
    Fy_.zero();
  }
  const ts::index_t nm = static_cast<ts::index_t>(B_) * M_;
  for (int k = 0; k < opt_.iterations; ++k) {
    Exec::for_each(nm, CorrectMarkers{markers(), box(), opt_.kernel, k == 0});
    spread(false, area);
  }
}

template <class Exec>
void Forcing<Exec>::interpolate(std::vector<float>& u, std::vector<float>& v) {
  const ts::index_t nm = static_cast<ts::index_t>(B_) * M_;
  iu_.zero();
  iv_.zero();
  Exec::for_each(nm, InterpolateMarkers{markers(), box(), opt_.kernel, iu_.data(), iv_.data()});
  u.resize(nm);
  v.resize(nm);
  iu_.download(u.data(), nm);
  iv_.download(v.data(), nm);
}

template <class Exec>
void Forcing<Exec>::group_loads(std::vector<double>& forces, std::vector<double>& power) {
  dcx_.upload(cx_.data(), cx_.size());
  dcy_.upload(cy_.data(), cy_.size());
  const ts::index_t n = static_cast<ts::index_t>(B_) * G_;
  Exec::for_each(n, GroupForces{markers(), dcx_.data(), dcy_.data(), G_, gsum_.data()});
  // one download of the B × G × 6 sums, split here
  sums_.resize(static_cast<std::size_t>(n) * 6);
  gsum_.download(sums_.data(), sums_.size());
  forces.resize(static_cast<std::size_t>(n) * 3);
  power.resize(static_cast<std::size_t>(n) * 3);
  for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k)
    for (std::size_t c = 0; c < 3; ++c) {
      forces[k * 3 + c] = sums_[k * 6 + c];
      power[k * 3 + c] = sums_[k * 6 + 3 + c];
    }
}

template <class Exec>
std::vector<double> Forcing<Exec>::group_forces() {
  std::vector<double> f, p;
  group_loads(f, p);
  return f;
}

template <class Exec>
void Forcing<Exec>::keep_start() {
  if (Fx0_.size() != Fx_.size()) {
    Fx0_.resize(Fx_.size());
    Fy0_.resize(Fy_.size());
  }
  if (Fx_.size() == 0) return;
  Exec::copy(Fx0_.data(), Fx_.data(), Fx_.bytes());
  Exec::copy(Fy0_.data(), Fy_.data(), Fy_.bytes());
}

template <class Exec>
void Forcing<Exec>::restore_start() {
  if (Fx0_.size() != Fx_.size() || Fx_.size() == 0) return;
  Exec::copy(Fx_.data(), Fx0_.data(), Fx_.bytes());
  Exec::copy(Fy_.data(), Fy0_.data(), Fy_.bytes());
}

template <class Exec>
void Forcing<Exec>::marker_forces(std::vector<float>& Fx, std::vector<float>& Fy) {
  const std::size_t nm = static_cast<std::size_t>(B_) * M_;
  Fx.resize(nm);
  Fy.resize(nm);
  Fx_.download(Fx.data(), nm);
  Fy_.download(Fy.data(), nm);
}

}  // namespace ibm
