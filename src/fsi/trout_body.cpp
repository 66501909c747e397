#include "fsi/trout_body.h"

#include "fsi/calibration.h"

#include <algorithm>
#include <stdexcept>

namespace fsi {

body::Model episode_model(const nlohmann::json& overrides, const std::string& source) {
  body::Model m;
  m.f0_n = 0.0;  // f0 = stress · area
  m.muscle_stress_pa = kCalibratedMuscleStressPa;
  if (!overrides.is_null() && !(overrides.is_object() && overrides.empty())) m.apply_overrides(overrides, source);
  return m;
}

TroutBody::TroutBody(const body::Model& model, const Placement& p)
    : trout_(model, body::InitialPose{{p.snout_x_m, p.snout_y_m}, p.heading_rad, {}}) {}

double TroutBody::length_m() const { return trout_.anatomy().length_m; }
double TroutBody::mass_kg() const { return trout_.anatomy().mass_kg; }
double TroutBody::link_mass_kg(int i) const { return trout_.anatomy().links[static_cast<std::size_t>(i)].mass_kg; }

double TroutBody::link_inertia_kg_m2(int i) const {
  return trout_.anatomy().links[static_cast<std::size_t>(i)].inertia_kg_m2;
}

std::vector<double> TroutBody::link_edges_m() const {
  const auto& a = trout_.anatomy();
  std::vector<double> e;
  e.push_back(a.links[0].s0_m);
  for (const auto& l : a.links) e.push_back(l.s1_m);
  return e;
}

double TroutBody::half_width_m(double s_m) const { return trout_.anatomy().half_width_m(s_m); }

void TroutBody::outline_point(double s_m, double side, double& x, double& y, double& u, double& v) const {
  body::Vec2 p = trout_.point_position(s_m, side);
  body::Vec2 w = trout_.point_velocity(s_m, side);
  x = p.x; y = p.y; u = w.x; v = w.y;
}

void TroutBody::link_point(int i, double s_m, double side, double& x, double& y, double& u, double& v) const {
  body::Vec2 p = trout_.link_point_position(i, s_m, side);
  body::Vec2 w = trout_.link_point_velocity(i, s_m, side);
  x = p.x; y = p.y; u = w.x; v = w.y;
}

LinkState TroutBody::link(int i) const {
  body::LinkState l = trout_.link(i);
  return LinkState{l.position_m.x, l.position_m.y, l.velocity_m_s.x, l.velocity_m_s.y, l.angle_rad,
                   l.angular_velocity_rad_s};
}

void TroutBody::com(double& x, double& y, double& vx, double& vy) const {
  body::Vec2 p = trout_.com_position(), v = trout_.com_velocity();
  x = p.x; y = p.y; vx = v.x; vy = v.y;
}

double TroutBody::heading_rad() const { return trout_.heading_rad(); }

double TroutBody::joint_angle_rad(int j) const { return trout_.joint_angles_rad()[static_cast<std::size_t>(j)]; }

MuscleState TroutBody::muscle(int k) const {
  const body::MuscleState& m = trout_.muscles()[static_cast<std::size_t>(k)];
  return MuscleState{m.excitation, m.activation, m.force_total_n};
}

bool TroutBody::muscle_span_m(int k, double& s_origin_m, double& s_insertion_m) const {
  const body::MuscleInfo& m = trout_.anatomy().muscles[static_cast<std::size_t>(k)];
  s_origin_m = m.s_origin_m;
  s_insertion_m = m.s_insertion_m;
  return true;
}

void TroutBody::prescribe(std::function<void(double, double*)> angles) {
  trout_.set_joint_program([angles](double t_s, std::array<double, body::kJoints>& out) { angles(t_s, out.data()); });
}

bool TroutBody::set_extra_inertia(const std::vector<double>& m, const std::vector<double>& i) {
  if (m.size() != body::kLinks || i.size() != body::kLinks)
    throw std::invalid_argument("TroutBody::set_extra_inertia: need one mass and one inertia per link");
  std::array<double, body::kLinks> dm{}, di{};
  std::copy(m.begin(), m.end(), dm.begin());
  std::copy(i.begin(), i.end(), di.begin());
  trout_.set_extra_inertia(dm, di);
  return true;
}

void TroutBody::step(double dt_s, const double* excitation, const LinkLoadsSI& loads) {
  body::ensure_ode_thread();
  body::Excitation u{};
  for (int k = 0; k < muscle::kActuators; ++k) u[static_cast<std::size_t>(k)] = excitation ? excitation[k] : 0.0;
  body::LinkLoads l{};
  for (int i = 0; i < body::kLinks; ++i) {
    const auto k = static_cast<std::size_t>(i);
    l.force_n[k] = body::Vec2{loads.fx_n[k], loads.fy_n[k]};
    l.torque_nm[k] = loads.tz_nm[k];
  }
  const double w0 = trout_.work_active_j();
  trout_.step(dt_s, u, l);
  // W_active is integrated over the ODE sub-steps inside the body; the step's mean power
  power_w_ = (trout_.work_active_j() - w0) / dt_s;
}

}  // namespace fsi
