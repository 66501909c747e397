// The coupled self-propelled episode on the CPU at a coarse resolution (SPEC §6, COUPLING.md):
// momentum exchange between fluid and body, a fish at rest stays at rest, mirror symmetry,
// swimming forward, and a diverging episode that ends alone in its batch.
#include "fsi/episode.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>

#include "coarse_episode.h"
#include "fsi/trout_body.h"

namespace {

const int kOneThread = fsi_test::one_thread();

using fsi_test::coarse;

using fsi_test::trout;

using fsi_test::metric;

void run(fsi::EpisodeBatch& batch) {
  while (batch.step()) {
  }
}

TEST(Coupling, BodyLoadsAreMinusTheIbForcePlusInnerFluidInertia) {
  // Without the internal-fluid correction the loads given to the body are exactly minus the
  // IB force spread into the fluid (per link, summed). With it, the difference is the
  // momentum rate of the inner fluid, Σ m_f,i a_c,i, which this test recomputes from the
  // body's own velocities with the lag of COUPLING.md.
  for (bool corr : {false, true}) {
    auto c = coarse(0.05);
    c.internal_fluid_correction = corr;
    c.load_relaxation = 1.0;  // the loads of the step, unrelaxed
    c.fluid_depth_m = 1.0e-3;  // SPEC's heavy slab fish (mass ratio 19): stable without relaxation
    std::vector<std::unique_ptr<fsi::BodyPort>> bodies;
    bodies.push_back(trout(c));
    fsi::EpisodeBatch batch(c, std::move(bodies), {fsi::EpisodeDrive{muscle::parse_mode("60-41-220")}});
    auto hw = [&](double s) { return batch.body(0).half_width_m(s); };
    auto props = fsi::internal_fluid_props(hw, batch.body(0).link_edges_m(), 1000.0, batch.units().depth_m);
    const int nl = batch.body(0).links();
    std::vector<double> vprev(2 * nl, 0.0), vnow(2 * nl, 0.0), vold(2 * nl, 0.0);
    double max_ib = 0.0, max_err = 0.0;
    for (int n = 0; n < 20; ++n) {
      // centroid velocities at t_n (before the step) and t_{n−1}
      for (int i = 0; i < nl; ++i) {
        double x, y, u, v;
        batch.body(0).outline_point(props[i].centroid_s_m, 0.0, x, y, u, v);
        vnow[2 * i] = u;
        vnow[2 * i + 1] = v;
      }
      ASSERT_TRUE(batch.step());
      double ibx, iby;
      batch.ib_force_on_fluid(0, ibx, iby);
      double fx = 0.0, fy = 0.0, inner_x = 0.0, inner_y = 0.0;
      for (int i = 0; i < nl; ++i) {
        fx += batch.last_loads(0).fx_n[i];
        fy += batch.last_loads(0).fy_n[i];
        if (corr && n > 0) {
          inner_x += props[i].mass_kg * (vnow[2 * i] - vold[2 * i]) / batch.units().dt_s;
          inner_y += props[i].mass_kg * (vnow[2 * i + 1] - vold[2 * i + 1]) / batch.units().dt_s;
        }
      }
      max_ib = std::max({max_ib, std::abs(ibx), std::abs(iby)});
      max_err = std::max({max_err, std::abs(fx + ibx - inner_x), std::abs(fy + iby - inner_y)});
      vold = vnow;
    }
    std::printf("internal-fluid correction %s: max |IB force| %.3e N, max |loads + IB − inner| %.3e N\n",
                corr ? "on" : "off", max_ib, max_err);
    EXPECT_GT(max_ib, 1e-6);
    EXPECT_LT(max_err, 1e-9 * std::max(1.0, max_ib / 1e-3));
  }
}

TEST(Coupling, TheRelaxedLoadsGiveTheBodyTheFluidsImpulseLateByOneFilterLag) {
  // The explicit coupling gives the body the relaxed loads L_n = ω F_n + (1 − ω) L_{n−1}
  // (L_0 = 0) instead of the fluid's F_n. Summed over the steps this is exact:
  //   Σ_{n≤N} F_n = Σ_{n≤N} L_n + L_N (1 − ω)/ω,
  // so the impulse the body receives is the fluid's up to the part still in the filter, which
  // the body gets later (COUPLING.md: unit gain at zero frequency). Per link and component,
  // with the default weight ω = 0.3, over 40 steps of the muscle-driven fish on SPEC's slab.
  auto c = coarse(0.1);
  std::vector<std::unique_ptr<fsi::BodyPort>> bodies;
  bodies.push_back(trout(c));
  fsi::EpisodeBatch batch(c, std::move(bodies), {fsi::EpisodeDrive{muscle::parse_mode("60-41-220")}});
  const double w = batch.load_relaxation(0);
  ASSERT_NEAR(w, 0.3, 1e-12);
  const int nl = batch.body(0).links();
  std::vector<double> sum_f(3 * nl, 0.0), sum_l(3 * nl, 0.0);
  for (int n = 0; n < 40; ++n) {
    ASSERT_TRUE(batch.step());
    const fsi::LinkLoadsSI& f = batch.last_fluid_loads(0);
    const fsi::LinkLoadsSI& l = batch.last_loads(0);
    for (int i = 0; i < nl; ++i) {
      sum_f[3 * i] += f.fx_n[i];
      sum_f[3 * i + 1] += f.fy_n[i];
      sum_f[3 * i + 2] += f.tz_nm[i];
      sum_l[3 * i] += l.fx_n[i];
      sum_l[3 * i + 1] += l.fy_n[i];
      sum_l[3 * i + 2] += l.tz_nm[i];
    }
  }
  const fsi::LinkLoadsSI& last = batch.last_loads(0);
  double worst = 0.0, scale = 0.0, lag = 0.0;
  for (int i = 0; i < nl; ++i) {
    const double pending[3] = {last.fx_n[i], last.fy_n[i], last.tz_nm[i]};
    for (int k = 0; k < 3; ++k) {
      const double expect = sum_l[3 * i + k] + pending[k] * (1.0 - w) / w;
      worst = std::max(worst, std::abs(sum_f[3 * i + k] - expect));
      scale = std::max(scale, std::abs(sum_f[3 * i + k]));
      lag = std::max(lag, std::abs(sum_f[3 * i + k] - sum_l[3 * i + k]));
    }
  }
  std::printf("relaxed loads over 40 steps: max |sum F| %.3e, max |sum F - sum L| %.3e (the filter's content), "
              "residual of the identity %.3e\n", scale, lag, worst);
  EXPECT_GT(lag, 1e-3 * scale);  // the filter holds a noticeable part: the test is not vacuous
  EXPECT_LT(worst, 1e-12 * scale);
}

TEST(Coupling, TheMarkersPowerIsTheLinksPowerWhereTheMarkersMoveWithTheirLinks) {
  // The episode's hydrodynamic power is the marker sum Σ f·u of the forcing (FluidBatch::
  // group_power) plus the inner fluid's part, in SI units (EpisodeBatch::last_power). On a rigid
  // link it equals the link form Σ (F·V + T_z ω) of the same loads (metrics_efficiency.h); only the
  // joints' markers move otherwise. The implicit coupling's loads and the body after the step are
  // of the same iterate (t_{n+1}), so the two forms can be compared step by step. In the first
  // 0.15 s at 40 lu/L the joints barely bend, so they agree closely (measured: 1.3e-4 of the
  // largest step power, 0.07 % summed): this checks the episode's wiring — units, signs, the
  // group indexing, the inner fluid's part — which a slip would miss by orders of magnitude. What
  // the link form misses on non-rigid markers is Ibm.GroupPowerIsTheMarkerSumAndTheLinkForm...
  // The marker sums' axial and lateral parts add up to the total.
  auto c = coarse(0.15);
  c.coupling = fsi::Coupling::implicit;
  std::vector<std::unique_ptr<fsi::BodyPort>> bodies;
  bodies.push_back(trout(c));
  fsi::EpisodeBatch batch(c, std::move(bodies), {fsi::EpisodeDrive{muscle::parse_mode("1-1-250")}});
  const int nl = batch.body(0).links();
  double sum_m = 0.0, sum_l = 0.0, worst = 0.0, scale = 0.0, split = 0.0;
  int n = 0;
  while (batch.step()) {
    const fsi::LinkLoadsSI& f = batch.last_fluid_loads(0);
    double link = 0.0;
    for (int i = 0; i < nl; ++i) {
      const fsi::LinkState l = batch.body(0).link(i);
      link += f.fx_n[i] * l.vx_m_s + f.fy_n[i] * l.vy_m_s + f.tz_nm[i] * l.omega_rad_s;
    }
    const fsi::PowerSums& p = batch.last_power(0);
    sum_m += p.total();
    sum_l += link;
    worst = std::max(worst, std::abs(p.total() - link));
    scale = std::max(scale, std::abs(link));
    split = std::max(split, std::abs(p.along(-1.0, 0.0) + p.along(0.0, 1.0) + p.spin - p.total()));
    ++n;
  }
  std::printf("%d steps: sum of the marker power %.5e W, of the link form %.5e W; largest step difference %.3e of "
              "%.3e W\n",
              n, sum_m, sum_l, worst, scale);
  ASSERT_EQ(batch.results()[0].status, sweep::Status::ok) << batch.results()[0].message;
  EXPECT_GT(scale, 1e-6);
  EXPECT_LT(worst, 1e-3 * scale);
  EXPECT_NEAR(sum_m, sum_l, 5e-3 * std::abs(sum_l));
  EXPECT_LT(split, 1e-12 * scale);
}

TEST(Coupling, IbForceOnFluidIsTheFluidMomentumRate) {
  // Newton's third law through the fluid: the impulse the IB gives the fluid, J_n = Σ_{k≤n}
  // F_IB,k Δt, is the change of the fluid's total momentum Σ ρu while the pressure waves have
  // not reached the walls (≥ 48 lu away; sound at 1/√3 lu/ts needs 83 steps). The velocity of a
  // Guo-forced lattice is u = (Σ f c + F/2)/ρ with the force of the step that made it (Guo, Zheng
  // & Shi 2002), so Σ ρu(n) − Σ ρu(0) = J_n − F_n/2 exactly (lattice units, fp32 sums).
  auto c = coarse(0.2);
  std::vector<std::unique_ptr<fsi::BodyPort>> bodies;
  bodies.push_back(trout(c));
  fsi::EpisodeBatch batch(c, std::move(bodies), {fsi::EpisodeDrive{muscle::parse_mode("60-41-220")}});
  auto momentum = [&](double& px, double& py) {
    lbm::Fields f = batch.fluid().fields(0);
    px = py = 0.0;
    for (std::size_t k = 0; k < f.ux.size(); ++k) {
      px += static_cast<double>(f.rho[k]) * f.ux[k];
      py += static_cast<double>(f.rho[k]) * f.uy[k];
    }
  };
  double px0, py0;
  momentum(px0, py0);
  double jx = 0.0, jy = 0.0, jmax = 0.0, fx = 0.0, fy = 0.0;
  for (int n = 0; n < 60; ++n) {
    ASSERT_TRUE(batch.step());
    batch.ib_force_on_fluid(0, fx, fy);
    fx = batch.units().force_to_lattice(fx);
    fy = batch.units().force_to_lattice(fy);
    jx += fx;
    jy += fy;
    jmax = std::max({jmax, std::abs(jx), std::abs(jy)});
  }
  double px, py;
  momentum(px, py);
  std::printf("IB impulse on the fluid minus half the last force (%.5e, %.5e), fluid momentum change (%.5e, %.5e) "
              "[lattice], largest impulse %.3e\n", jx - fx / 2, jy - fy / 2, px - px0, py - py0, jmax);
  ASSERT_GT(jmax, 1e-2);
  EXPECT_NEAR(px - px0, jx - fx / 2, 1e-4 * jmax);
  EXPECT_NEAR(py - py0, jy - fy / 2, 1e-4 * jmax);
}

TEST(Episode, UnexcitedFishStaysStill) {
  // no excitation, fluid at rest: no force anywhere, so the centre of mass must not move;
  // bound 1e-6 L over one tail-beat cycle (round-off of the ODE's constraint solver)
  auto c = coarse(0.5);
  std::vector<std::unique_ptr<fsi::BodyPort>> bodies;
  bodies.push_back(trout(c));
  fsi::EpisodeDrive d{muscle::parse_mode("60-41-220")};
  d.passive = true;
  double x0, y0, u0, v0;
  bodies[0]->com(x0, y0, u0, v0);
  fsi::EpisodeBatch batch(c, std::move(bodies), {d});
  run(batch);
  double x, y, u, v;
  batch.body(0).com(x, y, u, v);
  auto r = batch.results()[0];
  EXPECT_EQ(r.status, sweep::Status::ok) << r.message;
  const double disp_l = std::hypot(x - x0, y - y0) / 0.1;
  std::printf("unexcited fish: COM displacement %.3e L after %.2f s\n", disp_l, r.simulated_s);
  EXPECT_LT(disp_l, 1e-6);
}

TEST(Episode, ExcitationMovesItForwardAndMirrorMirrorsTheCourse) {
  // Two episodes in one batch: 60-41-220 (right side first) and the same pattern with left and
  // right swapped. The domain and the fish are symmetric about the mid-height line, so the
  // second course must be the mirror image of the first (y − y_mid and heading − π change
  // sign) to round-off; both must swim forward (−x).
  // At the default resolution (100 lu/L, in the small test domain, water): at 40 lu/L the tail's
  // excursion is no wider than the IB kernel and the muscle-driven fish does not advance
  // (COUPLING.md).
  // Two cycles (the test's CPU time: two 100 lu/L episodes, ~35 s on one core).
  const auto c = fsi_test::at_default_resolution(coarse(1.0));
  std::vector<std::unique_ptr<fsi::BodyPort>> bodies;
  bodies.push_back(trout(c));
  bodies.push_back(trout(c));
  fsi::EpisodeDrive right{muscle::parse_mode("60-41-220")}, left = right;
  left.mirrored = true;
  const double y_mid = 0.5 * (c.ny() - 1) * c.units().dx_m();
  fsi::EpisodeBatch batch(c, std::move(bodies), {right, left});
  run(batch);
  auto r = batch.results();
  ASSERT_EQ(r[0].status, sweep::Status::ok) << r[0].message;
  ASSERT_EQ(r[1].status, sweep::Status::ok) << r[1].message;
  double x0, y0, u0, v0, x1, y1, u1, v1;
  batch.body(0).com(x0, y0, u0, v0);
  batch.body(1).com(x1, y1, u1, v1);
  const double h0 = batch.body(0).heading_rad() - M_PI, h1 = batch.body(1).heading_rad() - M_PI;
  std::printf("60-41-220 for 2 cycles at 100 lu/L: U_mean %.4f BL/s, tail amplitude %.3f L, drift %+.2e L, heading %+.3f deg;"
              " mirrored drift %+.2e L, heading %+.3f deg\n",
              metric(r[0], "u_mean_bl_s"), metric(r[0], "tail_amplitude_pp_l"), (y0 - y_mid) / 0.1,
              h0 * 180 / M_PI, (y1 - y_mid) / 0.1, h1 * 180 / M_PI);
  // forward: U_mean > 0.0025 BL/s over the 2 cycles (measured 0.0038; the muscle-driven body wave
  // hardly travels and the fish is slow, COUPLING.md)
  EXPECT_GT(metric(r[0], "u_mean_bl_s"), 0.0025);
  EXPECT_NEAR(x0, x1, 1e-5 * 0.1);
  EXPECT_NEAR(y0 - y_mid, -(y1 - y_mid), 1e-5 * 0.1);
  EXPECT_NEAR(h0, -h1, 1e-4);
}

// the symmetric pattern's course: CalibratedTrout.ASymmetricPatternKeepsCourseOverItsFirstCycles
// (tests/fsi/calibrated_trout.cpp), at the default resolution, where the fish swims

TEST(Episode, DivergingEpisodeEndsAloneInItsBatch) {
  // an absurd peak force (100 N per myomere, ~2000× the calibrated value) makes the body move
  // faster than the lattice can represent: that episode ends as diverged, the other runs on
  auto c = coarse(0.25);
  std::vector<std::unique_ptr<fsi::BodyPort>> bodies;
  bodies.push_back(trout(c, 100.0));
  bodies.push_back(trout(c));
  fsi::EpisodeDrive d{muscle::parse_mode("60-41-220")};
  fsi::EpisodeBatch batch(c, std::move(bodies), {d, d});
  run(batch);
  auto r = batch.results();
  std::printf("absurd f0: %s (%s); normal: %s after %.3f s\n", sweep::status_name(r[0].status), r[0].message.c_str(),
              sweep::status_name(r[1].status), r[1].simulated_s);
  EXPECT_EQ(r[0].status, sweep::Status::diverged);
  EXPECT_FALSE(r[0].message.empty());
  EXPECT_LT(r[0].steps, r[1].steps);
  EXPECT_EQ(r[1].status, sweep::Status::ok) << r[1].message;
  EXPECT_NEAR(r[1].simulated_s, 0.25, 1e-9);
  EXPECT_TRUE(std::isfinite(metric(r[1], "tail_amplitude_pp_l")));
}

}  // namespace
