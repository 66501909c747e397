// Multibody dynamics of the trout (ODE): pose conventions, conservation laws, small-amplitude
// natural frequencies against an independent eigen-analysis, muscle action, loads, batches.
#include "body/trout.h"
#include "body/linear_modes.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>

using body::Vec2;

namespace {

const double kPi = M_PI;

body::Model model_without_damping() {
  body::Model m;
  m.damping_time_s = 0.0;
  return m;
}

double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }

// mean period of x(t) from its upward zero crossings (linear interpolation)
double period_from_crossings(const std::vector<double>& x, double dt) {
  std::vector<double> up;
  for (std::size_t i = 1; i < x.size(); ++i)
    if (x[i - 1] < 0.0 && x[i] >= 0.0) up.push_back((i - 1 + x[i - 1] / (x[i - 1] - x[i])) * dt);
  if (up.size() < 2) return -1.0;
  return (up.back() - up.front()) / (up.size() - 1);
}

}  // namespace

TEST(Trout, InitialPoseIsStraightWithSnoutAndHeading) {
  const body::Model m;
  body::Trout fish(m, {{1.0, 0.25}, kPi});
  EXPECT_NEAR(fish.snout_position().x, 1.0, 1e-12);
  EXPECT_NEAR(fish.snout_position().y, 0.25, 1e-12);
  // heading −x: the tail lies at +x, the right side at +y (right = heading × ẑ)
  EXPECT_NEAR(fish.tail_tip_position().x, 1.1, 1e-12);
  EXPECT_NEAR(fish.tail_tip_position().y, 0.25, 1e-12);
  EXPECT_NEAR(fish.heading_rad(), kPi, 1e-12);
  EXPECT_NEAR(fish.heading_vector().x, -1.0, 1e-12);
  const double w = fish.anatomy().half_width_m(0.05);
  EXPECT_NEAR(fish.point_position(0.05, +1.0).y, 0.25 + w, 1e-12);
  EXPECT_NEAR(fish.point_position(0.05, -1.0).y, 0.25 - w, 1e-12);
  EXPECT_NEAR(fish.point_position(0.05, 0.5).x, 1.05, 1e-12);
  for (double th : fish.joint_angles_rad()) EXPECT_NEAR(th, 0.0, 1e-12);
  EXPECT_NEAR(fish.com_position().y, 0.25, 1e-12);
  EXPECT_EQ(fish.substeps(1e-3), 10);
}

TEST(Trout, MomentumConservedWithoutExternalForce) {
  const body::Model m;
  body::InitialPose pose{{0.0, 0.0}, 0.3, {}};
  for (int j = 0; j < body::kJoints; ++j) pose.joint_angle_rad[j] = 0.08 * std::sin(0.7 * j);
  body::Trout fish(m, pose);
  fish.set_rigid_velocity({0.05, -0.02}, 1.5);
  const Vec2 p0 = fish.linear_momentum();
  const double h0 = fish.angular_momentum();
  const double p_scale = fish.anatomy().mass_kg * 0.05;
  const auto pattern = muscle::parse_mode("60-41-220");
  double max_dp = 0.0, max_dh = 0.0;
  body::Excitation u{};
  for (int n = 0; n < 300; ++n) {
    pattern.excitations(n, u.data());
    fish.step(1e-3, u);
    const Vec2 p = fish.linear_momentum();
    max_dp = std::max(max_dp, std::hypot(p.x - p0.x, p.y - p0.y));
    max_dh = std::max(max_dh, std::abs(fish.angular_momentum() - h0));
  }
  std::printf("momentum drift over 0.3 s with muscles active: |dP|/P = %.2e, |dH|/H = %.2e\n", max_dp / p_scale,
              max_dh / std::abs(h0));
  EXPECT_GT(fish.work_active_j(), 0.0);  // the muscles did work meanwhile
  // linear momentum: exact up to round-off; angular momentum: leaks through the joint separation
  // that ERP corrects (see body::Model::erp), second order in the sub-step
  EXPECT_LT(max_dp / p_scale, 1e-12);
  EXPECT_LT(max_dh / std::abs(h0), 1e-4);
}

TEST(Trout, AngularMomentumLeakFallsWithTimeStepSquared) {
  auto leak = [](double substep) {
    body::Model m;
    m.max_substep_s = substep;
    body::InitialPose pose{{0.0, 0.0}, 0.3, {}};
    for (int j = 0; j < body::kJoints; ++j) pose.joint_angle_rad[j] = 0.08 * std::sin(0.7 * j);
    body::Trout fish(m, pose);
    fish.set_rigid_velocity({0.05, -0.02}, 1.5);
    const double h0 = fish.angular_momentum();
    const auto pattern = muscle::parse_mode("60-41-220");
    body::Excitation u{};
    double max_dh = 0.0;
    for (int n = 0; n < 200; ++n) {
      pattern.excitations(n, u.data());
      fish.step(1e-3, u);
      max_dh = std::max(max_dh, std::abs(fish.angular_momentum() - h0));
    }
    return max_dh / std::abs(h0);
  };
  const double coarse = leak(1e-4), fine = leak(5e-5);
  std::printf("angular momentum leak over 0.2 s: %.2e (h = 0.1 ms), %.2e (h = 50 us), ratio %.2f\n", coarse, fine,
              coarse / fine);
  EXPECT_GT(coarse / fine, 3.0);
}

TEST(Trout, EnergyConservedWithoutDampingAndErrorFallsWithTimeStep) {
  // passive chain released from a bent pose: kinetic + elastic energy is constant up to the
  // first-order error of the semi-implicit Euler stepper
  auto max_energy_error = [](double substep) {
    body::Model m = model_without_damping();
    m.max_substep_s = substep;
    body::InitialPose pose;
    for (int j = 0; j < body::kJoints; ++j) pose.joint_angle_rad[j] = 0.1;
    body::Trout fish(m, pose);
    const double e0 = fish.kinetic_energy_j() + fish.potential_energy_j();
    double err = 0.0;
    for (int n = 0; n < 200; ++n) {
      fish.step(1e-3, body::Excitation{});
      err = std::max(err, std::abs(fish.kinetic_energy_j() + fish.potential_energy_j() - e0));
    }
    return err / e0;
  };
  const double coarse = max_energy_error(1e-4), fine = max_energy_error(2.5e-5);
  std::printf("max relative energy error over 0.2 s: %.3e (h = 0.1 ms), %.3e (h = 25 us), ratio %.2f\n", coarse,
              fine, coarse / fine);
  EXPECT_LT(coarse, 2e-2);
  EXPECT_LT(fine, coarse / 2.5);  // first order: ×4 for a 4× smaller step
}

TEST(Trout, NaturalFrequenciesMatchLinearisedEigenAnalysis) {
  // the ODE chain, released in a mode shape at small amplitude, oscillates at the frequency of the
  // eigen-analysis of the linearised mass and stiffness matrices (body/linear_modes.h: an
  // independent planar chain, Eigen's GeneralizedSelfAdjointEigenSolver)
  const body::Model m = model_without_damping();
  const auto modes = body::linear_modes(body::Anatomy::build(m));
  // three rigid-body modes at zero frequency
  for (int i = 0; i < 3; ++i) EXPECT_LT(modes.omega_rad_s[i], 1e-3 * modes.omega_rad_s[3]);
  for (int mode = 3; mode < 6; ++mode) {
    const double omega = modes.omega_rad_s[mode];
    const body::ChainVector v = modes.shapes.col(mode);
    // start in the mode shape (joint part only: the rigid part is a zero-frequency offset)
    int jmax = 0;
    for (int j = 1; j < body::kJoints; ++j)
      if (std::abs(v[3 + j]) > std::abs(v[3 + jmax])) jmax = j;
    body::InitialPose pose;
    for (int j = 0; j < body::kJoints; ++j) pose.joint_angle_rad[j] = 1e-3 * v[3 + j] / std::abs(v[3 + jmax]);
    body::Trout fish(m, pose);
    const double period = 2 * kPi / omega;
    const double dt = std::min(1e-3, period / 200);
    std::vector<double> th;
    const int steps = static_cast<int>(4.2 * period / dt);
    for (int n = 0; n < steps; ++n) {
      fish.step(dt, body::Excitation{});
      th.push_back(fish.joint_angles_rad()[jmax]);
    }
    const double measured = 2 * kPi / period_from_crossings(th, dt);
    std::printf("mode %d: eigen-analysis %.3f rad/s (%.3f Hz), ODE chain %.3f rad/s, error %.3f %%\n", mode - 2, omega,
                omega / (2 * kPi), measured, 100 * (measured - omega) / omega);
    EXPECT_NEAR(measured, omega, 5e-3 * omega) << "mode " << mode - 2;
  }
}

TEST(Trout, RightMusclesBendTheBodyToTheRight) {
  // "right" w.r.t. the heading: looking along the swimming direction, dorsal up (heading × ẑ)
  for (double heading : {kPi, 0.0, 1.0}) {
    body::Trout fish(body::Model{}, {{0.0, 0.0}, heading});
    body::Excitation u{};
    for (int i = 0; i < muscle::kMyomeres; ++i) u[muscle::actuator_index(i, muscle::Side::right)] = 1.0;
    for (int n = 0; n < 60; ++n) fish.step(1e-3, u);
    const Vec2 h = fish.heading_vector();
    const Vec2 right{h.y, -h.x};
    const Vec2 tail = fish.tail_tip_position(), snout = fish.snout_position();
    const double lateral = dot({tail.x - snout.x, tail.y - snout.y}, right);
    std::printf("heading %.2f rad: tail tip %.2f mm to the right of the head axis, joint angles", heading, lateral * 1e3);
    for (double th : fish.joint_angles_rad()) std::printf(" %.3f", th);
    std::printf(" rad\n");
    EXPECT_GT(lateral, 0.005);
    // every joint spanned by a muscle bends right (θ > 0); the first joint is not spanned
    for (int j = 1; j < body::kJoints; ++j) EXPECT_GT(fish.joint_angles_rad()[j], 0.0) << "joint " << j;
    // the right muscles shortened and did positive work
    EXPECT_LT(fish.muscles()[0].length_m, fish.anatomy().muscles[0].params.l_opt_m);
    EXPECT_GT(fish.work_active_j(), 0.0);
    EXPECT_GT(fish.muscles()[0].activation, 0.9);
    EXPECT_EQ(fish.muscles()[muscle::actuator_index(0, muscle::Side::left)].activation, 0.0);
  }
}

TEST(Trout, LoadsActAtLinkCentresOfMass) {
  // constant force F per link at the centres of mass: the centre of mass accelerates as
  // ΣF / M exactly, and the angular momentum about it stays zero (no moment about any COM)
  body::Trout fish(body::Model{}, {{0.0, 0.0}, kPi});
  body::LinkLoads loads;
  // each link pushed with m_k · 1 m/s²: ΣF = M · 1 m/s², so v_com = 0.1 m/s after 0.1 s and
  // x_com moves by t²/2 = 5 mm (to first order in h: symplectic Euler adds h·t/2)
  for (int k = 0; k < body::kLinks; ++k) loads.force_n[k] = {fish.anatomy().links[k].mass_kg * 1.0, 0.0};
  const double x0 = fish.com_position().x;
  for (int n = 0; n < 100; ++n) fish.step(1e-3, body::Excitation{}, loads);
  EXPECT_NEAR(fish.com_velocity().x, 0.1, 1e-10);
  EXPECT_NEAR(fish.com_position().x - x0, 0.005, 0.5 * 1e-4 * 0.1 + 1e-12);
  EXPECT_NEAR(fish.angular_momentum_com(), 0.0, 1e-15);
  for (double th : fish.joint_angles_rad()) EXPECT_NEAR(th, 0.0, 1e-9);
  // a torque τ on one link changes the total angular momentum at the rate τ
  body::Trout turn(body::Model{}, {{0.0, 0.0}, kPi});
  body::LinkLoads tl;
  tl.torque_nm[5] = 1e-5;
  for (int n = 0; n < 50; ++n) turn.step(1e-3, body::Excitation{}, tl);
  EXPECT_NEAR(turn.angular_momentum(), 1e-5 * 0.05, 1e-15);
  EXPECT_NEAR(turn.linear_momentum().x, 0.0, 1e-15);
}

TEST(Trout, PointForceBecomesForceAndTorqueAtTheLinkCentre) {
  // a lateral push at the right edge of the tail: linear momentum grows at F, angular momentum
  // about the origin at (point × F), integrated over the motion of the point
  body::Trout fish(body::Model{}, {{0.0, 0.0}, kPi});
  const double s = 0.09;
  double h_expected = 0.0;
  const Vec2 force{0.0, 1e-3};
  for (int n = 0; n < 20; ++n) {
    const Vec2 p = fish.point_position(s, 1.0);
    body::LinkLoads loads;
    body::add_point_force(loads, fish, s, p, force);
    EXPECT_EQ(loads.force_n[fish.anatomy().link_at(s)].y, force.y);
    const double h_before = fish.angular_momentum();
    fish.step(1e-4, body::Excitation{}, loads);
    // over one short step the torque about the origin is p × F (p moves by O(v h))
    h_expected = h_before + 1e-4 * (p.x * force.y - p.y * force.x);
    EXPECT_NEAR(fish.angular_momentum(), h_expected, 1e-3 * std::abs(1e-4 * p.x * force.y)) << n;
  }
  EXPECT_NEAR(fish.linear_momentum().y, 20 * 1e-4 * 1e-3, 1e-15);
}

TEST(Trout, PointVelocityIsTheRateOfPointPosition) {
  body::InitialPose pose{{0.0, 0.0}, kPi, {}};
  body::Trout fish(body::Model{}, pose);
  const auto pattern = muscle::parse_mode("60-41-220");
  body::Excitation u{};
  for (int n = 0; n < 80; ++n) {
    pattern.excitations(n, u.data());
    fish.step(1e-3, u);
  }
  // midpoint rule over one small step: (x(t+h) − x(t)) / h ≈ (v(t) + v(t+h)) / 2
  body::Trout& f = fish;
  const double h = 1e-5;
  for (double s : {0.0, 0.02, 0.045, 0.07, 0.1}) {
    for (double side : {-1.0, 0.0, 1.0}) {
      const Vec2 x0 = f.point_position(s, side), v0 = f.point_velocity(s, side);
      f.step(h, u);
      const Vec2 x1 = f.point_position(s, side), v1 = f.point_velocity(s, side);
      const double vx = 0.5 * (v0.x + v1.x), vy = 0.5 * (v0.y + v1.y);
      EXPECT_NEAR((x1.x - x0.x) / h, vx, 1e-3 * (std::hypot(vx, vy) + 1e-3)) << s << " " << side;
      EXPECT_NEAR((x1.y - x0.y) / h, vy, 1e-3 * (std::hypot(vx, vy) + 1e-3)) << s << " " << side;
    }
  }
}

TEST(Trout, DeformationKineticEnergyVanishesForRigidMotion) {
  body::Trout fish(body::Model{}, {{0.0, 0.0}, 0.4});
  fish.set_rigid_velocity({0.1, 0.03}, 2.0);
  EXPECT_LT(fish.deformation_kinetic_energy_m3_s2(), 1e-24);
  const Vec2 v = fish.com_velocity();
  EXPECT_NEAR(v.x, 0.1, 1e-14);
  EXPECT_NEAR(fish.kinetic_energy_j(),
              0.5 * fish.anatomy().mass_kg * (0.01 + 0.0009) + 0.5 * fish.inertia_com() * 4.0, 1e-15);
  // bending motion has deformation energy
  body::Excitation u{};
  u[0] = u[1] = 1.0;
  for (int n = 0; n < 20; ++n) fish.step(1e-3, u);
  EXPECT_GT(fish.deformation_kinetic_energy_m3_s2(), 1e-12);
  EXPECT_GT(fish.deformation_kinetic_energy_j(), 0.0);
  EXPECT_LT(fish.deformation_kinetic_energy_j(), fish.kinetic_energy_j());
}

TEST(Trout, PrescribedKinematicsFollowsTheProgram) {
  // a travelling wave of joint angles; the body stays free to translate and rotate
  const double f = 2.0;
  auto program = [f](double t, std::array<double, body::kJoints>& th) {
    const double ramp = std::min(1.0, t / 0.25);
    for (int j = 0; j < body::kJoints; ++j) th[j] = ramp * 0.05 * (0.3 + 0.07 * j) * std::sin(2 * kPi * f * t - 0.6 * j);
  };
  body::Trout fish(body::Model{}, {{0.0, 0.0}, kPi});
  fish.set_joint_program(program);
  ASSERT_TRUE(fish.prescribed());
  double max_err = 0.0, max_p = 0.0, max_h = 0.0;
  for (int n = 1; n <= 500; ++n) {
    fish.step(1e-3, body::Excitation{});
    std::array<double, body::kJoints> target{};
    program(fish.time_s(), target);
    const auto th = fish.joint_angles_rad();
    for (int j = 0; j < body::kJoints; ++j) max_err = std::max(max_err, std::abs(th[j] - target[j]));
    const Vec2 p = fish.linear_momentum();
    max_p = std::max(max_p, std::hypot(p.x, p.y));
    max_h = std::max(max_h, std::abs(fish.angular_momentum()));
  }
  std::printf("prescribed wave: max joint-angle error %.2e rad, max |P| %.2e kg m/s, max |H| %.2e\n", max_err, max_p,
              max_h);
  EXPECT_LT(max_err, 1e-6);
  // the servos are internal: no net momentum appears, yet the body recoils (moves)
  EXPECT_LT(max_p, 1e-12);
  EXPECT_LT(max_h, 1e-14);
  EXPECT_GT(std::abs(fish.link(0).angular_velocity_rad_s), 1e-3);
  fish.clear_joint_program();
  EXPECT_FALSE(fish.prescribed());
}

TEST(Trout, BatchStepsInParallelLikeSerially) {
  const int n = 4;
  std::vector<std::unique_ptr<body::Trout>> par, ser;
  const char* modes[n] = {"60-41-220", "139-1-90", "1-1-250", "120-100-180"};
  for (int i = 0; i < n; ++i) {
    par.push_back(std::make_unique<body::Trout>(body::Model{}, body::InitialPose{{0.0, 0.01 * i}, kPi, {}}));
    ser.push_back(std::make_unique<body::Trout>(body::Model{}, body::InitialPose{{0.0, 0.01 * i}, kPi, {}}));
  }
  std::vector<body::Trout*> ptrs;
  for (auto& p : par) ptrs.push_back(p.get());
  omp_set_num_threads(4);
  std::vector<body::Excitation> u(n);
  std::vector<body::LinkLoads> loads(n);
  for (int step = 0; step < 100; ++step) {
    for (int i = 0; i < n; ++i) {
      muscle::parse_mode(modes[i]).excitations(step, u[i].data());
      loads[i].force_n[3] = {1e-4 * i, -2e-4};
    }
    body::step_all(ptrs, 1e-3, u, loads);
    for (int i = 0; i < n; ++i) ser[i]->step(1e-3, u[i], loads[i]);
  }
  for (int i = 0; i < n; ++i) EXPECT_EQ(par[i]->state_vector(), ser[i]->state_vector()) << "trout " << i;
  // the four really differ
  EXPECT_NE(par[0]->state_vector(), par[1]->state_vector());
}

// The strongly coupled scheme steps a body several times from one saved state: a restored
// snapshot must step like the state it was taken from, muscles and prescribed joints too. Not
// bitwise: ODE renormalises a quaternion that is set, which may move its last bit.
TEST(Trout, RestoredSnapshotStepsLikeTheOriginal) {
  for (bool prescribed : {false, true}) {
    body::Trout a(body::Model{}, body::InitialPose{{0.0, 0.0}, kPi, {}});
    if (prescribed)
      a.set_joint_program([](double t, std::array<double, body::kJoints>& q) {
        for (int j = 0; j < body::kJoints; ++j) q[j] = 0.05 * std::sin(2.0 * kPi * (2.0 * t - 0.1 * j));
      });
    const muscle::ActivationParams mode = muscle::parse_mode("60-41-220");
    body::Excitation u{};
    body::LinkLoads loads{}, wrong{};
    double worst = 0.0;
    for (int step = 0; step < 60; ++step) {
      mode.excitations(step, u.data());
      loads.force_n[5] = {1e-4, -2e-4 * std::cos(0.1 * step)};
      loads.torque_nm[9] = 1e-6 * std::sin(0.2 * step);
      wrong.force_n[2] = {3e-3, 1e-3};
      wrong.torque_nm[10] = -4e-5;
      const body::Trout::Snapshot s = a.save();
      a.step(1e-3, u, loads);
      const std::vector<double> first = a.state_vector();
      a.restore(s);
      a.step(1e-3, u, loads);
      const std::vector<double> restored = a.state_vector();
      const double w_restored = a.work_active_j();
      a.restore(s);
      a.step(1e-3, u, wrong);  // a guess of the loads, then the same loads again from the same state
      ASSERT_NE(a.state_vector(), restored);
      a.restore(s);
      a.step(1e-3, u, loads);
      // no hidden state: what the guess did is gone, bitwise
      ASSERT_EQ(a.state_vector(), restored) << "step " << step << (prescribed ? " (prescribed)" : "");
      ASSERT_EQ(a.work_active_j(), w_restored);
      // and the restored state is the saved one up to the quaternion's renormalisation
      for (std::size_t i = 0; i < first.size(); ++i) {
        worst = std::max(worst, std::abs(restored[i] - first[i]) / (1.0 + std::abs(first[i])));
        ASSERT_NEAR(restored[i], first[i], 1e-10 * (1.0 + std::abs(first[i])))
            << "component " << i << ", step " << step << (prescribed ? " (prescribed)" : "");
      }
    }
    std::printf("%s: largest relative difference of a restored step %.2e\n", prescribed ? "prescribed" : "muscles", worst);
    EXPECT_GT(std::abs(a.joint_angles_rad()[8]), 1e-4);  // the body did move
  }
}

TEST(Trout, JointDampingDecaysAtKelvinVoigtRate) {
  // without tissue springs C = τ K, so every mode decays as exp(−σ t) with σ = τ ω² / 2 and
  // oscillates at ω_d = ω sqrt(1 − ζ²), ζ = τ ω / 2 (proportionally damped linear system)
  body::Model m;
  m.e_muscle_pa = 0.0;
  const double tau = m.damping_time_s;
  const auto modes = body::linear_modes(body::Anatomy::build(m));
  const double omega = modes.omega_rad_s[3];
  const body::ChainVector v = modes.shapes.col(3);
  int jmax = 0;
  for (int j = 1; j < body::kJoints; ++j)
    if (std::abs(v[3 + j]) > std::abs(v[3 + jmax])) jmax = j;
  body::InitialPose pose;
  for (int j = 0; j < body::kJoints; ++j) pose.joint_angle_rad[j] = 1e-3 * v[3 + j] / std::abs(v[3 + jmax]);
  body::Trout fish(m, pose);
  // peaks of θ over three damped periods
  const double dt = 1e-4;
  std::vector<double> th;
  for (int n = 0; n < 4000; ++n) {
    fish.step(dt, body::Excitation{});
    th.push_back(fish.joint_angles_rad()[jmax]);
  }
  std::vector<std::pair<double, double>> peaks;  // (time, value) of local maxima of θ
  for (std::size_t i = 1; i + 1 < th.size(); ++i)
    if (th[i] > th[i - 1] && th[i] >= th[i + 1] && th[i] > 0) peaks.push_back({(i + 1) * dt, th[i]});
  ASSERT_GE(peaks.size(), 2u);
  const double sigma = std::log(peaks[0].second / peaks[1].second) / (peaks[1].first - peaks[0].first);
  const double zeta = tau * omega / 2;
  const double omega_d = 2 * kPi / (peaks[1].first - peaks[0].first);
  std::printf("mode 1: ω = %.2f rad/s, ζ = %.3f; decay rate %.2f 1/s (theory %.2f), ω_d %.2f (theory %.2f)\n", omega,
              zeta, sigma, tau * omega * omega / 2, omega_d, omega * std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(sigma, tau * omega * omega / 2, 0.02 * tau * omega * omega / 2);
  EXPECT_NEAR(omega_d, omega * std::sqrt(1 - zeta * zeta), 0.01 * omega);
}

TEST(Trout, MuscleDrivenMotionConvergesWithSubstep) {
  // fully active muscles are stiff dampers (FV slope); the linearly implicit treatment converges
  // at first order as the sub-step shrinks
  auto tail_lateral = [](double substep) {
    body::Model m;
    m.max_substep_s = substep;
    body::Trout fish(m, {{0.0, 0.0}, kPi});
    body::Excitation u{};
    for (int i = 0; i < muscle::kMyomeres; ++i) u[muscle::actuator_index(i, muscle::Side::right)] = 1.0;
    for (int n = 0; n < 40; ++n) fish.step(1e-3, u);
    return fish.tail_tip_position().y;
  };
  const double y1 = tail_lateral(1e-4), y2 = tail_lateral(5e-5), y3 = tail_lateral(2.5e-5);
  std::printf("tail tip after 40 ms of right-side contraction: %.5f, %.5f, %.5f mm (h = 100, 50, 25 us)\n", y1 * 1e3,
              y2 * 1e3, y3 * 1e3);
  EXPECT_LT(std::abs(y2 - y3), 0.7 * std::abs(y1 - y2));
  EXPECT_LT(std::abs(y1 - y3), 0.02 * std::abs(y3));
}
