// One digital trout: the 11-link planar multibody body (Open Dynamics Engine) with its 10
// spring–damper hinges and 14 Hill muscles (SPEC §3–4). SI units throughout (m, kg, s, N).
//
// Dynamics: 11 rigid bodies; the head carries a Plane2D joint (z = 0, rotation about z only) and
// every other link hangs from its front neighbour by a hinge with axis z, so the chain has
// exactly 3 rigid-body + 10 joint DOF with no redundant constraints. After each sub-step every
// body is projected back onto the plane (z, v_z, tilt and ω_x, ω_y reset), which removes the
// round-off drift that a plane constraint without position feedback would accumulate.
// A lattice step of dt is split into n = ceil(dt / model.max_substep_s) equal sub-steps of
// ODE's dWorldStep (semi-implicit Euler, direct constraint solver). Within one call, excitation
// and external loads are held constant; joint spring torques, muscle forces and activations are
// re-evaluated at every sub-step. Stiff velocity terms are implicit: the joint dampers are the
// hinges' motors with CFM = 1/c, and each muscle's FV damping ∂f/∂v is a DBall row between its
// attachments with ERP = 0, CFM = 1/(∂f/∂v) (ODE solves J v' = −CFM λ, i.e. λ = −c J v').
// Springs stay explicit (symplectic Euler: energy error bounded, first order in h).
//
// Angles: a link's angle φ is that of its local x axis (tailward) from world x, counter-
// clockwise. Joint angle θ_j = φ_{j+1} − φ_j; θ > 0 bends the body to the RIGHT (the rear link
// turns toward the fish's right side, see body/anatomy.h). Heading = φ_head + π (the snout
// direction), unwrapped continuously over time.
//
// Example:
//   body::Trout fish(body::Model{}, {{1.0, 0.25}, M_PI});   // snout at (1, 0.25) m, heading −x
//   body::Excitation u{};  u[0] = 1.0;                       // right myomere 0 on
//   body::LinkLoads loads{};                                  // the fluid's, from the coupling
//   for (int n = 0; n < 500; ++n) fish.step(1e-3, u, loads);
//   body::Vec2 p = fish.point_position(0.05, +1.0);           // right edge at mid-body
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <vector>

#include "body/anatomy.h"
#include "body/model.h"

namespace body {

// The fluid's load on each link for one step: a force [N] in the world frame applied AT THE
// LINK'S CENTRE OF MASS, and a torque [N·m] about +z (counter-clockwise). Held constant over the
// sub-steps of the call; not kept for the next call.
struct LinkLoads {
  std::array<Vec2, kLinks> force_n{};
  std::array<double, kLinks> torque_nm{};
};

// Neural excitation u ∈ [0, 1] of the 14 actuators, index muscle::actuator_index (right 0..6,
// left 7..13); muscle::ActivationParams::excitations() fills it from the activation pattern.
using Excitation = std::array<double, muscle::kActuators>;

struct InitialPose {
  Vec2 snout_m{0.0, 0.0};
  double heading_rad = M_PI;                    // snout direction; SPEC §6 starts heading −x
  std::array<double, kJoints> joint_angle_rad{};  // straight by default
};

struct LinkState {
  Vec2 position_m;        // centre of mass
  double angle_rad = 0;   // of the local x (tailward) axis, wrapped to (−π, π]
  Vec2 velocity_m_s;
  double angular_velocity_rad_s = 0;
};

struct MuscleState {
  double excitation = 0;      // u
  double activation = 0;      // α
  double length_m = 0;
  double velocity_m_s = 0;    // lengthening positive
  double force_total_n = 0;   // tension positive
  double force_active_n = 0;  // f0·FL·FV·α
  double power_active_w = 0;  // −f_active · velocity: > 0 while shortening under tension
  double work_active_j = 0;   // ∫ |f_active · velocity| dt since the start (SPEC §4)
};

// Prescribed kinematics: fills the target joint angles [rad] at time t [s].
using JointProgram = std::function<void(double t_s, std::array<double, kJoints>& angle_rad)>;

class Trout {
 public:
  explicit Trout(const Model& model, const InitialPose& pose = {});
  ~Trout();
  Trout(const Trout&) = delete;
  Trout& operator=(const Trout&) = delete;
  Trout(Trout&&) noexcept;
  Trout& operator=(Trout&&) noexcept;

  // Advance by dt_s with the given excitations and the fluid's loads (the one call per lattice
  // step of the coupling). In prescribed mode the excitations are ignored.
  void step(double dt_s, const Excitation& excitation, const LinkLoads& loads);
  void step(double dt_s, const Excitation& excitation) { step(dt_s, excitation, LinkLoads{}); }

  // Prescribed kinematics: from now on the joint angles follow `program` exactly (velocity-level
  // hinge servos of unbounded torque, target reached at the end of every sub-step); the three
  // rigid-body DOF stay free. Spring–damper torques and muscle forces are not applied then.
  void set_joint_program(JointProgram program);
  void clear_joint_program();
  bool prescribed() const;

  // gives every link the velocity of a rigid motion (v_com, ω about the centre of mass)
  void set_rigid_velocity(Vec2 v_com_m_s, double omega_rad_s);

  // ---- queries (all in the world frame, SI) ----
  const Model& model() const;
  const Anatomy& anatomy() const;
  double time_s() const;
  int substeps(double dt_s) const;

  // body point at arclength s [m] and lateral position side ∈ [−1, 1] (+1 right edge of the
  // outline, −1 left edge, 0 midline), on the link that holds s
  Vec2 point_position(double s_m, double side) const;
  Vec2 point_velocity(double s_m, double side) const;
  // the same point (s, side) of the straight body carried rigidly by link k, for any s (e.g. the
  // end of link k at a bent joint, which point_position() takes from the next link)
  Vec2 link_point_position(int k, double s_m, double side) const;
  Vec2 link_point_velocity(int k, double s_m, double side) const;
  LinkState link(int k) const;
  Vec2 snout_position() const { return point_position(0.0, 0.0); }
  Vec2 tail_tip_position() const;
  Vec2 com_position() const;
  Vec2 com_velocity() const;
  double heading_rad() const;       // unwrapped
  Vec2 heading_vector() const;      // unit snout direction of the head link
  std::array<double, kJoints> joint_angles_rad() const;
  std::array<double, kJoints> joint_rates_rad_s() const;

  Vec2 linear_momentum() const;            // Σ m v [kg·m/s]
  double angular_momentum() const;         // about the world origin, z [kg·m²/s]
  double angular_momentum_com() const;     // about the centre of mass, z
  double inertia_com() const;              // about the centre of mass, z [kg·m²]
  double kinetic_energy_j() const;
  double potential_energy_j() const;       // joint springs + muscles' passive elements
  // SPEC §6: DKE = ∫_0^L |u_d|²/2 ds [m³/s²], u_d the midline velocity relative to the rigid
  // motion (V_com + Ω ẑ × (x − x_com), Ω = angular momentum / inertia about the centre of mass)
  double deformation_kinetic_energy_m3_s2() const;
  // the same, weighted by the mass per length: ∫ μ |u_d|²/2 ds [J]
  double deformation_kinetic_energy_j() const;

  const std::array<MuscleState, muscle::kActuators>& muscles() const;
  double work_active_j() const;   // Σ over muscles
  double power_active_w() const;  // Σ −f_active · velocity

  // the full dynamic state (positions, quaternions, velocities, activations, works, time), for
  // checkpoints and equality checks
  std::vector<double> state_vector() const;

  // A copy of the whole dynamic state, to step again from the same state (the sub-iterations of
  // the strongly coupled scheme, docs/COUPLING.md): after restore(s) every step() from s gives
  // bitwise the same state, whatever ran in between; it matches a step() from the original
  // state to round-off (< 2e-11 relative: ODE renormalises the quaternion it is given). The
  // joint program and the model are not part of it. Example:
  //   body::Trout::Snapshot s = fish.save();
  //   fish.step(dt, u, guess);  fish.restore(s);  fish.step(dt, u, better);
  struct Snapshot {
    std::array<std::array<double, 13>, kLinks> links{};  // position 3, quaternion 4, velocity 3, angular velocity 3
    std::array<MuscleState, muscle::kActuators> muscles{};
    double t = 0.0, heading = 0.0;
  };
  Snapshot save() const;
  void restore(const Snapshot& s);

  // Extra inertia integrated with each link: ODE steps link k with mass m_k + extra_mass_kg[k]
  // and moment of inertia I_k + extra_inertia_kg_m2[k] (> 0 in all). The strongly coupled scheme
  // gives the links the fluid's added mass this way and takes the same inertia back out of the
  // loads, so that its sub-iterations converge fast (docs/COUPLING.md); the body's own mass, its
  // momentum and energy queries are unchanged. Zeros restore the body's own inertia.
  void set_extra_inertia(const std::array<double, kLinks>& extra_mass_kg,
                         const std::array<double, kLinks>& extra_inertia_kg_m2);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Adds a force [N] acting at world point `point_m` on the body point of arclength s_m (an IB
// marker's share of the fluid force) to `loads`: to the link holding s, as the same force at
// its centre of mass plus the torque (point − centre of mass) × force. Example:
//   body::LinkLoads loads{};
//   for (marker m) body::add_point_force(loads, fish, m.s_m, m.position_m, m.force_n);
void add_point_force(LinkLoads& loads, const Trout& trout, double s_m, Vec2 point_m, Vec2 force_n);

// Steps a batch of independent trouts in parallel threads (OpenMP; each thread gets its own ODE
// thread data). excitation[i] and loads[i] belong to trouts[i]. Results equal stepping them one
// after the other.
void step_all(const std::vector<Trout*>& trouts, double dt_s, const std::vector<Excitation>& excitation,
              const std::vector<LinkLoads>& loads);

// Must be called once by every thread that uses ODE before its first call; Trout and step_all
// call it themselves. Safe to call repeatedly.
void ensure_ode_thread();

}  // namespace body
