// Diagnostics of the prescribed-kinematics swimmer (docs/COUPLING.md, "Why the prescribed
// swimmer hardly advances"): the Kern & Koumoutsakos carangiform wave on the trout, CPU, 40 lu/L.
//
// What they pin:
//  - held fish (centre of mass held, the wave's recoil as in vacuum): the fluid's mean axial
//    force points to the head (thrust). At zero forward speed any head-to-tail travelling wave
//    must thrust (Lighthill 1960, J. Fluid Mech. 9, 305; Borazjani & Sotiropoulos 2008,
//    J. Exp. Biol. 211, 1541: the net force at St above the self-propulsion St* is thrust).
//    At the default (acoustic-scaling) time step, 1 lu/ts = 1 m/s at every resolution, the flow
//    round the thin tail tip reaches 2–3× the tail speed (0.126 m/s), |u| > 0.3 lu/ts, Ma ≈ 0.5,
//    within ~0.75 s, and the mean force is not reliably thrust; at a 4× smaller time step
//    (time_step_scale 0.25) it stays below the lattice limit and thrusts.
//  - the free fish with the Roma 3-point kernel advances at 40 lu/L (its tail amplitude, 4 lu,
//    is wider than that kernel's 3-lu support);
//  - at the default resolution (100 lu/L, the small test domain) the free fish advances with the
//    default Peskin 4-point kernel; at 40 lu/L it stays within ~1 mm of its start, the mean axial
//    force turning from thrust to drag and back with a 2–3 s period while |U| < 2 mm/s
//    (COUPLING.md).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>

#include "coarse_episode.h"
#include "fsi/episode.h"
#include "fsi/trout_body.h"

namespace {

const int kOneThread = fsi_test::one_thread();

// the coarse episode of the coupling tests with the prescribed wave (2 Hz, λ = L, A(L) = 0.1 L,
// amplitude ramp 0.5 s)
fsi::EpisodeConfig coarse(double duration_s) {
  fsi::EpisodeConfig c = fsi_test::coarse(duration_s);
  c.prescribed.enabled = true;
  return c;
}

using fsi_test::trout;

// The trout with its centre of mass held: it is stepped without the fluid loads (so it moves
// exactly as the prescribed wave moves it in vacuum, recoil included, COM fixed), and the sum of
// the fluid's axial loads of every step is kept.
class HeldTrout final : public fsi_test::WrappedTrout {
 public:
  using WrappedTrout::WrappedTrout;
  void step(double dt_s, const double* u, const fsi::LinkLoadsSI& loads) override {
    double fx = 0.0;
    for (double f : loads.fx_n) fx += f;
    t_s_ += dt_s;
    fx_.push_back(fx);
    t_.push_back(t_s_);
    fsi::LinkLoadsSI none = loads;
    for (auto* v : {&none.fx_n, &none.fy_n, &none.tz_nm})
      for (double& x : *v) x = 0.0;
    b_->step(dt_s, u, none);
  }
  // mean axial fluid force over (t0, t1] [N]; < 0: toward −x, the fish's head
  double mean_fx(double t0, double t1) const {
    double s = 0.0;
    int n = 0;
    for (std::size_t k = 0; k < t_.size(); ++k)
      if (t_[k] > t0 && t_[k] <= t1 + 1e-12) {
        s += fx_[k];
        ++n;
      }
    return n > 0 ? s / n : NAN;
  }

 private:
  std::vector<double> fx_, t_;
  double t_s_ = 0.0;
};

fsi::EpisodeDrive prescribed_drive() {
  fsi::EpisodeDrive d{muscle::parse_mode("60-41-220")};
  d.prescribed = true;
  return d;
}

// the free fish of episode c driven by the wave: how far its centre of mass moved along x [m]
// (forward is −x), its x velocity at the end [m/s], and the episode's result
struct FreeRun {
  double dx_m = 0.0, u_m_s = 0.0;
  fsi::EpisodeResult result;
};
FreeRun run_free(const fsi::EpisodeConfig& c) {
  std::vector<std::unique_ptr<fsi::BodyPort>> bodies;
  bodies.push_back(trout(c));
  double x0, y0, u0, v0;
  bodies[0]->com(x0, y0, u0, v0);
  fsi::EpisodeBatch batch(c, std::move(bodies), {prescribed_drive()});
  while (batch.step()) {
  }
  FreeRun f;
  f.result = batch.results()[0];
  double x, y, v;
  batch.body(0).com(x, y, f.u_m_s, v);
  f.dx_m = x - x0;
  return f;
}

TEST(PrescribedSwimmer, HeldFishThrustsAtAQuarterTimeStep) {
  // 1.0 s at a quarter of the acoustic-scaling time step (0.625 ms, 1600 steps): the held fish
  // runs past the ramp without the tail-tip flow passing |u| = 0.3 lu/ts, and the mean axial
  // force of the ramp and of the first full-amplitude cycle is thrust (measured −4.7e-5 and
  // −1.9e-5 N with the marker layout of 0.8.0; −5.2e-5 and −5.7e-5 N before, marker_layout.h). At the default step the same fish gets +5e-6 N (drag) over 0.1–0.6 s in this
  // domain and hits the lattice limit at ~0.75 s: the lattice Mach number of the tail (0.22,
  // tip flow ~0.5) spoils the thrust (COUPLING.md). A tenth of the measured thrust is the bound;
  // the sign is the point.
  auto c = coarse(1.0);
  c.time_step_scale = 0.25;
  auto held = std::make_unique<HeldTrout>(trout(c));
  HeldTrout* h = held.get();
  std::vector<std::unique_ptr<fsi::BodyPort>> bodies;
  bodies.push_back(std::move(held));
  fsi::EpisodeBatch batch(c, std::move(bodies), {prescribed_drive()});
  EXPECT_NEAR(batch.units().dt_s, 0.25 * 2.5e-3, 1e-12);
  while (batch.step()) {
  }
  auto r = batch.results()[0];
  const double f1 = h->mean_fx(0.0, 0.5), f2 = h->mean_fx(0.5, 1.0);
  std::printf("held prescribed fish at dt/4: mean axial force %+.3e N (ramp), %+.3e N (2nd cycle), status %s %s\n",
              f1, f2, sweep::status_name(r.status), r.message.c_str());
  ASSERT_EQ(r.status, sweep::Status::ok) << r.message;
  EXPECT_LT(f1, -3e-6);
  EXPECT_LT(f2, -3e-6);
}

TEST(PrescribedSwimmer, FreeFishAdvancesWithTheNarrowKernel) {
  // The stall at 40 lu/L comes from the tail being narrower than the IB kernel: its amplitude
  // (0.1 L = 4 lu) equals the Peskin 4-point kernel's support (4 lu), so the tail sheds no
  // wake. With the Roma 3-point kernel (support 3 lu) at the same resolution the free fish
  // keeps its thrust and accelerates (measured: 1.0 / 2.0 / 4.1 mm after 1.5 / 2 / 3 s at the
  // default step, 6.1 mm at dt/4), as the Peskin 4-point fish does at 120 lu/L (COUPLING.md).
  // Bound: 2.5 mm forward in 3 s (the thrust of ~1.5e-5 N on 10.9 g gives ~5 mm) and a forward
  // speed at the end; published self-propelled swimmers reach a large fraction of the wave speed
  // at steady state, which this 3 s start does not reach (Carling, Williams & Bowtell 1998).
  // The diagnosis was made on SPEC's heavy slab fish (1 mm, mass ratio 19, the default), which this
  // test pins; a neutrally buoyant fish swims 5x further here but its fluid passes |u| = 0.3 lu/ts
  // at 2.98 s in this 5 L × 2.5 L box at 40 lu/L (22 mm forward by then)
  auto c = coarse(3.0);
  c.ib_kernel = fsi::IbKernel::peskin3;
  c.fluid_depth_m = 1.0e-3;
  const FreeRun f = run_free(c);
  std::printf("free prescribed fish, Roma 3-point kernel, 3 s: COM moved %+.3f mm along x (forward is -x), "
              "U %.2f mm/s, u_cruise %.4f BL/s, %s\n",
              f.dx_m * 1e3, -f.u_m_s * 1e3,
              f.result.metrics[static_cast<std::size_t>(fsi::metric_index("u_cruise_bl_s"))],
              sweep::status_name(f.result.status));
  ASSERT_EQ(f.result.status, sweep::Status::ok) << f.result.message;
  EXPECT_LT(f.dx_m, -2.5e-3);
  EXPECT_LT(f.u_m_s, -1e-3);
}

TEST(PrescribedSwimmer, FreeFishAdvancesAtTheDefaultResolution) {
  // The acceptance test of the fix (COUPLING.md): at the default resolution (100 lu/L) and step
  // (time_step_scale 0.5), in water with the episode's MRT energy-flux rate and subgrid model,
  // the free fish of the same wave advances (in the 15 L × 5 L domain 6.1 mm after 2 s, 15.5 mm/s
  // at 6 s). At 40 lu/L it stays within ~1 mm of its start: the tail's excursion (4 lu) is no
  // wider than the Peskin kernel. Self-propelled carangiform swimmers reach
  // a large fraction of the wave speed f·λ = 0.2 m/s at steady state (Carling, Williams & Bowtell
  // 1998, J. Exp. Biol. 201, 3143: 0.77 of it, 2D anguilliform). Measured: 6.1 mm in 2 s (a
  // neutrally buoyant fish, body_fluid_mass_ratio 1 with load_relaxation auto: 35.3 mm); the
  // published-speed comparison is Eel2dValidation. The test asks for the direction and > 3 mm.
  const auto c = fsi_test::at_default_resolution(coarse(2.0));
  const FreeRun f = run_free(c);
  std::printf("free prescribed fish, 100 lu/L, 2 s: COM moved %+.3f mm along x (forward is -x), u_cruise %.4f BL/s, %s\n",
              f.dx_m * 1e3, f.result.metrics[static_cast<std::size_t>(fsi::metric_index("u_cruise_bl_s"))],
              sweep::status_name(f.result.status));
  EXPECT_EQ(f.result.status, sweep::Status::ok) << f.result.message;
  EXPECT_LT(f.dx_m, -3e-3);
}

}  // namespace
