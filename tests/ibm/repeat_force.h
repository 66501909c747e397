// The check behind IbmFluid.RepeatedForceDependsOnTheMarkersOnly (CPU) and
// IbmGpu.RepeatedForceDependsOnTheMarkersOnly (CUDA): the sub-iterations of the strongly coupled
// scheme call FluidBatch::force() several times per step for different markers, so a repeated
// force() must answer as the first one did for the same markers, and advance() after it must
// give the fluid that one step() with those markers gives.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "ibm/fluid_batch.h"

namespace ibm_test {

struct RepeatForceResult {
  double same_markers = 0.0;   // max |f(A, again) − f(A, first)| / max |f|
  double other_markers = 0.0;  // the same for f(B): must be large, the check can fail
  double fields = 0.0;         // max relative difference of ρ, u after advance() and after step()
};

// max |a − b| / max |a| (fields or forces of two runs; also the CPU-vs-CUDA tests')
template <class T>
double max_rel(const std::vector<T>& a, const std::vector<T>& b) {
  double s = 0.0, d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    s = std::max(s, std::fabs(static_cast<double>(a[i])));
    d = std::max(d, std::fabs(static_cast<double>(a[i]) - static_cast<double>(b[i])));
  }
  return d / std::max(s, 1e-300);
}

// two identical batches of a ring of markers in a periodic box with a shear flow; five steps
// with moving markers, then within step six: A, B, A by force() and advance() in one, step() with
// A in the other
inline RepeatForceResult repeat_force(ibm::Backend backend) {
  lbm::DomainConfig d;
  d.nx = 48;
  d.ny = 40;
  d.tau = 0.7;
  for (auto& e : d.edges) e.kind = lbm::edge_periodic;
  d.init.kind = lbm::InitialKind::fields;
  for (int y = 0; y < d.ny; ++y)
    for (int x = 0; x < d.nx; ++x) {
      d.init.rho_field.push_back(1.0f);
      d.init.ux_field.push_back(0.02f * static_cast<float>(std::sin(2.0 * 3.14159265358979 * y / d.ny)));
      d.init.uy_field.push_back(0.0f);
    }
  ibm::FluidOptions fo;
  fo.marker_capacity = 64;
  auto one = ibm::FluidBatch::create(backend, lbm::BatchConfig{{d, d}}, fo);
  auto two = ibm::FluidBatch::create(backend, lbm::BatchConfig{{d, d}}, fo);
  const int n = 48;
  std::vector<float> x(n), y(n), ds(n, 0.8f), u(n), v(n), ub(n), vb(n);
  std::vector<int> g(n);
  for (int j = 0; j < n; ++j) g[j] = j % 4;
  for (auto* f : {one.get(), two.get()})
    for (int b = 0; b < 2; ++b) {
      f->set_layout(b, n, ds.data(), g.data(), 4);
      for (int k = 0; k < 4; ++k) f->set_torque_point(b, k, 24.0f, 20.0f);
    }
  auto markers = [&](int step, float speed) {
    for (int j = 0; j < n; ++j) {
      const double a = 2.0 * 3.14159265358979 * j / n;
      x[j] = static_cast<float>(24.0 + 6.0 * std::cos(a) + 0.1 * step);
      y[j] = static_cast<float>(20.0 + 4.0 * std::sin(a));
      u[j] = speed * static_cast<float>(1.0 + 0.5 * std::sin(3.0 * a));
      v[j] = speed * static_cast<float>(0.3 * std::cos(a));
    }
  };
  for (int s = 0; s < 5; ++s) {
    markers(s, 0.01f);
    for (auto* f : {one.get(), two.get()}) {
      for (int b = 0; b < 2; ++b) f->set_markers(b, x.data(), y.data(), u.data(), v.data());
      f->step();
    }
  }
  RepeatForceResult r;
  markers(5, 0.01f);
  for (int b = 0; b < 2; ++b) one->set_markers(b, x.data(), y.data(), u.data(), v.data());
  one->force();
  const std::vector<double> fa = one->group_forces();
  for (int j = 0; j < n; ++j) {
    ub[j] = -2.0f * u[j];
    vb[j] = 0.5f * v[j] + 0.01f;
  }
  for (int b = 0; b < 2; ++b) one->set_markers(b, x.data(), y.data(), ub.data(), vb.data());
  one->force();
  const std::vector<double> fb = one->group_forces();
  for (int b = 0; b < 2; ++b) one->set_markers(b, x.data(), y.data(), u.data(), v.data());
  one->force();
  const std::vector<double> fa2 = one->group_forces();
  one->advance();
  for (int b = 0; b < 2; ++b) two->set_markers(b, x.data(), y.data(), u.data(), v.data());
  two->step();
  r.same_markers = max_rel(fa, fa2);
  r.other_markers = max_rel(fa, fb);
  r.same_markers = std::max(r.same_markers, max_rel(fa, two->group_forces()));
  for (int b = 0; b < 2; ++b) {
    const lbm::Fields p = one->fields(b), q = two->fields(b);
    r.fields = std::max({r.fields, max_rel(p.rho, q.rho), max_rel(p.ux, q.ux), max_rel(p.uy, q.uy)});
  }
  return r;
}

}  // namespace ibm_test
