// Wake metrics over the wake window (SPEC §6) from one lattice velocity field.
//
// Fish frame: origin at the snout, x_f tailward (−heading), y_f = ẑ × x_f; lengths in body
// lengths L. For the default heading −x the fish frame has the lab axes. The wake window is
// x_f ∈ [−1, 5] L, y_f ∈ [−2, 2] L (closed). Over the lattice nodes in the window:
//   WKE       = mean |u|²/2                         [m²/s²]
//   enstrophy = mean ω²/2                           [1/s²]
//   AATV+     = mean (|ω| + ω)/2 (counter-clockwise) [1/s]
//   AATV−     = mean (|ω| − ω)/2 (clockwise)         [1/s]
// with ω = ∂v/∂x − ∂u/∂y by second-order central differences on the lattice (exact for
// fields quadratic in x and y). ω is the same in the lab and fish frames (a proper rotation).
// Clipping: a node counts if it is in the window AND in the domain interior (1 <= i <= nx−2,
// 1 <= j <= ny−2), where the central differences exist; the means divide by the number of
// nodes that count, so they are means over the part of the window inside the fluid domain, and
// `coverage` = that number / the window's nominal area in nodes (6L × 4L at resolution L)
// says how much of the window was there. Nodes inside the body are included: the immersed
// boundary keeps fluid inside the body, moving with it.
//
// Lattice input: ux, uy [lu/ts] of one domain, node (i, j) at index j·nx + i and at lattice
// position (i, j) [lu]; the snout position in the same lattice coordinates. SI conversion
// through io::Units (velocity_to_si, and 1/ts -> 1/s by dt_s).
//
// Example:
//   fsi::WakeFrame f{snout_x_lu, snout_y_lu, heading_rad};
//   fsi::WakeMetrics w = fsi::wake_metrics(ux, uy, nx, ny, f, fsi::WakeWindow{}, units);
//   // w.wke_m2_s2, w.enstrophy_1_s2, w.aatv_pos_1_s, w.aatv_neg_1_s
#pragma once

#include <cstddef>

#include "io/units.h"
#include "kernels/wake_sums.h"

namespace fsi {

struct WakeWindow {  // in body lengths, fish frame
  double x_min_l = -1.0, x_max_l = 5.0;
  double y_min_l = -2.0, y_max_l = 2.0;
};

struct WakeFrame {
  double snout_x_lu = 0.0;   // snout, lattice coordinates [lu]
  double snout_y_lu = 0.0;
  double heading_rad = 3.14159265358979323846;  // tail -> snout, counter-clockwise from +x
};

struct WakeMetrics {
  double wke_m2_s2 = 0.0;
  double enstrophy_1_s2 = 0.0;
  double aatv_pos_1_s = 0.0;
  double aatv_neg_1_s = 0.0;
  std::size_t n_nodes = 0;   // nodes that counted
  double coverage = 0.0;     // n_nodes / nominal window nodes
};

// ω [1/ts] at every node, index j·nx + i: central differences inside, one-sided first-order
// differences on the domain edges (for pictures; the wake metrics use interior nodes only).
void vorticity_lattice(const float* ux, const float* uy, int nx, int ny, float* omega_1_ts);

WakeMetrics wake_metrics(const float* ux_lu_ts, const float* uy_lu_ts, int nx, int ny,
                         const WakeFrame& frame, const WakeWindow& window, const io::Units& units);

// the two halves of wake_metrics, for a field that stays on the device (ibm::FluidBatch::
// wake_row_sums runs lbm::WakeRowSums there): the window's geometry in the node coordinates of a
// field of nx × ny nodes (the frame's snout given in the same coordinates), and the metrics
// from the per-row sums (n_rows × lbm::kWakeSums doubles), added in row order
lbm::WakeGeometry wake_geometry(const WakeFrame& frame, const WakeWindow& window, int nx, int ny, double resolution_lu);
WakeMetrics wake_metrics_from_rows(const double* rows, int n_rows, const WakeWindow& window, const io::Units& units);

}  // namespace fsi
