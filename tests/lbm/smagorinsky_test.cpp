// The Smagorinsky subgrid viscosity of the MRT kernel (kernels/lbm_collision.h, smagorinsky_rate).
//
// 1. One node with a known non-equilibrium stress: populations f = f_eq(rho, u) + f_neq with
//    f_neq,q = w_q Q_q:Pi / (2 cs^4), Q_q = c_q c_q - cs^2 I, carry exactly the stress
//    sum c c f_neq = Pi (the fourth-order isotropy of the D2Q9 weights, Krüger et al. 2017, §3.4).
//    The local relaxation time must satisfy the Smagorinsky closure it was solved from:
//    cs^2 (tau - tau0) = C^2 |S|, |S| = sqrt(2 S:S), S = -Pi / (2 rho cs^2 tau).
// 2. Body-force driven channel with the eddy viscosity: the stress balance
//    (nu0 + C^2 |u'|) u' = -g eta (eta: distance from the centre line, Delta = 1 lu) gives
//    |u'| = (sqrt(nu0^2 + 4 C^2 g |eta|) - nu0) / (2 C^2), integrated from the walls (at y = -1/2
//    and H - 1/2, half-way bounce-back) — a semi-analytic profile (quadrature of a closed form).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "kernels/lbm_collision.h"
#include "lbm_test_util.h"

namespace {

using namespace lbm;
using namespace lbm::test;

TEST(Smagorinsky, LocalRelaxationTimeSolvesTheClosure) {
  const float rho = 1.02f, ux = 0.03f, uy = -0.05f;
  const double pxx = 2.0e-3, pyy = -0.7e-3, pxy = 1.1e-3;  // Pi [lattice units]
  float g[Q];
  for (int q = 0; q < Q; ++q) {
    const double qxx = cx(q) * cx(q) - cs2, qyy = cy(q) * cy(q) - cs2, qxy = cx(q) * cy(q);
    const double neq = weight(q) * (qxx * pxx + qyy * pyy + 2.0 * qxy * pxy) / (2.0 * cs2 * cs2);
    g[q] = equilibrium_shifted(q, rho - 1.0f, ux, uy) + static_cast<float>(neq);
  }
  const double tau0 = 0.505, c = 0.15;
  const double smag_k = 18.0 * std::sqrt(2.0) * c * c;
  const double tau = 1.0 / smagorinsky_rate(g, rho - 1.0f, ux, uy, static_cast<float>(tau0), static_cast<float>(smag_k));
  const double pi_norm = std::sqrt(pxx * pxx + pyy * pyy + 2.0 * pxy * pxy);
  const double strain = std::sqrt(2.0) * pi_norm / (2.0 * rho * cs2 * tau);
  std::printf("tau0 %.4f -> tau %.6f; cs^2 (tau - tau0) = %.6e, C^2 |S| = %.6e\n", tau0, tau,
              cs2 * (tau - tau0), c * c * strain);
  EXPECT_GT(tau, tau0 + 5e-4);
  EXPECT_NEAR(cs2 * (tau - tau0), c * c * strain, 1e-4 * c * c * strain);
  // no stress, no eddy viscosity
  for (int q = 0; q < Q; ++q) g[q] = equilibrium_shifted(q, rho - 1.0f, ux, uy);
  EXPECT_NEAR(1.0 / smagorinsky_rate(g, rho - 1.0f, ux, uy, static_cast<float>(tau0), static_cast<float>(smag_k)),
              tau0, 1e-6);
}

TEST(Smagorinsky, ChannelFollowsTheEddyViscosityProfile) {
  SerialOmp serial;
  const int h = 16;
  const double tau0 = 0.51, c = 0.3, g = 1.0e-5;
  DomainConfig d = box(3, h, tau0, Collision::mrt);
  set_edges(d, edge_periodic, edge_periodic, edge_wall, edge_wall);
  d.force_x = static_cast<float>(g);
  d.smagorinsky_c = c;
  // a fixed energy-flux rate: with the tied default (Lambda = 3/16) s_q = 8(2 - s_nu)/(8 - s_nu)
  // is ~0.05 at tau ~ 0.51 and this channel does not even settle without the subgrid model
  // (MrtGhostModes.TiedEnergyFluxRateNearOneHalfLeavesThemUndamped)
  d.mrt.s_q = 1.9f;
  const double nu0 = d.viscosity_lu();
  // semi-analytic profile: u(y) = int_{-1/2}^{y} |u'(eta(s))| ds on the lower half (symmetric)
  const double centre = 0.5 * (h - 1), c2 = c * c;
  auto slope = [&](double s) { return (std::sqrt(nu0 * nu0 + 4.0 * c2 * g * std::fabs(s - centre)) - nu0) / (2.0 * c2); };
  std::vector<double> ref(h);
  const std::vector<double> laminar = poiseuille_profile(h, g, nu0);
  for (int y = 0; y < h; ++y) {
    const double top = y <= centre ? y : h - 1 - y;  // distance-wise mirror
    const int n = 4000;
    double u = 0.0;
    for (int k = 0; k < n; ++k) u += slope(-0.5 + (k + 0.5) * (top + 0.5) / n) * (top + 0.5) / n;  // midpoint rule
    ref[y] = u;
  }
  CpuLattice lat(BatchConfig{{d}});
  lat.step(static_cast<int>(4.0 * h * h / nu0));
  const std::vector<double> u = column_ux(lat.macroscopic(0), 1);
  const double err = rel_l2(u, ref), dev = rel_l2(laminar, ref);
  std::printf("H %d, tau0 %.2f, C %.2f: u_centre %.5f (semi-analytic %.5f, laminar %.5f); L2 error %.3e, "
              "laminar differs by %.3e\n",
              h, tau0, c, u[h / 2], ref[h / 2], laminar[h / 2], err, dev);
  EXPECT_GT(dev, 0.1);  // the eddy viscosity matters in this case
  EXPECT_LT(err, 0.02);
}

// The reason the episodes fix s_q (fsi::EpisodeConfig::mrt_s_q): the same laminar channel at
// tau = 0.51 (Re = u_max H / nu = 460) with the MRT default s_q (Lambda = 3/16, s_q = 0.053)
// does not settle to the parabola — the energy-flux (ghost) moments are barely relaxed and a
// grid-scale disturbance lives on; with s_q = 1.9 (Lallemand & Luo 2000, §IV) it does.
TEST(MrtGhostModes, TiedEnergyFluxRateNearOneHalfLeavesThemUndamped) {
  SerialOmp serial;
  const int h = 16;
  auto error = [&](float s_q) {
    DomainConfig d = box(3, h, 0.51, Collision::mrt);
    set_edges(d, edge_periodic, edge_periodic, edge_wall, edge_wall);
    d.force_x = 1.0e-5f;
    d.mrt.s_q = s_q;
    const double nu = d.viscosity_lu();
    CpuLattice lat(BatchConfig{{d}});
    lat.step(static_cast<int>(4.0 * h * h / nu));
    return rel_l2(column_ux(lat.macroscopic(0), 1), poiseuille_profile(h, 1.0e-5, nu));
  };
  const double tied = error(-1.0f), fixed = error(1.9f);
  std::printf("tau 0.51 channel, L2 error vs the parabola: s_q tied (%.4f) %.3e, s_q 1.9 %.3e\n",
              8.0 * (2.0 - 1.0 / 0.51) / (8.0 - 1.0 / 0.51), tied, fixed);
  EXPECT_GT(tied, 0.1);
  EXPECT_LT(fixed, 0.01);
}

TEST(Smagorinsky, ZeroConstantIsThePlainKernelBitwise) {
  SerialOmp serial;
  DomainConfig d = box(24, 16, 0.52, Collision::mrt);
  set_edges(d, edge_periodic, edge_periodic, edge_wall, edge_wall);
  d.edges[edge_top].ux = 0.05f;
  DomainConfig off = d;
  off.smagorinsky_c = 0.0;
  DomainConfig on = d;
  on.smagorinsky_c = 0.2;
  CpuLattice a(BatchConfig{{d, off, on}});
  a.step(200);
  const std::vector<float> p = a.populations();
  const std::size_t n = p.size() / 3;
  std::size_t same01 = 0, same02 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    same01 += p[i] == p[n + i];
    same02 += p[i] == p[2 * n + i];
  }
  EXPECT_EQ(same01, n);
  EXPECT_LT(same02, n / 2);  // and C > 0 changes the flow
}

TEST(Smagorinsky, RefusedWithBgkAndOutOfRange) {
  DomainConfig d = box(4, 4, 0.6, Collision::bgk);
  d.smagorinsky_c = 0.1;
  try {
    BatchConfig{{d}}.validate();
    FAIL() << "BGK with a Smagorinsky constant was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("smagorinsky_c"), std::string::npos) << e.what();
  }
  d.collision = Collision::mrt;
  d.smagorinsky_c = -0.1;
  EXPECT_THROW(BatchConfig{{d}}.validate(), std::invalid_argument);
}

}  // namespace
