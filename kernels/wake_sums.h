// Row sums of the wake metrics (definitions: src/fsi/metrics_wake.h, results_schema/metrics.md)
// over the nodes of a rotated window, from a velocity field [lu/ts] of nx × ny nodes (index
// j·nx + i). One call per row of the clip box [i0, i1] × [j0, j1] (interior nodes only, where the
// central differences exist) writes the row's 5 sums:
//   out[5r + 0] = number of nodes in the window
//   out[5r + 1] = Σ |u|²/2,  out[5r + 2] = Σ ω²/2,  out[5r + 3] = Σ (|ω| + ω)/2,  out[5r + 4] = Σ (|ω| − ω)/2
// with ω = ∂v/∂x − ∂u/∂y by central differences [1/ts]. The host adds the rows in order, so the
// result does not depend on the backend's thread count or scheduling; only the rows (5 doubles
// each) leave the device, not the field.
//
// A node (i, j) is in the window when its fish-frame coordinates
//   x_f = ((i − sx) t_x + (j − sy) t_y) / L,  y_f = ((i − sx) n_x + (j − sy) n_y) / L
// lie in [x_min, x_max] × [y_min, y_max] (closed, to eps), t the tailward axis, n = ẑ × t.
//
// Example (host, a whole field):
//   lbm::WakeRowSums f{ux, uy, nx, geometry, rows.data()};
//   ts::CpuExec::for_each(geometry.rows(), f);
#pragma once

#include <cmath>

#include "kernels/exec.h"

namespace lbm {

struct WakeGeometry {
  double sx = 0.0, sy = 0.0;    // snout, in the field's node coordinates [lu]
  double tx = 1.0, ty = 0.0;    // tailward unit axis
  double nx = 0.0, ny = 1.0;    // ẑ × t
  double length_lu = 1.0;       // L [lu]
  double x_min = -1.0, x_max = 5.0, y_min = -2.0, y_max = 2.0;  // window [L]
  double eps = 1e-9;
  int i0 = 1, i1 = 0, j0 = 1, j1 = 0;  // clip box, inclusive; empty when i1 < i0 or j1 < j0
  int rows() const { return j1 >= j0 && i1 >= i0 ? j1 - j0 + 1 : 0; }
  // the same window in the coordinates of a field whose node (0, 0) is node (x0, y0) here
  WakeGeometry in_field_at(int x0, int y0) const {
    WakeGeometry g = *this;
    g.sx -= x0;
    g.sy -= y0;
    g.i0 -= x0;
    g.i1 -= x0;
    g.j0 -= y0;
    g.j1 -= y0;
    return g;
  }
};

constexpr int kWakeSums = 5;

struct WakeRowSums {
  const float* ux;
  const float* uy;
  int nx;  // row length of ux, uy
  WakeGeometry g;
  double* out;  // kWakeSums per row

  TS_HD void operator()(ts::index_t r) const {
    const int j = g.j0 + static_cast<int>(r);
    double c = 0.0, ke = 0.0, ens = 0.0, pos = 0.0, neg = 0.0;
    for (int i = g.i0; i <= g.i1; ++i) {
      const double dx = i - g.sx, dy = j - g.sy;
      const double xf = (dx * g.tx + dy * g.ty) / g.length_lu, yf = (dx * g.nx + dy * g.ny) / g.length_lu;
      if (xf < g.x_min - g.eps || xf > g.x_max + g.eps || yf < g.y_min - g.eps || yf > g.y_max + g.eps) continue;
      const ts::index_t k = static_cast<ts::index_t>(j) * nx + i;
      const double u = ux[k], v = uy[k];
      const double om = 0.5 * (static_cast<double>(uy[k + 1]) - uy[k - 1]) -
                        0.5 * (static_cast<double>(ux[k + nx]) - ux[k - nx]);
      const double a = std::fabs(om);
      c += 1.0;
      ke += 0.5 * (u * u + v * v);
      ens += 0.5 * om * om;
      pos += 0.5 * (a + om);
      neg += 0.5 * (a - om);
    }
    double* o = out + kWakeSums * r;
    o[0] = c;
    o[1] = ke;
    o[2] = ens;
    o[3] = pos;
    o[4] = neg;
  }
};

}  // namespace lbm
