// Tests of work, cost of transport and Froude efficiency on constructed cases.
#include "fsi/metrics_efficiency.h"

#include "fsi/episode.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Energetics, ConstantPowerIntegratesToWorkAndCostOfTransport) {
  // 2 mW for 10 s at 1 ms steps: W = 0.02 J; a 10.9 g fish covering 0.5 m: CoT = W/(M d)
  const std::vector<double> p(10000, 2e-3);
  const double w = fsi::active_work_j(p, 1e-3);
  EXPECT_NEAR(w, 0.02, 1e-14);
  const fsi::Energetics e = fsi::energetics(w, 10.0, 0.0109, 0.5);
  EXPECT_NEAR(e.power_active_mean_w, 2e-3, 1e-15);
  EXPECT_NEAR(e.cost_of_transport_j_kg_m, 0.02 / (0.0109 * 0.5), 1e-12);
}

TEST(Energetics, CostOfTransportIsUndefinedWithoutProgress) {
  EXPECT_TRUE(std::isnan(fsi::energetics(0.02, 10.0, 0.0109, 0.0).cost_of_transport_j_kg_m));
  EXPECT_TRUE(std::isnan(fsi::energetics(0.02, 10.0, 0.0109, -0.1).cost_of_transport_j_kg_m));
  EXPECT_THROW(fsi::energetics(0.02, 0.0, 0.0109, 0.5), std::invalid_argument);
}

TEST(Froude, ThrustAndDragAreThePositiveAndNegativeAxialParts) {
  // heading −x: forward is −x, so lab fx = −3 is 3 N of thrust
  const double fx[4] = {-3.0, 1.0, -2.0, 0.5}, fy[4] = {0.0, 1.0, 0.0, -1.0};
  const double ux[4] = {-0.1, -0.1, -0.1, -0.1}, uy[4] = {0.0, 0.2, 0.0, -0.3};
  const fsi::HydroSample h = fsi::hydro_sample(fx, fy, nullptr, ux, uy, nullptr, 4, kPi);
  EXPECT_NEAR(h.thrust_n, 5.0, 1e-12);
  EXPECT_NEAR(h.drag_n, -1.5, 1e-12);
  // P = −Σ f·u = −(0.3 − 0.1 + 0.2 − 0.05) − (0.2 + 0.3) = −0.85
  EXPECT_NEAR(h.power_hydro_w, -0.85, 1e-12);
}

TEST(Froude, ALinksPowerIsTheSumOverItsMarkersIncludingTheRotation) {
  // a rigid link with centre of mass c moves with V and turns with ω; its markers j at r_j from c
  // move with u_j = V + ω ẑ × r_j. The power the fluid forces f_j take out of it,
  // Σ_j f_j·u_j, equals F·V + T_z ω (F = Σ f_j, T_z = Σ (r_j × f_j)_z): the link form must carry
  // the torque term, which a yawing or pitching link delivers even where V = 0
  const int M = 40;
  const double c[2] = {0.31, -0.07}, V[2] = {-0.12, 0.045}, w = 3.7;
  double mx[M], my[M], ux[M], uy[M], fx[M], fy[M];
  double F[2] = {0.0, 0.0}, T = 0.0;
  for (int j = 0; j < M; ++j) {
    const double a = 0.25 + 0.8 * j / M;  // markers around an outline, not symmetric about c
    mx[j] = c[0] + 0.009 * std::cos(6.0 * a) + 0.002 * j / M;
    my[j] = c[1] + 0.004 * std::sin(6.0 * a);
    const double rx = mx[j] - c[0], ry = my[j] - c[1];
    ux[j] = V[0] - w * ry;
    uy[j] = V[1] + w * rx;
    fx[j] = 1e-3 * std::sin(1.3 * j + 0.2);
    fy[j] = 1e-3 * std::cos(0.7 * j - 0.4);
    F[0] += fx[j];
    F[1] += fy[j];
    T += rx * fy[j] - ry * fx[j];
  }
  const double markers = fsi::hydro_sample(fx, fy, nullptr, ux, uy, nullptr, M, kPi).power_hydro_w;
  const double om = w, Vx = V[0], Vy = V[1];
  const double link = fsi::hydro_sample(&F[0], &F[1], &T, &Vx, &Vy, &om, 1, kPi).power_hydro_w;
  const double without_rotation = fsi::hydro_sample(&F[0], &F[1], nullptr, &Vx, &Vy, nullptr, 1, kPi).power_hydro_w;
  std::printf("link power: markers %.12e W, link %.12e W, link without T w %.12e W\n", markers, link, without_rotation);
  EXPECT_NEAR(link, markers, 1e-15);
  EXPECT_GT(std::abs(without_rotation - markers), 1e-3 * std::abs(markers));  // the term matters here
  // a link turning in place against the fluid's resisting torque: P = −T ω > 0
  const double zero = 0.0, tz = -2e-6, spin = 5.0;
  EXPECT_NEAR(fsi::hydro_sample(&zero, &zero, &tz, &zero, &zero, &spin, 1, kPi).power_hydro_w, 1e-5, 1e-18);
  EXPECT_THROW(fsi::hydro_sample(&zero, &zero, &tz, &zero, &zero, nullptr, 1, kPi), std::invalid_argument);
}

TEST(Froude, SelfPropelledUndulatorHasTheConstructedEfficiency) {
  // N markers translate forward at U with lateral velocities w_i = W sin(ωt − k s_i); the fluid
  // resists the lateral motion with f_y,i = −c w_i, pushes the tail half forward with T0/(N/2)
  // each and the head half back with the same (self-propulsion: T = D = T0). Then
  // P_hydro = −Σ f·u = c Σ w_i² (the axial terms cancel), whose mean over whole cycles is
  // c N W²/2, so η = T0 U / (c N W²/2).
  const int N = 50;
  const double U = 0.1, W = 0.05, c = 0.02, T0 = 1e-3, w = 4 * kPi, k = 2 * kPi / 0.1;
  const double expect = T0 * U / (c * N * W * W / 2.0);
  fsi::FroudeAccumulator fr(1.0);
  std::vector<double> fx(N), fy(N), ux(N, -U), uy(N);
  for (int step = 1; step <= 3000; ++step) {
    const double t = step * 1e-3;
    for (int i = 0; i < N; ++i) {
      const double s = 0.1 * i / (N - 1);
      uy[i] = W * std::sin(w * t - k * s);
      fy[i] = -c * uy[i];
      fx[i] = (i < N / 2 ? +1.0 : -1.0) * T0 / (N / 2);  // +x is drag for heading −x
    }
    fr.add(t, fsi::hydro_sample(fx.data(), fy.data(), nullptr, ux.data(), uy.data(), nullptr, N, kPi), U);
  }
  const fsi::FroudeResult r = fr.result();
  std::printf("constructed undulator: eta = %.9f (constructed %.9f)\n", r.froude_efficiency, expect);
  EXPECT_EQ(r.n_samples, 1000u);
  EXPECT_NEAR(r.thrust_mean_n, T0, 1e-15);
  EXPECT_NEAR(r.drag_mean_n, -T0, 1e-15);
  EXPECT_NEAR(r.froude_efficiency, expect, 1e-9 * expect);
}

TEST(Froude, EfficiencyIsUndefinedWithoutPowerInput) {
  EXPECT_TRUE(std::isnan(fsi::froude_efficiency(1.0, 0.1, 0.0)));
  EXPECT_TRUE(std::isnan(fsi::FroudeAccumulator(1.0).result().froude_efficiency));
}

// an efficiency above 1 cannot be physical: the episode reports it (the warm-started forcing gave
// 1.9–4.9 in the neutrally buoyant runs of COUPLING.md, "Resolution and step study"; 0.38–0.81
// without it); NaN (no power) and negative values (an unsteady, decelerating fish) are not flagged
TEST(Froude, AnEfficiencyAboveOneIsReportedAsImplausible) {
  std::vector<double> m(fsi::episode_metrics().size(), std::nan(""));
  const auto k = static_cast<std::size_t>(fsi::metric_index("froude_efficiency"));
  ASSERT_LT(k, m.size());
  for (double eta : {0.55, 1.0, -34.0, std::nan("")}) {
    m[k] = eta;
    EXPECT_TRUE(fsi::implausible_metrics(m).empty()) << eta;
  }
  m[k] = 3.2957;
  const std::vector<std::string> w = fsi::implausible_metrics(m);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("froude_efficiency = 3.3 exceeds 1"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("\"ib_warm_start\": false"), std::string::npos) << w[0];
  EXPECT_TRUE(fsi::implausible_metrics({}).empty());
}

}  // namespace
