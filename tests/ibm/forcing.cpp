// Interpolation, spreading and multi-direct forcing on a plain box grid (src/ibm/forcing.h,
// kernels/ibm_forcing.h), CPU backend.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "ibm/forcing.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Circle {
  std::vector<float> x, y, ds;
  std::vector<int> group;
};

// n markers on a circle of radius r about (cx, cy), equal arc lengths; groups by quadrant
Circle circle(int n, float cx, float cy, float r, int groups) {
  Circle c;
  for (int j = 0; j < n; ++j) {
    const double a = 2.0 * kPi * j / n;
    c.x.push_back(cx + r * static_cast<float>(std::cos(a)));
    c.y.push_back(cy + r * static_cast<float>(std::sin(a)));
    c.ds.push_back(static_cast<float>(2.0 * kPi * r / n));
    c.group.push_back(j * groups / n);
  }
  return c;
}

// fill ρ and u* of domain b's box with a field given by a function of the global node
template <class F>
void fill_box(ibm::Forcing<ts::CpuExec>& ib, int b, F field) {
  ibm::BoxView bx = ib.box();
  const ibm::BoxRect r = ib.rect(b);
  for (int j = 0; j < r.h; ++j)
    for (int i = 0; i < r.w; ++i) {
      const std::int64_t n = b * bx.capacity + static_cast<std::int64_t>(j) * r.w + i;
      float rho, u, v;
      field(r.ox + i, r.oy + j, rho, u, v);
      bx.rho[n] = rho;
      bx.ux[n] = u;
      bx.uy[n] = v;
    }
}

// Σ_grid f·u equals Σ_markers F·U ds when U is u interpolated and f is F·ds spread: spreading is
// the adjoint of interpolation (Peskin 2002, §4, "the same δ_h in both directions"), which makes
// the IB conserve energy and gives the force on the fluid equal and opposite to that on the body.
TEST(Ibm, SpreadIsAdjointOfInterpolate) {
  for (ibm::DeltaKind kind : {ibm::DeltaKind::peskin4, ibm::DeltaKind::roma3}) {
    const int nx = 48, ny = 40, M = 200;
    ibm::IbOptions opt;
    opt.kernel = kind;
    ibm::Forcing<ts::CpuExec> ib(1, nx, ny, M, opt);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> px(3.0f, nx - 4.0f), py(3.0f, ny - 4.0f), val(-1.0f, 1.0f),
        pds(0.3f, 1.2f);
    // random markers anywhere (many share nodes), random weights ds
    std::vector<float> x(M), y(M), ds(M), zero(M, 0.0f);
    std::vector<int> group(M, 0);
    for (int j = 0; j < M; ++j) {
      x[j] = px(rng);
      y[j] = py(rng);
      ds[j] = pds(rng);
    }
    ib.set_layout(0, M, ds.data(), group.data(), 1);
    ib.set_markers(0, x.data(), y.data(), zero.data(), zero.data());
    fill_box(ib, 0, [&](int, int, float& rho, float& u, float& v) {
      rho = 1.0f;
      u = val(rng);
      v = val(rng);
    });
    // interpolate u (f = 0, so U is the interpolated u*)
    std::vector<float> U, V;
    ib.interpolate(U, V);
    // random marker forces, spread with the kernels' spreading functor
    ibm::MarkerView mk = ib.markers();
    ibm::BoxView bx = ib.box();
    for (int j = 0; j < M; ++j) {
      mk.dFx[j] = val(rng);
      mk.dFy[j] = val(rng);
    }
    ts::CpuExec::for_each(1, ibm::SpreadDomain{mk, bx, kind, false});
    double lhs = 0.0, rhs = 0.0, scale = 0.0;
    const ibm::BoxRect r = ib.rect(0);
    for (std::int64_t n = 0; n < static_cast<std::int64_t>(r.w) * r.h; ++n) {
      lhs += static_cast<double>(bx.fx[n]) * bx.ux[n] + static_cast<double>(bx.fy[n]) * bx.uy[n];
      scale += std::fabs(bx.fx[n] * bx.ux[n]) + std::fabs(bx.fy[n] * bx.uy[n]);
    }
    for (int j = 0; j < M; ++j) rhs += (static_cast<double>(mk.dFx[j]) * U[j] + mk.dFy[j] * V[j]) * ds[j];
    std::printf("[adjoint %s] sum_grid f.u = %.9g, sum_markers F.U ds = %.9g\n",
                kind == ibm::DeltaKind::peskin4 ? "peskin4" : "roma3", lhs, rhs);
    EXPECT_NEAR(lhs, rhs, 1e-5 * scale);
  }
}

// spreading conserves force and torque: Σ_grid f = Σ F ds and Σ_grid x × f = Σ X × F ds
// (the kernel's zeroth and first moments), and group_forces() returns minus the marker sums
TEST(Ibm, SpreadConservesForceAndTorque) {
  ibm::Forcing<ts::CpuExec> ib(1, 64, 64, 120, ibm::IbOptions{});
  Circle c = circle(120, 30.3f, 31.7f, 12.0f, 3);
  std::vector<float> zero(120, 0.0f);
  ib.set_layout(0, 120, c.ds.data(), c.group.data(), 3);
  ib.set_markers(0, c.x.data(), c.y.data(), zero.data(), zero.data());
  for (int g = 0; g < 3; ++g) ib.set_torque_point(0, g, 30.0f, 30.0f);
  fill_box(ib, 0, [](int x, int y, float& rho, float& u, float& v) {
    rho = 1.0f;
    u = 0.05f + 0.001f * y;
    v = -0.002f * x;
  });
  ib.solve();
  std::vector<float> Fx, Fy;
  ib.marker_forces(Fx, Fy);
  double sx = 0, sy = 0, st = 0;
  for (int j = 0; j < 120; ++j) {
    sx += Fx[j] * c.ds[j];
    sy += Fy[j] * c.ds[j];
    st += (c.x[j] - 30.0) * Fy[j] * c.ds[j] - (c.y[j] - 30.0) * Fx[j] * c.ds[j];
  }
  ibm::BoxView bx = ib.box();
  const ibm::BoxRect r = ib.rect(0);
  double gx = 0, gy = 0, gt = 0;
  for (int j = 0; j < r.h; ++j)
    for (int i = 0; i < r.w; ++i) {
      const std::int64_t n = static_cast<std::int64_t>(j) * r.w + i;
      gx += bx.fx[n];
      gy += bx.fy[n];
      gt += (r.ox + i - 30.0) * bx.fy[n] - (r.oy + j - 30.0) * bx.fx[n];
    }
  const double fscale = std::fabs(sx) + std::fabs(sy);
  EXPECT_GT(fscale, 1e-2);
  EXPECT_NEAR(gx, sx, 1e-5 * fscale);
  EXPECT_NEAR(gy, sy, 1e-5 * fscale);
  EXPECT_NEAR(gt, st, 1e-5 * std::fabs(st) + 1e-4);
  std::vector<double> gf = ib.group_forces();
  double tx = 0, ty = 0, tt = 0;
  for (int g = 0; g < 3; ++g) {
    tx += gf[g * 3 + 0];
    ty += gf[g * 3 + 1];
    tt += gf[g * 3 + 2];
  }
  EXPECT_NEAR(tx, -sx, 1e-6 * fscale);
  EXPECT_NEAR(ty, -sy, 1e-6 * fscale);
  EXPECT_NEAR(tt, -st, 1e-6 * std::fabs(st) + 1e-6);
}

// group_loads() gives the power sums of the fluid on each group, Pxx = Σ f_x u_x, Pyy = Σ f_y u_y,
// Pxy = Σ (f_x u_y + f_y u_x), f = −F ds, u the markers' wanted velocities. A circle of 3 groups
// whose groups 0 and 1 move rigidly (translation + rotation about their own torque points) and
// whose group 2 markers move each their own way (like a joint arc): the sums equal the host
// marker sums in every group, and, for the rigid groups only, the power Pxx + Pyy equals the link
// form F·V + Tz·ω of the same call's force and torque (Σ f·(V + ω ẑ × r) = F·V + Tz ω)
TEST(Ibm, GroupPowerIsTheMarkerSumAndTheLinkFormOnlyForRigidGroups) {
  const int N = 120;
  ibm::Forcing<ts::CpuExec> ib(1, 64, 64, N, ibm::IbOptions{});
  Circle c = circle(N, 30.3f, 31.7f, 12.0f, 3);
  const float V[3][2] = {{0.02f, -0.01f}, {-0.015f, 0.005f}, {0.01f, 0.012f}};
  const float W[3] = {0.004f, -0.003f, 0.002f};
  const float px[3] = {35.0f, 26.0f, 30.0f}, py[3] = {33.0f, 28.0f, 30.0f};
  std::vector<float> u(N), v(N);
  for (int j = 0; j < N; ++j) {
    const int g = c.group[j];
    // rigid: u = V + ω ẑ × (x − p); group 2 adds to that a velocity of each marker's own
    u[j] = V[g][0] - W[g] * (c.y[j] - py[g]);
    v[j] = V[g][1] + W[g] * (c.x[j] - px[g]);
    if (g == 2) {
      u[j] += 0.03f * std::sin(0.9f * j);
      v[j] += 0.02f * std::cos(1.7f * j + 0.3f);
    }
  }
  ib.set_layout(0, N, c.ds.data(), c.group.data(), 3);
  ib.set_markers(0, c.x.data(), c.y.data(), u.data(), v.data());
  for (int g = 0; g < 3; ++g) ib.set_torque_point(0, g, px[g], py[g]);
  fill_box(ib, 0, [](int x, int y, float& rho, float& uu, float& vv) {
    rho = 1.0f;
    uu = 0.04f + 0.001f * y;
    vv = -0.001f * x;
  });
  ib.solve();
  std::vector<double> gf, gp;
  ib.group_loads(gf, gp);
  ASSERT_EQ(gf.size(), 9u);
  ASSERT_EQ(gp.size(), 9u);
  EXPECT_EQ(gf, ib.group_forces());
  std::vector<float> Fx, Fy;
  ib.marker_forces(Fx, Fy);
  double host[3][3] = {};
  for (int j = 0; j < N; ++j) {
    const double fx = -static_cast<double>(Fx[j]) * c.ds[j], fy = -static_cast<double>(Fy[j]) * c.ds[j];
    double* h = host[c.group[j]];
    h[0] += fx * u[j];
    h[1] += fy * v[j];
    h[2] += fx * v[j] + fy * u[j];
  }
  for (int g = 0; g < 3; ++g) {
    const double* p = &gp[g * 3];
    const double power = p[0] + p[1];
    const double link = gf[g * 3 + 0] * V[g][0] + gf[g * 3 + 1] * V[g][1] + gf[g * 3 + 2] * W[g];
    std::printf("group %d: Pxx %.6e Pyy %.6e Pxy %.6e (host %.6e %.6e %.6e), power %.6e, link form %.6e (lu)\n", g,
                p[0], p[1], p[2], host[g][0], host[g][1], host[g][2], power, link);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[k], host[g][k], 1e-9 * std::fabs(host[g][k]) + 1e-12);
    EXPECT_GT(std::fabs(power), 1e-5);
    EXPECT_GT(std::fabs(p[2]), 1e-5);
    if (g < 2)
      EXPECT_NEAR(power, link, 1e-6 * std::fabs(power));
    else  // the link form misses the work of the markers' own motion
      EXPECT_GT(std::fabs(power - link), 0.1 * std::fabs(power));
  }
}

// markers that move with a uniform flow are already satisfied: the forcing adds nothing
TEST(Ibm, UniformFlowPastCoMovingMarkersFeelsNoForce) {
  for (ibm::DeltaKind kind : {ibm::DeltaKind::peskin4, ibm::DeltaKind::roma3}) {
    ibm::IbOptions opt;
    opt.kernel = kind;
    ibm::Forcing<ts::CpuExec> ib(1, 80, 60, 100, opt);
    Circle c = circle(100, 40.2f, 29.6f, 14.0f, 1);
    const float U0 = 0.07f, V0 = -0.03f;
    std::vector<float> u(100, U0), v(100, V0);
    ib.set_layout(0, 100, c.ds.data(), c.group.data(), 1);
    ib.set_markers(0, c.x.data(), c.y.data(), u.data(), v.data());
    fill_box(ib, 0, [&](int, int, float& rho, float& uu, float& vv) {
      rho = 1.02f;
      uu = U0;
      vv = V0;
    });
    ib.solve();
    std::vector<double> f = ib.group_forces();
    std::printf("[co-moving] Fx = %.3g, Fy = %.3g (lu)\n", f[0], f[1]);
    EXPECT_LT(std::fabs(f[0]), 1e-5);
    EXPECT_LT(std::fabs(f[1]), 1e-5);
  }
}

// after the multi-direct forcing iterations, the velocity interpolated at the markers matches
// the markers' wanted velocity: the no-slip condition. A resting cylinder of 120 markers
// (spacing 0.63 lu) in a shear flow |u*| ≤ 0.08 lu/ts; the slip after K iterations from rest is
// reported, and must fall below 1 % of the flow speed with 30 iterations. With warm start, a
// second step in the same flow starts from the converged force and leaves less slip.
TEST(Ibm, NoSlipAfterForcing) {
  const int N = 120;
  auto run = [&](int iterations, bool warm, int steps) {
    ibm::IbOptions opt;
    opt.iterations = iterations;
    opt.warm_start = warm;
    ibm::Forcing<ts::CpuExec> ib(1, 80, 80, N, opt);
    Circle c = circle(N, 40.3f, 39.8f, 12.0f, 1);
    std::vector<float> zero(N, 0.0f);
    ib.set_layout(0, N, c.ds.data(), c.group.data(), 1);
    ib.set_markers(0, c.x.data(), c.y.data(), zero.data(), zero.data());
    fill_box(ib, 0, [](int, int y, float& rho, float& u, float& v) {
      rho = 1.0f;
      u = 0.05f + 0.001f * (y - 40);
      v = 0.01f;
    });
    for (int s = 0; s < steps; ++s) ib.solve();
    std::vector<float> U, V;
    ib.interpolate(U, V);
    double slip = 0.0;
    for (int j = 0; j < N; ++j) slip = std::max(slip, std::hypot(static_cast<double>(U[j]), V[j]));
    return slip;
  };
  const double u_ref = 0.08;
  const double s0 = run(1, false, 1), s4 = run(4, false, 1), s30 = run(30, false, 1);
  const double w2 = run(4, true, 2), w5 = run(4, true, 5);
  std::printf("[no-slip] max slip / u_ref: 1 it %.3g, 4 it %.3g, 30 it %.3g; warm 4 it x 2 steps %.3g, x 5 %.3g\n",
              s0 / u_ref, s4 / u_ref, s30 / u_ref, w2 / u_ref, w5 / u_ref);
  EXPECT_LT(s4, s0);
  EXPECT_LT(s30, s4);
  EXPECT_LT(s30, 0.01 * u_ref);
  EXPECT_LT(w2, s4);
  EXPECT_LT(w5, w2);
  EXPECT_LT(w5, 0.01 * u_ref);
}

// Why the implicit coupling's default forcing starts every step from zero (fsi
// EpisodeConfig::ib_warm_start, COUPLING.md "Resolution and step study of the calibrated trout"):
// from zero, a step's marker forces are a function of that step's markers and fluid alone;
// warm-started they depend on how many steps the marker pattern has persisted. Two flanks of a
// thin plate 1 lu apart (groups 0 and 1, 0.8 lu spacing) are wanted to slide against each other
// (±0.01 lu/ts) in fluid at rest, 8 iterations per step, the same fluid every step. Measured:
// warm-started, the flank load grows from 3.37 to 5.29 lu over 50 steps (5.36 after 1000, the
// exact fixed point) and the slip falls from 0.0053 to 0.00022 lu/ts; from zero every step gives
// 3.37. In an episode the same persistence is set by dt and the iteration count together, which
// is consistent with the warm-started trout converging with neither. This test does not
// reproduce the trout's impossible Froude efficiencies; it checks the property the default
// relies on.
TEST(Ibm, FromZeroAStepsForcesDoNotDependOnTheStepsBefore) {
  const int per_row = 40, N = 2 * per_row;
  Circle c;  // two rows (groups 0 and 1), 1 lu apart, 0.8 lu spacing
  std::vector<float> u, v(N, 0.0f);
  for (int row = 0; row < 2; ++row)
    for (int j = 0; j < per_row; ++j) {
      c.x.push_back(20.3f + 0.8f * j);
      c.y.push_back(30.2f + 1.0f * row);
      c.ds.push_back(0.8f);
      c.group.push_back(row);
      u.push_back(row == 0 ? 0.01f : -0.01f);
    }
  auto run = [&](bool warm, int steps, double& load, double& box_force, double& slip) {
    ibm::IbOptions opt;
    opt.iterations = 8;
    opt.warm_start = warm;
    ibm::Forcing<ts::CpuExec> ib(1, 80, 60, N, opt);
    ib.set_layout(0, N, c.ds.data(), c.group.data(), 2);
    ib.set_markers(0, c.x.data(), c.y.data(), u.data(), v.data());
    for (int s = 0; s < steps; ++s) {
      fill_box(ib, 0, [](int, int, float& rho, float& uu, float& vv) {
        rho = 1.0f;
        uu = 0.0f;
        vv = 0.0f;
      });
      ib.solve();
    }
    const std::vector<double> f = ib.group_forces();
    load = std::fabs(f[0]);  // Fx on the first flank (the second has −Fx by symmetry)
    ibm::BoxView bx = ib.box();
    const ibm::BoxRect r = ib.rect(0);
    box_force = 0.0;
    for (std::int64_t n = 0; n < static_cast<std::int64_t>(r.w) * r.h; ++n)
      box_force = std::max(box_force, static_cast<double>(std::fabs(bx.fx[n])));
    std::vector<float> U, V;
    ib.interpolate(U, V);
    slip = 0.0;
    for (int j = 0; j < N; ++j) slip = std::max(slip, std::fabs(static_cast<double>(U[j] - u[j])));
  };
  double l1, b1, s1, l50, b50, s50, z1, zb1, zs1, z50, zb50, zs50;
  run(true, 1, l1, b1, s1);
  run(true, 50, l50, b50, s50);
  run(false, 1, z1, zb1, zs1);
  run(false, 50, z50, zb50, zs50);
  std::printf("[warm start] flank load |Fx| (lu): warm 1 step %.4g, 50 steps %.4g; from zero 1 step %.4g, 50 steps %.4g\n"
              "             max |f| in the box: %.4g, %.4g; %.4g, %.4g; max slip: %.3g, %.3g; %.3g, %.3g\n",
              l1, l50, z1, z50, b1, b50, zb1, zb50, s1, s50, zs1, zs50);
  EXPECT_NEAR(l1, z1, 1e-6 * z1);     // the first step is the same either way
  EXPECT_NEAR(z50, z1, 1e-5 * z1);    // from zero: the step alone
  EXPECT_NEAR(zs50, zs1, 1e-5);
  EXPECT_GT(l50, 1.3 * l1);           // warm-started: the history (measured 1.57x)
  EXPECT_LT(s50, 0.1 * s1);           // ... which is a better-converged no-slip (measured 0.042x)
  EXPECT_GT(b50, 1.3 * b1);           // and the fluid gets the larger force too (1.63x)
}

}  // namespace

namespace {

// the box force density of domain 0 at global node (i, j), 0 outside the box
float box_fx_at(ibm::Forcing<ts::CpuExec>& ib, int i, int j) {
  const ibm::BoxRect r = ib.rect(0);
  if (i < r.ox || j < r.oy || i >= r.ox + r.w || j >= r.oy + r.h) return 0.0f;
  return ib.box().fx[static_cast<std::int64_t>(j - r.oy) * r.w + (i - r.ox)];
}

}  // namespace

// set_weights (a bending body's joint arcs, fsi/marker_layout.h): a marker of weight 0 spreads
// nothing and adds nothing to its group's force, so the forcing equals that of the layout without
// it, bit for bit; new weights keep the warm-start forces (set_layout resets them), and
// reset_forces zeroes them.
TEST(Ibm, AMarkerOfZeroWeightIsAbsentAndNewWeightsKeepTheWarmStart) {
  const int N = 96;
  const Circle c = circle(N, 40.3f, 39.8f, 12.0f, 4);
  auto fluid = [](int, int y, float& rho, float& u, float& v) {
    rho = 1.0f;
    u = 0.05f + 0.001f * (y - 40);
    v = 0.01f;
  };
  ibm::IbOptions opt;
  opt.iterations = 4;
  opt.warm_start = true;
  // every 8th marker (none of them the circle's extremes in x or y) at weight 0 …
  std::vector<float> w = c.ds;
  Circle kept;
  for (int j = 0; j < N; ++j) {
    if (j % 8 == 3) {
      w[j] = 0.0f;
      continue;
    }
    kept.x.push_back(c.x[j]);
    kept.y.push_back(c.y[j]);
    kept.ds.push_back(c.ds[j]);
    kept.group.push_back(c.group[j]);
  }
  const int n_kept = static_cast<int>(kept.x.size());
  std::vector<float> zero(N, 0.0f);
  ibm::Forcing<ts::CpuExec> with(1, 80, 80, N, opt), without(1, 80, 80, N, opt);
  with.set_layout(0, N, c.ds.data(), c.group.data(), 4);
  with.set_weights(0, w.data());
  with.set_markers(0, c.x.data(), c.y.data(), zero.data(), zero.data());
  without.set_layout(0, n_kept, kept.ds.data(), kept.group.data(), 4);
  without.set_markers(0, kept.x.data(), kept.y.data(), zero.data(), zero.data());
  for (int s = 0; s < 3; ++s) {
    fill_box(with, 0, fluid);
    fill_box(without, 0, fluid);
    with.solve();
    without.solve();
  }
  // … is absent: the same group forces and box forces
  const std::vector<double> fa = with.group_forces(), fb = without.group_forces();
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t k = 0; k < fa.size(); ++k) EXPECT_EQ(fa[k], fb[k]) << "group force " << k;
  double fmax = 0.0;
  for (int j = 20; j < 60; ++j)
    for (int i = 20; i < 60; ++i) {
      ASSERT_EQ(box_fx_at(with, i, j), box_fx_at(without, i, j)) << "node " << i << ", " << j;
      fmax = std::max(fmax, static_cast<double>(std::fabs(box_fx_at(with, i, j))));
    }
  EXPECT_GT(fmax, 1e-3);  // there is a force to compare

  // new weights keep the warm start: setting the same weights again changes nothing, while a
  // new layout (which starts from zero forces) does
  ibm::Forcing<ts::CpuExec> again(1, 80, 80, N, opt), reset(1, 80, 80, N, opt), zeroed(1, 80, 80, N, opt);
  for (auto* ib : {&again, &reset, &zeroed}) {
    ib->set_layout(0, N, c.ds.data(), c.group.data(), 4);
    ib->set_weights(0, w.data());
    ib->set_markers(0, c.x.data(), c.y.data(), zero.data(), zero.data());
    for (int s = 0; s < 3; ++s) {
      fill_box(*ib, 0, fluid);
      ib->solve();
    }
  }
  again.set_weights(0, w.data());
  reset.set_layout(0, N, c.ds.data(), c.group.data(), 4);
  reset.set_weights(0, w.data());
  zeroed.reset_forces(0, 0, N);  // zeroing every marker's warm-start force is a fresh start
  for (auto* ib : {&again, &reset, &zeroed}) {
    ib->set_markers(0, c.x.data(), c.y.data(), zero.data(), zero.data());
    fill_box(*ib, 0, fluid);
    ib->solve();
  }
  with.set_markers(0, c.x.data(), c.y.data(), zero.data(), zero.data());
  fill_box(with, 0, fluid);
  with.solve();
  const std::vector<double> fw = with.group_forces(), fg = again.group_forces(), fr = reset.group_forces();
  for (std::size_t k = 0; k < fw.size(); ++k) EXPECT_EQ(fg[k], fw[k]) << "group force " << k;
  double diff = 0.0;
  for (std::size_t k = 0; k < fw.size(); ++k) diff = std::max(diff, std::fabs(fr[k] - fw[k]) / (std::fabs(fw[k]) + 1e-12));
  EXPECT_GT(diff, 1e-3) << "a reset layout should start from zero forces";
  const std::vector<double> fz = zeroed.group_forces();
  for (std::size_t k = 0; k < fr.size(); ++k) EXPECT_EQ(fz[k], fr[k]) << "group force " << k;
  EXPECT_THROW(zeroed.reset_forces(0, N - 2, 3), std::out_of_range);
  // a negative or non-finite weight is refused
  std::vector<float> bad = w;
  bad[5] = -0.1f;
  EXPECT_THROW(with.set_weights(0, bad.data()), std::invalid_argument);
}
