// Tests of the wake metrics on analytic lattice velocity fields.
#include "fsi/metrics_wake.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "ibm/fluid_batch.h"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kNx = 1500, kNy = 500;  // the default 15 L × 5 L domain at 100 lu per L

struct Field {
  std::vector<float> ux, uy;
  Field() : ux(static_cast<std::size_t>(kNx) * kNy, 0.0f), uy(static_cast<std::size_t>(kNx) * kNy, 0.0f) {}
  template <class F>
  void fill(F f) {
    for (int j = 0; j < kNy; ++j)
      for (int i = 0; i < kNx; ++i) {
        double u, v;
        f(i, j, u, v);
        ux[static_cast<std::size_t>(j) * kNx + i] = static_cast<float>(u);
        uy[static_cast<std::size_t>(j) * kNx + i] = static_cast<float>(v);
      }
  }
  fsi::WakeMetrics metrics(const fsi::WakeFrame& f) const {
    return fsi::wake_metrics(ux.data(), uy.data(), kNx, kNy, f, fsi::WakeWindow{}, io::Units{});
  }
};

TEST(Wake, UniformFlowHasHalfUSquaredAndNoVorticity) {
  // U = 0.05 lu/ts = 0.05 m/s at the default units: WKE = U²/2 = 1.25e-3 m²/s²
  Field fld;
  fld.fill([](int, int, double& u, double& v) { u = 0.03; v = 0.04; });
  // snout at x = 1000.5: the window x ∈ [900.5, 1500.5] is clipped at the last interior node
  // 1498, so 598 × 400 of the nominal 600 × 400 nodes count
  const fsi::WakeMetrics m = fld.metrics({1000.5, 250.5, kPi});
  EXPECT_NEAR(m.wke_m2_s2, 0.5 * 0.05 * 0.05, 1e-9);
  EXPECT_NEAR(m.enstrophy_1_s2, 0.0, 1e-12);
  EXPECT_NEAR(m.aatv_pos_1_s, 0.0, 1e-9);
  EXPECT_NEAR(m.aatv_neg_1_s, 0.0, 1e-9);
  EXPECT_EQ(m.n_nodes, 598u * 400u);
  EXPECT_NEAR(m.coverage, 598.0 * 400.0 / 240000.0, 1e-12);
}

TEST(Wake, SolidBodyRotationHasEnstrophyTwoOmegaSquared) {
  // u = Ω ẑ×(r − c): ω = 2Ω everywhere (central differences are exact on linear fields), so
  // enstrophy = ω²/2 = 2Ω² and all the vorticity is of one sign. Ω = 1e-4 1/ts = 0.1 1/s:
  // enstrophy 0.02 1/s², AATV = 0.2 1/s. float storage of |u| <= 0.03 limits the precision to
  // ~1e-5 relative.
  for (double om : {1e-4, -1e-4}) {
    Field fld;
    fld.fill([om](int i, int j, double& u, double& v) { u = -om * (j - 250.0); v = om * (i - 1000.0); });
    const fsi::WakeMetrics m = fld.metrics({700.5, 250.5, kPi});
    const double om_si = om / 1e-3;
    EXPECT_NEAR(m.enstrophy_1_s2, 2.0 * om_si * om_si, 1e-4 * 2.0 * om_si * om_si);
    EXPECT_NEAR(m.aatv_pos_1_s, om > 0 ? 2.0 * om_si : 0.0, 1e-4 * 2.0 * std::abs(om_si));
    EXPECT_NEAR(m.aatv_neg_1_s, om < 0 ? -2.0 * om_si : 0.0, 1e-4 * 2.0 * std::abs(om_si));
    EXPECT_NEAR(m.coverage, 1.0, 1e-12);
  }
}

TEST(Wake, VorticityOfBothSignsSplitsIntoAatvPlusAndMinus) {
  // v = a (x − x0)², u = 0: ω = 2a(x − x0) exactly on the lattice. The window of the snout at
  // (700.5, 250.5) holds the columns x = 601..1200, symmetric about x0 = 900.5, at distances
  // d = 0.5, 1.5, ..., 299.5 on each side: mean |ω| = 2a·150, mean ω = 0, so
  // AATV+ = AATV− = 150 a, and enstrophy = 2a²·mean d² = 2a²·(4·300² − 1)/12.
  const double a = 1e-7, x0 = 900.5;
  Field fld;
  fld.fill([&](int i, int, double& u, double& v) { u = 0.0; v = a * (i - x0) * (i - x0); });
  const fsi::WakeMetrics m = fld.metrics({700.5, 250.5, kPi});
  const double rate = 1.0 / 1e-3;
  const double aatv = 150.0 * a * rate, ens = 2.0 * a * a * (4.0 * 300.0 * 300.0 - 1.0) / 12.0 * rate * rate;
  std::printf("two-sign field: AATV+ = %.6e, AATV- = %.6e (analytic %.6e 1/s), enstrophy %.6e (analytic %.6e 1/s^2)\n",
              m.aatv_pos_1_s, m.aatv_neg_1_s, aatv, m.enstrophy_1_s2, ens);
  EXPECT_NEAR(m.aatv_pos_1_s, aatv, 1e-4 * aatv);
  EXPECT_NEAR(m.aatv_neg_1_s, aatv, 1e-4 * aatv);
  EXPECT_NEAR(m.enstrophy_1_s2, ens, 1e-4 * ens);
}

TEST(Wake, WindowFollowsTheSnoutAndHeading) {
  // flow only in the box x ∈ [300.5, 900.5] (y anywhere), snout at (800.5, 250.5)
  Field fld;
  fld.fill([](int i, int, double& u, double& v) { u = (i > 300.5 && i < 900.5) ? 0.01 : 0.0; v = 0.0; });
  const double full = 0.5 * 0.01 * 0.01;
  // heading +x: the wake lies behind at x ∈ [300.5, 900.5], exactly the box
  EXPECT_NEAR(fld.metrics({800.5, 250.5, 0.0}).wke_m2_s2, full, 1e-10);
  // heading −x: the window x ∈ [700.5, 1300.5] overlaps the box in 200 of its 600 columns
  EXPECT_NEAR(fld.metrics({800.5, 250.5, kPi}).wke_m2_s2, full / 3.0, 1e-10);
  // heading +y: tailward is −y, the window is x ∈ [600.5, 1000.5], y ∈ [−249.5, 350.5],
  // clipped to the interior rows 1..350
  const fsi::WakeMetrics up = fld.metrics({800.5, 250.5, 0.5 * kPi});
  EXPECT_EQ(up.n_nodes, 400u * 350u);
  EXPECT_NEAR(up.coverage, 400.0 * 350.0 / 240000.0, 1e-12);
  EXPECT_NEAR(up.wke_m2_s2, full * 300.0 / 400.0, 1e-10);  // columns 601..900 of 601..1000
}

TEST(Wake, CroppedFieldWithShiftedSnoutGivesTheSameMetrics) {
  // the episode passes only the lattice box around the window (one node wider for the central
  // differences), with the snout in the box's coordinates: the metrics must not change
  const double a = 1e-7;
  Field fld;
  fld.fill([&](int i, int j, double& u, double& v) {
    u = 1e-4 * (j - 260.0) + 2e-7 * (i - 900.0) * (j - 240.0);
    v = a * (i - 880.0) * (i - 880.0) - 3e-5 * (j - 250.0);
  });
  // heading rotated by 0.1 rad: the window spans x ≈ 581..1218, y ≈ 41..480, all in the domain
  const fsi::WakeFrame f{700.5, 270.5, kPi - 0.1};
  const fsi::WakeMetrics full = fld.metrics(f);
  EXPECT_NEAR(full.coverage, 1.0, 0.01);
  const int x0 = 450, y0 = 15, cnx = 800, cny = 475;
  std::vector<float> cu(static_cast<std::size_t>(cnx) * cny), cv(cu.size());
  for (int j = 0; j < cny; ++j)
    for (int i = 0; i < cnx; ++i) {
      cu[static_cast<std::size_t>(j) * cnx + i] = fld.ux[static_cast<std::size_t>(j + y0) * kNx + i + x0];
      cv[static_cast<std::size_t>(j) * cnx + i] = fld.uy[static_cast<std::size_t>(j + y0) * kNx + i + x0];
    }
  const fsi::WakeMetrics crop = fsi::wake_metrics(cu.data(), cv.data(), cnx, cny,
                                                  {f.snout_x_lu - x0, f.snout_y_lu - y0, f.heading_rad},
                                                  fsi::WakeWindow{}, io::Units{});
  EXPECT_EQ(crop.n_nodes, full.n_nodes);
  EXPECT_NEAR(crop.wke_m2_s2, full.wke_m2_s2, 1e-12 * full.wke_m2_s2);
  EXPECT_NEAR(crop.enstrophy_1_s2, full.enstrophy_1_s2, 1e-12 * full.enstrophy_1_s2);
  EXPECT_NEAR(crop.aatv_pos_1_s, full.aatv_pos_1_s, 1e-12 * full.aatv_pos_1_s);
  EXPECT_NEAR(crop.aatv_neg_1_s, full.aatv_neg_1_s, 1e-12 * full.aatv_neg_1_s);
}

// the episode's path: the wake window's row sums formed by the fluid batch (FluidBatch::
// wake_row_sums, as on the GPU: on its clip box and one node around it, away from the domain's
// origin) give the metrics that wake_metrics gives on the whole field downloaded, for a random
// flow and a rotated fish whose window the top wall cuts
TEST(Wake, TheFluidBatchSumsOfItsClipBoxGiveTheWholeFieldsMetrics) {
  const int nx = 160, ny = 100;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> du(-0.03f, 0.03f);
  lbm::DomainConfig d;
  d.nx = nx;
  d.ny = ny;
  d.tau = 0.7;
  d.init.kind = lbm::InitialKind::fields;
  for (int k = 0; k < nx * ny; ++k) {
    d.init.rho_field.push_back(1.0f);
    d.init.ux_field.push_back(du(rng));
    d.init.uy_field.push_back(du(rng));
  }
  lbm::BatchConfig cfg;
  cfg.domains.push_back(d);
  auto fluid = ibm::FluidBatch::create(ibm::Backend::cpu, cfg, ibm::FluidOptions{});
  for (int s = 0; s < 3; ++s) fluid->step();
  const io::Units units = io::Units::for_resolution(20.0);
  const fsi::WakeWindow win;
  // heading rotated from −x: the window spans x 11.5 … 142.2, y 3.7 … 100.8 lu, so the clip box
  // starts at node (11, 3) and the top wall cuts it
  const fsi::WakeFrame frame{37.3, 58.2, kPi - 0.15};
  const lbm::Fields all = fluid->fields(0);
  const fsi::WakeMetrics whole = fsi::wake_metrics(all.ux.data(), all.uy.data(), nx, ny, frame, win, units);
  const lbm::WakeGeometry g = fsi::wake_geometry(frame, win, nx, ny, units.resolution_lu);
  EXPECT_EQ(g.i0, 11);
  EXPECT_EQ(g.j0, 3);
  EXPECT_EQ(g.j1, ny - 2);
  const std::vector<double> rows = fluid->wake_row_sums(0, g);
  const fsi::WakeMetrics sub = fsi::wake_metrics_from_rows(rows.data(), g.rows(), win, units);
  std::printf("wake of a random flow: %zu nodes (coverage %.3f), WKE %.6e / %.6e m^2/s^2, enstrophy %.6e / %.6e 1/s^2\n",
              whole.n_nodes, whole.coverage, whole.wke_m2_s2, sub.wke_m2_s2, whole.enstrophy_1_s2, sub.enstrophy_1_s2);
  EXPECT_GT(whole.n_nodes, 9000u);
  EXPECT_EQ(sub.n_nodes, whole.n_nodes);
  EXPECT_NEAR(sub.wke_m2_s2, whole.wke_m2_s2, 1e-12 * whole.wke_m2_s2);
  EXPECT_NEAR(sub.enstrophy_1_s2, whole.enstrophy_1_s2, 1e-12 * whole.enstrophy_1_s2);
  EXPECT_NEAR(sub.aatv_pos_1_s, whole.aatv_pos_1_s, 1e-12 * whole.aatv_pos_1_s);
  EXPECT_NEAR(sub.aatv_neg_1_s, whole.aatv_neg_1_s, 1e-12 * whole.aatv_neg_1_s);
  // a window that misses the field's interior sums nothing
  const lbm::WakeGeometry away = fsi::wake_geometry({5000.0, 50.0, kPi}, win, nx, ny, units.resolution_lu);
  EXPECT_EQ(away.rows(), 0);
  EXPECT_TRUE(fluid->wake_row_sums(0, away).empty());
}

TEST(Wake, VorticityFieldMatchesCentralDifferencesAndEdges) {
  // ω of a solid-body rotation is 2Ω on every node, edges included (one-sided differences are
  // exact on linear fields too)
  const int nx = 9, ny = 7;
  std::vector<float> u(nx * ny), v(nx * ny), om(nx * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      u[j * nx + i] = static_cast<float>(-0.01 * (j - 3));
      v[j * nx + i] = static_cast<float>(0.01 * (i - 4));
    }
  fsi::vorticity_lattice(u.data(), v.data(), nx, ny, om.data());
  for (float w : om) EXPECT_NEAR(w, 0.02f, 1e-7f);
}

}  // namespace
