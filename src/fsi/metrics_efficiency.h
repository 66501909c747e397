// Work, power, cost of transport and Froude efficiency of an episode (SPEC §6).
//
// Muscular side (SPEC §4): W_active = ∫ Σ_muscles |f_active·V_muscle| dt, integrated here from
// per-step samples of the active power P_k = Σ |f_active·V| [W] by the rectangle rule
// (each sample stands for its step dt_s). Mean active power = W_active / duration;
// cost of transport CoT = W_active / (M·d) [J/(kg·m)] with M the body mass and d the net
// forward distance (NaN when d <= 0: the fish did not advance).
//
// Hydrodynamic side, per sample, from the forces of the fluid on the body f_i [N] (per marker
// or per link) and the body velocities u_i [m/s] at the same points:
//   axial force along the initial heading e0:  f_i·e0
//   thrust T  = Σ_i max(f_i·e0, 0),  drag D = Σ_i min(f_i·e0, 0)  (so T + D = net axial force)
//   P_hydro   = −Σ_i f_i·u_i, the power the body delivers to the fluid
// For rigid links the marker sum collapses exactly: with u_j = V + ω ẑ × r_j at the markers j
// of a link, Σ_j f_j·u_j = F·V + T_z ω, F = Σ_j f_j and T_z = Σ_j (r_j × f_j)_z about the point
// whose velocity V is (the link's centre of mass). So links pass their torques and angular
// velocities too; point samples pass nullptr for both (no rotation term).
// Froude efficiency over the trailing window (last 2 cycles):
//   η = ⟨T⟩·⟨U⟩ / ⟨P_hydro⟩
// with U the forward speed of the centre of mass along e0. This is the useful power of the
// thrust over the total hydrodynamic power; Borazjani & Sotiropoulos (2008, J. Exp. Biol. 211,
// 1541–1558) use this form, with the denominator written as ⟨T⟩U + ⟨P_lateral⟩. For a
// self-propelled body the mean net axial force is ~0, so T must be separated from the drag;
// the local split above is one choice and not unique (Maertens, Triantafyllou & Yue 2015,
// Bioinspir. Biomim. 10, 046013, discuss why), so η depends on the force sampling (markers
// or links) and is comparable between points only with the same sampling. NaN when ⟨P_hydro⟩ <= 0.
//
// Example:
//   double w_j = fsi::active_work_j(power_w, dt_s);
//   fsi::Energetics e = fsi::energetics(w_j, duration_s, mass_kg, speed.forward_distance_m);
//   fsi::FroudeAccumulator fr(1.0);                                  // last 2 cycles
//   fsi::HydroSample h = fsi::hydro_sample(fx, fy, tz, ux, uy, om, n, theta0);  // every step, per link
//   fr.add(t_s, h, u_forward_m_s);
//   double eta = fr.result().froude_efficiency;
#pragma once

#include <cstddef>
#include <vector>

#include "fsi/metrics_window.h"

namespace fsi {

// W = Σ P_k·dt_s [J]
double active_work_j(const std::vector<double>& power_w, double dt_s);

struct Energetics {
  double work_active_j = 0.0;
  double power_active_mean_w = 0.0;        // W / duration
  double cost_of_transport_j_kg_m = 0.0;   // W / (M·d); NaN if d <= 0
};

Energetics energetics(double work_active_j, double duration_s, double body_mass_kg,
                      double forward_distance_m);

struct HydroSample {
  double thrust_n = 0.0;       // Σ max(f·e0, 0)
  double drag_n = 0.0;         // Σ min(f·e0, 0) (<= 0)
  double power_hydro_w = 0.0;  // −Σ f·u
};

// one instant: n points or links with fluid-on-body forces fx_n, fy_n [N] and body velocities
// ux, uy [m/s] (lab); for links also the fluid torques tz_nm [N m] about the centre of mass and
// the angular velocities omega [rad/s] (both nullptr for points)
HydroSample hydro_sample(const double* fx_n, const double* fy_n, const double* tz_nm, const double* ux_m_s,
                         const double* uy_m_s, const double* omega_rad_s, std::size_t n,
                         double initial_heading_rad);

struct FroudeResult {
  double thrust_mean_n = 0.0;
  double drag_mean_n = 0.0;
  double u_mean_m_s = 0.0;
  double power_hydro_mean_w = 0.0;
  double froude_efficiency = 0.0;  // ⟨T⟩⟨U⟩/⟨P_hydro⟩, NaN if ⟨P_hydro⟩ <= 0 or no samples
  std::size_t n_samples = 0;
};

// η = ⟨T⟩⟨U⟩/⟨P_hydro⟩ from means that the caller formed
double froude_efficiency(double thrust_mean_n, double u_mean_m_s, double power_hydro_mean_w);

// means over the trailing window of length window_s (samples equally spaced in time)
class FroudeAccumulator {
 public:
  explicit FroudeAccumulator(double window_s);
  void add(double t_s, const HydroSample& h, double u_forward_m_s);
  FroudeResult result() const;

 private:
  struct Sample { HydroSample h; double u_m_s; };
  TrailingWindow<Sample> window_;
};

}  // namespace fsi
