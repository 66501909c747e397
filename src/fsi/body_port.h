// What the coupling needs from one swimming body, in SI units (m, kg, s, N, rad), world frame.
// The trout (body::Trout, through fsi::TroutBody in trout_body.h) implements it; the coupling
// tests also wrap it (HeldTrout in tests/fsi/prescribed_swimmer.cpp, a trout whose centre of mass
// is held). Keeping the coupling behind this port lets it be tested on such modified bodies.
//
// Conventions: an outline point is named by its midline arclength s ∈ [0, L] from the snout and
// its side ∈ [−1, 1] of the local half-width (0: the midline); loads are per link, in the world
// frame, force at the link's centre of mass and torque about it (counter-clockwise positive).
#pragma once

#include <functional>
#include <vector>

namespace fsi {

struct LinkState {
  double x_m = 0.0, y_m = 0.0;        // centre of mass
  double vx_m_s = 0.0, vy_m_s = 0.0;  // its velocity
  double angle_rad = 0.0;             // orientation
  double omega_rad_s = 0.0;           // angular velocity
};

struct LinkLoadsSI {
  std::vector<double> fx_n, fy_n, tz_nm;  // one per link
};

struct MuscleState {
  double excitation = 0.0;  // u ∈ {0, 1}
  double activation = 0.0;  // α ∈ [0, 1]
  double force_n = 0.0;     // total muscle force (active + passive) [N]
};

class BodyPort {
 public:
  virtual ~BodyPort() = default;

  virtual double length_m() const = 0;
  virtual double mass_kg() const = 0;
  virtual int links() const = 0;
  virtual std::vector<double> link_edges_m() const = 0;   // links + 1 arclengths, 0 .. L
  virtual double half_width_m(double s_m) const = 0;       // of the straight body
  virtual double link_mass_kg(int i) const = 0;            // mass of link i [kg]
  virtual double link_inertia_kg_m2(int) const { return 0.0; }  // about its centre of mass [kg m²]

  virtual void outline_point(double s_m, double side, double& x_m, double& y_m, double& u_m_s,
                             double& v_m_s) const = 0;
  // the point (s, side) of the straight body carried rigidly by link i, for any s: where a joint
  // is bent, link i's end and link i + 1's start are two points (outline_point gives the latter)
  virtual void link_point(int i, double s_m, double side, double& x_m, double& y_m, double& u_m_s,
                          double& v_m_s) const = 0;
  virtual LinkState link(int i) const = 0;
  virtual void com(double& x_m, double& y_m, double& vx_m_s, double& vy_m_s) const = 0;
  virtual double heading_rad() const = 0;   // direction tail → snout, counter-clockwise from +x

  virtual int joints() const { return 0; }
  virtual double joint_angle_rad(int) const { return 0.0; }
  virtual int muscles() const { return 0; }
  virtual MuscleState muscle(int) const { return {}; }
  // the arclengths of muscle k's origin and insertion on the straight body [m]; false if unknown
  virtual bool muscle_span_m(int /*k*/, double& /*s_origin_m*/, double& /*s_insertion_m*/) const { return false; }
  // Σ |f_active · V| over the muscles during the last step [W] (SPEC §4)
  virtual double active_power_w() const { return 0.0; }

  // prescribed-kinematics mode: from now on the joint angles follow angles(t_s, out) exactly
  // (out: joints() values [rad]); the body stays free to translate and rotate
  virtual bool supports_prescribed() const { return false; }
  virtual void prescribe(std::function<void(double t_s, double* angle_rad)> /*angles*/) {}

  // advance by dt_s with the muscle excitation (muscles() values) and the fluid loads
  virtual void step(double dt_s, const double* excitation, const LinkLoadsSI& loads) = 0;

  // one saved copy of the dynamic state, for the sub-iterations of the strongly coupled scheme
  // (EpisodeConfig::coupling = implicit): step() after restore_state() must give what the first
  // step() from the saved state gave for the same loads, up to round-off
  virtual bool supports_state() const { return false; }
  virtual void save_state() {}
  virtual void restore_state() {}
  // extra mass [kg] and moment of inertia [kg m²] integrated with each link (links() values each;
  // the body's own mass and queries unchanged); false if the body cannot
  virtual bool set_extra_inertia(const std::vector<double>& /*mass_kg*/, const std::vector<double>& /*inertia_kg_m2*/) {
    return false;
  }
};

}  // namespace fsi
