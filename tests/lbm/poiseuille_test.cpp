// Plane Poiseuille flow between half-way bounce-back walls, body-force and pressure driven.
//
// Reference (e.g. White, Viscous Fluid Flow, 3rd ed., §3-3.2; Krüger et al. 2017, §4.3.1 and
// §5.3.5): between walls at y = -1/2 and y = H - 1/2 (half a node outside the first and last
// fluid node, where half-way bounce-back puts them),
//   u(y) = G / (2 rho nu) (y + 1/2)(H - 1/2 - y),
// with G the body force density. Pressure driven (Zou-He pressure edges, the density imposed on
// the first and last column, length nx - 1): the lattice fluid is weakly compressible with a
// constant kinematic viscosity (mu = rho nu); without inertia (u_x depends on y only through the
// parabola, the flow is unidirectional) the x-momentum balance cs^2 d(rho)/dx = rho nu u'' and
// constant mass flux give a linear density rho(x) = rho_in + (rho_out - rho_in) x/(nx - 1) and
//   u(x, y) = G / (2 rho(x) nu) (y + 1/2)(H - 1/2 - y),  G = cs^2 (rho_in - rho_out)/(nx - 1);
// the neglected inertia d(rho u^2)/dx is O(Ma^2) relative, which also vanishes as O(dx^2).
//
// Diffusive scaling (dx ~ 1/H, dt ~ dx^2): tau is fixed, the lattice velocity scales as 1/H,
// G as 1/H^3. A second-order scheme then has error ~ 1/H^2.
#include <gtest/gtest.h>

#include <cstdio>

#include "lbm_test_util.h"

namespace {

using namespace lbm;
using namespace lbm::test;

constexpr double kUmax8 = 0.04;  // centre-line velocity at H = 8 [lu/ts]; scaled as 8/H

struct Case {
  Collision collision;
  double tau;
  float s_q;          // < 0: the default (Lambda = 3/16)
  float s_e = 1.64f;  // energy and energy-square rates (MRT)
};

// relative L2 error of the steady body-force driven channel of height H
double body_force_error(const Case& c, int h) {
  DomainConfig d = box(3, h, c.tau, c.collision);
  d.mrt.s_q = c.s_q;
  set_edges(d, edge_periodic, edge_periodic, edge_wall, edge_wall);
  const double nu = d.viscosity_lu();
  const double umax = kUmax8 * 8.0 / h;
  const double g = 8.0 * nu * umax / (static_cast<double>(h) * h);
  d.force_x = static_cast<float>(g);
  CpuLattice lat(BatchConfig{{d}});
  // the slowest transient decays as exp(-nu (pi/H)^2 t): 3 H^2/nu steps leave 1e-13 of it
  lat.step(static_cast<int>(3.0 * h * h / nu));
  return rel_l2(column_ux(lat.macroscopic(0), 1), poiseuille_profile(h, g, nu));
}

// relative L2 error of the steady pressure-driven channel of height H, H nodes long, at mid-length
double pressure_error(const Case& c, int h) {
  const int nx = h;
  DomainConfig d = box(nx, h, c.tau, c.collision);
  d.mrt.s_q = c.s_q;
  d.mrt.s_e = d.mrt.s_eps = c.s_e;
  set_edges(d, edge_pressure, edge_pressure, edge_wall, edge_wall);
  const double nu = d.viscosity_lu();
  const double umax = kUmax8 * 8.0 / h;
  const double g = 8.0 * nu * umax / (static_cast<double>(h) * h);
  const double drho = g * (nx - 1) / lbm::cs2;
  const double rho_in = 1.0 + 0.5 * drho, rho_out = 1.0 - 0.5 * drho;
  d.edges[edge_left].rho = static_cast<float>(rho_in);
  d.edges[edge_right].rho = static_cast<float>(rho_out);
  CpuLattice lat(BatchConfig{{d}});
  // acoustic waves between the pressure edges decay more slowly than the shear transient
  lat.step(static_cast<int>(5.0 * h * h / nu));
  const int xm = nx / 2;
  const double rho_x = rho_in + (rho_out - rho_in) * xm / (nx - 1.0);
  return rel_l2(column_ux(lat.macroscopic(0), xm), poiseuille_profile(h, g, nu, rho_x));
}

template <class F>
void expect_second_order(const char* name, F error) {
  SerialOmp serial;
  const int hs[3] = {8, 16, 32};
  double e[3];
  for (int i = 0; i < 3; ++i) e[i] = error(hs[i]);
  const double p1 = order(e[0], e[1], hs[0], hs[1]), p2 = order(e[1], e[2], hs[1], hs[2]);
  std::printf("%s: L2 error H=8 %.3e, H=16 %.3e, H=32 %.3e; order %.2f, %.2f\n", name, e[0], e[1], e[2], p1, p2);
  EXPECT_LT(e[2], 2e-3) << name;
  EXPECT_GT(p1, 1.8) << name;
  EXPECT_GT(p2, 1.8) << name;
}

// BGK at tau = 0.8; MRT with the rates of Lallemand & Luo (2000), §IV (s_e 1.64, s_eps 1.54,
// s_q 1.9): neither puts the wall exactly half-way, so the error is the O(dx^2) wall slip.
const Case kBgk{Collision::bgk, 0.8, -1.0f};
const Case kMrt{Collision::mrt, 0.8, 1.9f};
// Pressure driven, MRT: the Zou-He pressure edge is second order when the energy modes relax at
// the shear rate (s_e = s_eps = 1/tau; s_q = 1.9 as above). With Lallemand & Luo's s_e = 1.64,
// s_eps = 1.54 it is first order: the imposed pressure drop acts over nx - 1 + ~0.25 nodes
// (measured: 3.2 %, 1.7 %, 0.83 % at H = 8, 16, 32 with the default s_q). Known limitation,
// see README "Fluid solver".
const Case kMrtPressure{Collision::mrt, 0.8, 1.9f, 1.25f};

}  // namespace

TEST(Poiseuille, BodyForceBgkSecondOrderConvergence) {
  expect_second_order("body force BGK", [](int h) { return body_force_error(kBgk, h); });
}

TEST(Poiseuille, BodyForceMrtSecondOrderConvergence) {
  expect_second_order("body force MRT", [](int h) { return body_force_error(kMrt, h); });
}

TEST(Poiseuille, PressureBgkSecondOrderConvergence) {
  expect_second_order("pressure BGK", [](int h) { return pressure_error(kBgk, h); });
}

TEST(Poiseuille, PressureMrtSecondOrderConvergence) {
  expect_second_order("pressure MRT", [](int h) { return pressure_error(kMrtPressure, h); });
}

// With the default s_q, Lambda = (1/s_nu - 1/2)(1/s_q - 1/2) = 3/16 and half-way bounce-back
// reproduces the parabola exactly (Ginzburg & d'Humières 2003, Phys. Rev. E 68, 066614), so even
// H = 8 is exact to single-precision round-off, for any tau.
TEST(Poiseuille, MrtDefaultRatesMakeBounceBackExact) {
  SerialOmp serial;
  for (double tau : {0.6, 0.8, 1.5}) {
    const double e = body_force_error(Case{Collision::mrt, tau, -1.0f}, 8);
    std::printf("body force MRT default rates, tau %.1f, H=8: L2 error %.2e\n", tau, e);
    EXPECT_LT(e, 5e-5) << "tau " << tau;
  }
}
