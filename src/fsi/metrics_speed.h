// Speed and course of a swimming episode (SPEC §6): U_mean, U_cruise, lateral drift, heading
// change, Reynolds and Strouhal numbers.
//
// Input is the course of the body's reference point — the episode passes the centre of mass —
// sampled at increasing times, with the body heading (the direction tail -> snout, radians
// counter-clockwise from +x; the default start heading −x is π). "Forward" is the initial
// heading e0 = (cos θ0, sin θ0); "lateral" is the y axis of the fish frame shared by all the
// metrics, y_f = ẑ × x_f with x_f = −e0 tailward: e0 turned −90°, which is the lab +y for the
// default heading −x.
//
//   U_mean     = (p_end − p_0)·e0 / (t_end − t_0)                          [m/s, BL/s]
//   U_cruise   = (p_end − p(t_end − n·T))·ē / (n·T), ē the circular-mean heading over that
//                window, n = cruise_cycles (2) and T the tail-beat period; p(t) linearly
//                interpolated between samples. A whole number of cycles cancels the lateral
//                and axial oscillation of the reference point. If the episode is shorter than
//                n·T the whole episode is used and `cruise_window_s` says so.
//   drift      = (p_end − p_0)·y_f                                         [m, BL]
//   Δheading   = mean of the unwrapped heading over the last tail-beat cycle − θ0; averaging
//                over one cycle removes the yaw oscillation of the stroke; unwrapped, so a
//                full turn reads 2π.
//   Re         = U_cruise·L/ν (the steady-swimming Reynolds number)
//   St         = f·A/U with A the peak-to-peak lateral tail-tip excursion (see
//                metrics_envelope.h: `tail_excursion_pp_m`), f the tail-beat frequency and U =
//                U_cruise (Triantafyllou, Triantafyllou & Grosenbaugh 1993, J. Fluids Struct. 7;
//                Eloy 2012, J. Fluids Struct. 30, use the same peak-to-peak convention).
//
// Example:
//   std::vector<fsi::CourseSample> course;   // one per step: {t_s, x_m, y_m, heading_rad}
//   fsi::SpeedParams p;                        // L = 0.1 m, T = 0.5 s, 2 cycles, ν = 1e-6
//   fsi::SpeedMetrics m = fsi::speed_metrics(course, p);
//   double st = fsi::strouhal(1.0 / p.tail_beat_period_s, envelope.tail_excursion_pp_m, m.u_cruise_m_s);
#pragma once

#include <vector>

namespace fsi {

struct CourseSample {
  double t_s = 0.0;          // time [s]
  double x_m = 0.0;          // reference point (centre of mass), lab frame [m]
  double y_m = 0.0;
  double heading_rad = 0.0;  // body heading, tail -> snout, counter-clockwise from +x [rad]
};

struct SpeedParams {
  double body_length_m = 0.1;       // L [m]
  double tail_beat_period_s = 0.5;  // T = 1 TBC [s]
  double cruise_cycles = 2.0;       // n: U_cruise over the last n cycles
  double nu_m2_s = 1.0e-6;          // kinematic viscosity for Re [m^2/s]
};

struct SpeedMetrics {
  double duration_s = 0.0;          // t_end − t_0
  double forward_distance_m = 0.0;  // (p_end − p_0)·e0
  double u_mean_m_s = 0.0;
  double u_mean_bl_s = 0.0;
  double u_cruise_m_s = 0.0;
  double u_cruise_bl_s = 0.0;
  double cruise_window_s = 0.0;     // n·T, or the whole episode when shorter
  double cruise_heading_rad = 0.0;  // ē: mean (unwrapped) heading over the cruise window, the
                                    // swimming direction of the window's other metrics [rad]
  double lateral_drift_m = 0.0;     // (p_end − p_0)·y_f (+y for the default heading −x)
  double lateral_drift_bl = 0.0;
  double heading_change_rad = 0.0;  // last-cycle mean heading − initial heading (unwrapped),
                                    // positive counter-clockwise
  double re = 0.0;                  // U_cruise·L/ν
};

// Speed and course metrics of a course with at least two samples (throws std::invalid_argument
// otherwise, or if times do not increase).
SpeedMetrics speed_metrics(const std::vector<CourseSample>& course, const SpeedParams& params);

// The forward speed of each whole tail-beat cycle [t0 + kT, t0 + (k+1)T): displacement along the
// circular-mean heading of the cycle over T, the same measure as U_cruise over one cycle. A fish
// that has reached its cruising speed shows the same value in its last cycles; one that is still
// accelerating (or slowing) shows the trend. Needs at least two samples; a trailing part cycle is
// left out.
struct CycleSpeed {
  double t0_s = 0.0, t1_s = 0.0;  // the cycle's window [s]
  double u_m_s = 0.0;             // forward speed over it [m/s]
  double u_bl_s = 0.0;            // [BL/s]
  double heading_rad = 0.0;       // mean heading over it (unwrapped) [rad]
};
std::vector<CycleSpeed> cycle_speeds(const std::vector<CourseSample>& course, const SpeedParams& params);

// The cruising speed a fish that is still accelerating tends to, from its last three cycle speeds
// U1, U2, U3 by Aitken's Δ² extrapolation, U∞ = U3 − (U3 − U2)² / ((U3 − U2) − (U2 − U1)): exact
// when the speed approaches its limit geometrically, U_k = U∞ − c q^k (a first-order lag, as a
// body under thrust minus a drag linear near U∞ does). NaN with fewer than three cycles or when
// the increments do not shrink (|U3 − U2| ≥ |U2 − U1| or a change of sign: no convergence to
// extrapolate).
double extrapolated_cruise_m_s(const std::vector<CycleSpeed>& cycles);

// Re = u·L/ν
double reynolds(double u_m_s, double length_m, double nu_m2_s);

// St = f·A/U; NaN when u_m_s <= 0 (a fish that does not advance has no Strouhal number)
double strouhal(double frequency_hz, double excursion_pp_m, double u_m_s);

}  // namespace fsi
