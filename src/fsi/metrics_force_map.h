// Hydrodynamic force density along the body, f_x(s,t), f_y(s,t), over the last 2 cycles, and
// the time integral of positive lateral force over three body regions (SPEC §6).
//
// Forces are those of the fluid on the body [N] (the negative of the IB force spread, plus the
// coupling's internal-fluid correction), given either per marker (a point at arclength s) or per
// link (spread uniformly over the link's arclength interval [s0, s1]). Components are in the
// swimming frame of the window, x_f = −ē (tailward: positive f_x is drag, −f_x thrust),
// y_f = ẑ × x_f, where ē = (cos θ̄, sin θ̄) and θ̄ is the mean heading over the window that the
// caller gives result() (the episode: SpeedMetrics::cruise_heading_rad, the direction of
// U_cruise). For a fish heading −x (θ̄ = π, the default start) these are the lab x and y axes.
// Samples are kept in the lab frame and turned at result(): a fish that has turned by 40° since
// the start is measured along its own axis, not the start's.
//
//   f(s_b, t)  = (force in bin b) / (bin width)       [N/m], n_bins bins evenly on [0, L]
//   F_y,R(t)   = lateral force on region R (from the raw markers or links, not from the bins)
//   J_R        = ∫ max(F_y,R(t), 0) dt over the window  [N·s]
// regions R = [0, 0.3), [0.3, 0.8), [0.8, 1.0] L. The positive part is taken of the region's
// total lateral force, i.e. the impulse with which the region pushes the body to +y_f.
// Time integral: each sample stands for sample_interval_s (the episode's sampling step), so a
// whole number of cycles sampled every step is integrated exactly for a band-limited force.
//
// Example:
//   fsi::ForceMapParams p; p.sample_interval_s = 1e-3;
//   fsi::ForceMapAccumulator fm(p);
//   fm.add_points(t_s, s_m, fx_n, fy_n, n_markers);      // every step
//   fsi::ForceMapResult r = fm.result(speed.cruise_heading_rad);  // r.fx_n_m[k*n_bins + b], ...
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "fsi/metrics_window.h"

namespace fsi {

struct ForceMapParams {
  double body_length_m = 0.1;          // L [m]
  int n_bins = 20;                     // bins on [0, L]
  double window_s = 1.0;               // last 2 cycles of T = 0.5 s
  double sample_interval_s = 1.0e-3;   // time each sample stands for [s]
  std::array<double, 4> region_edges_l{0.0, 0.3, 0.8, 1.0};  // regions [e0,e1), [e1,e2), [e2,e3]
};

struct ForceMapResult {
  std::vector<double> t_s;             // sample times in the window, n_t
  std::vector<double> s_l;             // bin centres [L], n_bins
  std::vector<double> fx_n_m;          // n_t × n_bins, row-major (time slowest) [N/m]
  std::vector<double> fy_n_m;
  std::array<double, 3> lateral_impulse_pos_n_s{0.0, 0.0, 0.0};  // J_R per region [N·s]
};

class ForceMapAccumulator {
 public:
  explicit ForceMapAccumulator(const ForceMapParams& params);

  // per-marker forces (lab frame) at arclengths s_m
  void add_points(double t_s, const double* s_m, const double* fx_n, const double* fy_n, std::size_t n);
  // per-link forces (lab frame), each spread uniformly over [s0_m, s1_m]
  void add_segments(double t_s, const double* s0_m, const double* s1_m, const double* fx_n,
                    const double* fy_n, std::size_t n);

  // the window's samples in the swimming frame of heading θ̄ [rad] (tail -> snout, counter-clockwise
  // from +x)
  ForceMapResult result(double heading_rad) const;

  const ForceMapParams& params() const { return params_; }

 private:
  struct Sample {
    std::vector<double> fx_n, fy_n;     // force per bin, lab frame [N]
    std::array<double, 3> region_fx_n;  // force per region, lab frame [N]
    std::array<double, 3> region_fy_n;
  };
  ForceMapParams params_;
  TrailingWindow<Sample> window_;
};

}  // namespace fsi
