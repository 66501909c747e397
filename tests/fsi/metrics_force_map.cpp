// Tests of the force-density map and the positive lateral impulse on constructed loads.
#include "fsi/metrics_force_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kL = 0.1;

TEST(ForceMap, UniformLoadOnMarkersGivesUniformDensity) {
  // 200 markers evenly along the body, total force (Fx, Fy) = (−2, 3) mN in the lab; heading −x,
  // so the fish frame is the lab frame and the density is F/L in every bin
  const int n = 200;
  std::vector<double> s(n), fx(n, -2e-3 / n), fy(n, 3e-3 / n);
  for (int i = 0; i < n; ++i) s[i] = kL * (i + 0.5) / n;
  fsi::ForceMapAccumulator fm(fsi::ForceMapParams{});
  fm.add_points(1e-3, s.data(), fx.data(), fy.data(), n);
  const fsi::ForceMapResult r = fm.result(kPi);
  ASSERT_EQ(r.t_s.size(), 1u);
  ASSERT_EQ(r.s_l.size(), 20u);
  for (int b = 0; b < 20; ++b) {
    EXPECT_NEAR(r.fx_n_m[b], -2e-3 / kL, 1e-12);
    EXPECT_NEAR(r.fy_n_m[b], 3e-3 / kL, 1e-12);
  }
  // positive lateral impulse of one 1 ms sample: F_y,R·dt with F_y,R = 3 mN × region length
  EXPECT_NEAR(r.lateral_impulse_pos_n_s[0], 0.3 * 3e-3 * 1e-3, 1e-15);
  EXPECT_NEAR(r.lateral_impulse_pos_n_s[1], 0.5 * 3e-3 * 1e-3, 1e-15);
  EXPECT_NEAR(r.lateral_impulse_pos_n_s[2], 0.2 * 3e-3 * 1e-3, 1e-15);
}

TEST(ForceMap, LinkForcesAreSpreadOverTheirArclength) {
  // one link on s ∈ [0.1, 0.35] L carrying F: bins 2..6 (0.05 L wide) get F/5 each, i.e. a
  // density F/(0.25 L); regions: 0.2/0.25 of F on [0, 0.3), 0.05/0.25 on [0.3, 0.8)
  const double s0 = 0.1 * kL, s1 = 0.35 * kL, F = 1e-3, zero = 0.0;
  fsi::ForceMapAccumulator fm(fsi::ForceMapParams{});
  fm.add_segments(1e-3, &s0, &s1, &zero, &F, 1);
  const fsi::ForceMapResult r = fm.result(kPi);
  for (int b = 0; b < 20; ++b) {
    const double expect = (b >= 2 && b <= 6) ? F / (0.25 * kL) : 0.0;
    EXPECT_NEAR(r.fy_n_m[b], expect, 1e-12) << "bin " << b;
  }
  EXPECT_NEAR(r.lateral_impulse_pos_n_s[0], 0.8 * F * 1e-3, 1e-15);
  EXPECT_NEAR(r.lateral_impulse_pos_n_s[1], 0.2 * F * 1e-3, 1e-15);
  EXPECT_NEAR(r.lateral_impulse_pos_n_s[2], 0.0, 1e-15);
}

TEST(ForceMap, PositiveLateralImpulseOfASinusoidalForce) {
  // region forces F_R sin(ωt + φ_R), T = 0.5 s, 3 s sampled every 1 ms; over the last 2
  // cycles ∫ max(F sin, 0) dt = 2·F·T/π, whatever the phase. A negative lateral force
  // (region 3 is pushed to −y only) gives 0.
  const double T = 0.5, w = 2 * kPi / T;
  const double F[3] = {1e-3, 4e-3, 2e-3}, ph[3] = {0.0, 1.1, 2.0};
  fsi::ForceMapAccumulator fm(fsi::ForceMapParams{});
  const double s[3] = {0.1 * kL, 0.5 * kL, 0.9 * kL}, fx[3] = {0, 0, 0};
  for (int k = 1; k <= 3000; ++k) {
    const double t = k * 1e-3;
    const double fy[3] = {F[0] * std::sin(w * t + ph[0]), F[1] * std::sin(w * t + ph[1]),
                          -std::abs(F[2] * std::sin(w * t + ph[2]))};
    fm.add_points(t, s, fx, fy, 3);
  }
  const fsi::ForceMapResult r = fm.result(kPi);
  EXPECT_EQ(r.t_s.size(), 1000u);
  EXPECT_NEAR(r.lateral_impulse_pos_n_s[0], 2 * F[0] * T / kPi, 1e-4 * 2 * F[0] * T / kPi);
  EXPECT_NEAR(r.lateral_impulse_pos_n_s[1], 2 * F[1] * T / kPi, 1e-4 * 2 * F[1] * T / kPi);
  EXPECT_NEAR(r.lateral_impulse_pos_n_s[2], 0.0, 1e-15);
  std::printf("lateral impulse, region 2: %.9e N s (analytic %.9e)\n", r.lateral_impulse_pos_n_s[1],
              2 * F[1] * T / kPi);
}

TEST(ForceMap, ComponentsAreInTheSwimmingFrameGivenAtTheEnd) {
  // heading +x: tailward x_f = −x, y_f = ẑ × x_f = −y; a lab force (+1, +2) mN reads (−1, −2)
  fsi::ForceMapParams p;
  p.n_bins = 1;
  fsi::ForceMapAccumulator fm(p);
  const double s = 0.5 * kL, fx = 1e-3, fy = 2e-3;
  fm.add_points(1e-3, &s, &fx, &fy, 1);
  const fsi::ForceMapResult r = fm.result(0.0);
  EXPECT_NEAR(r.fx_n_m[0], -1e-3 / kL, 1e-12);
  EXPECT_NEAR(r.fy_n_m[0], -2e-3 / kL, 1e-12);
  EXPECT_NEAR(r.lateral_impulse_pos_n_s[1], 0.0, 1e-18);
}

TEST(ForceMap, ATurnedSwimmerIsMeasuredAlongItsOwnHeading) {
  // a drag D0 and a lateral force F sin(ωt) on the mid region, in the frame of a fish heading
  // π + 40°, given in the lab: in that frame the link carries (D0, F sin ωt), and
  // J_mid = 2 F T/π (PositiveLateralImpulseOfASinusoidalForce); in the start frame (as before
  // 0.8.3) the drag leaks into the lateral force and J differs
  const double T = 0.5, w = 2 * kPi / T, D0 = 3e-3, F = 1e-3, th = kPi + 40.0 * kPi / 180.0;
  const double xfx = -std::cos(th), xfy = -std::sin(th), yfx = -xfy, yfy = xfx;  // x_f, y_f = ẑ × x_f
  fsi::ForceMapParams p;
  p.n_bins = 2;  // [0, 0.5) and [0.5, 1] L
  fsi::ForceMapAccumulator fm(p);
  const double s0 = 0.3 * kL, s1 = 0.8 * kL;
  for (int k = 1; k <= 3000; ++k) {
    const double lat = F * std::sin(w * k * 1e-3);
    const double fx = D0 * xfx + lat * yfx, fy = D0 * xfy + lat * yfy;
    fm.add_segments(k * 1e-3, &s0, &s1, &fx, &fy, 1);
  }
  const fsi::ForceMapResult own = fm.result(th), start = fm.result(kPi);
  const double j = 2 * F * T / kPi;
  std::printf("turned by 40 deg: J_mid %.9e N s in its own frame, %.9e in the start frame (analytic %.9e)\n",
              own.lateral_impulse_pos_n_s[1], start.lateral_impulse_pos_n_s[1], j);
  EXPECT_NEAR(own.lateral_impulse_pos_n_s[1], j, 1e-4 * j);
  EXPECT_GT(std::abs(start.lateral_impulse_pos_n_s[1] - j), 0.5 * j);
  // the link covers 0.2 L of bin 0 and 0.3 L of bin 1 (bins 0.5 L wide): its drag D0 splits
  // 0.4 : 0.6 between them, the axial densities 0.4 D0/(0.5 L) and 0.6 D0/(0.5 L)
  ASSERT_EQ(own.t_s.size(), 1000u);
  for (std::size_t k = 0; k < own.t_s.size(); ++k) {
    EXPECT_NEAR(own.fx_n_m[k * 2 + 0], 0.4 * D0 / (0.5 * kL), 1e-12);
    EXPECT_NEAR(own.fx_n_m[k * 2 + 1], 0.6 * D0 / (0.5 * kL), 1e-12);
  }
}

}  // namespace
