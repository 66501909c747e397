// The calibrated trout (studies/models/trout_calibrated.json, docs/COUPLING.md "The calibrated
// trout"): what the calibration changes is the body wave. With SPEC's layout (myomeres to the
// tail tip) and the whole-section spine, the muscle-driven body bends in a standing flap; the
// passive caudal region and the softer spine make the same pattern bend in a travelling wave of
// about a trout's length. The 10 s, 100 lu/L calibration runs themselves (σ = 2.2 kPa with
// 0.6.0's forcing: St 0.98, tail excursion 0.19 L, 0.39 BL/s for 60-41-220) take ~14 min of CPU
// each and are not CI tests; this checks
// their mechanism at 40 lu/L, 2 s, in water, neutrally buoyant, strongly coupled.
//
// Reference: rainbow trout, λ = 1.43 L^0.83 (L in cm) = 0.97 L for a 10 cm fish, a phase span of
// ≈ 186° over the posterior half (Webb, Kostecki & Stevens 1984, J. Exp. Biol. 109, 77).
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "coarse_episode.h"
#include "fsi/episode.h"
#include "fsi/trout_body.h"

namespace {

const int kOneThread = fsi_test::one_thread();

nlohmann::json calibrated_model() {
  const std::string path = std::string(TROUTSWEEP_SOURCE_DIR) + "/studies/models/trout_calibrated.json";
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return nlohmann::json::parse(in);
}

// the calibration's episode on the test's domain: neutrally buoyant (body_fluid_mass_ratio 1),
// strongly coupled
fsi::EpisodeConfig calibrated_episode(fsi::EpisodeConfig c) {
  c.fluid_depth_m.reset();
  c.coupling = fsi::Coupling::implicit;
  return c;
}

fsi::EpisodeResult run_60_41_220(const nlohmann::json& model) {
  fsi::EpisodeConfig c = calibrated_episode(fsi_test::coarse(2.0));
  c.viscosity_m2_s = 1.0e-6;  // water, as the calibration
  std::vector<std::unique_ptr<fsi::BodyPort>> bodies;
  bodies.push_back(fsi_test::trout(c, model));
  fsi::EpisodeBatch batch(c, std::move(bodies), {fsi::EpisodeDrive{muscle::parse_mode("60-41-220")}});
  while (batch.step()) {
  }
  return batch.results()[0];
}

using fsi_test::metric;

TEST(CalibratedTrout, TheModelFileHoldsTheDocumentedCalibration) {
  const nlohmann::json j = calibrated_model();
  const body::Model m = fsi::episode_model(j, "trout_calibrated.json");
  EXPECT_DOUBLE_EQ(m.muscle_stress_pa, 2200.0);
  EXPECT_DOUBLE_EQ(m.muscle_start_l, 0.25);
  EXPECT_DOUBLE_EQ(m.muscle_length_l, 0.085);
  EXPECT_DOUBLE_EQ(m.stiffness_scale, 0.1);
  EXPECT_DOUBLE_EQ(m.damping_time_s, 0.03);
  // the last myomere ends before the tail tip: a passive caudal region of 0.155 L
  EXPECT_NEAR(1.0 - (m.muscle_start_l + 7 * m.muscle_length_l), 0.155, 1e-12);
}

TEST(CalibratedTrout, ItsBodyWaveTravelsWhereTheSpecBodyFlaps) {
  // the calibrated specific stress on SPEC's default body too, so that only the body differs
  const nlohmann::json cal_model = calibrated_model();
  const fsi::EpisodeResult spec = run_60_41_220({{"muscles", {{"stress_pa", cal_model["muscles"]["stress_pa"]}}}});
  const fsi::EpisodeResult cal = run_60_41_220(cal_model);
  ASSERT_EQ(spec.status, sweep::Status::ok) << spec.message;
  ASSERT_EQ(cal.status, sweep::Status::ok) << cal.message;
  const double span_spec = metric(spec, "body_wave_phase_span_deg");
  const double span_cal = metric(cal, "body_wave_phase_span_deg");
  const double lambda_cal = metric(cal, "body_wavelength_l");
  std::printf("phase span over the posterior half: SPEC body %.1f deg (wavelength %.2f L), calibrated %.1f deg "
              "(%.2f L); tail excursion %.3f / %.3f L\n",
              span_spec, metric(spec, "body_wavelength_l"), span_cal, lambda_cal,
              metric(spec, "tail_excursion_pp_l"), metric(cal, "tail_excursion_pp_l"));
  // measured: SPEC body 46°, 3.9 L; calibrated 171°, 1.05 L (2026-12-16, 0.5.0's forcing, 4 kPa);
  // 0.6.0 (8 IB iterations from zero, 2.2 kPa): 45°, 4.0 L; 211°, 0.85 L; excursions 0.11 / 0.14 L
  EXPECT_LT(span_spec, 90.0) << "SPEC's body was measured to flap nearly in phase";
  EXPECT_GT(span_cal, 140.0) << "the calibrated body's wave should travel (trout: ~186 deg)";
  EXPECT_GT(lambda_cal, 0.7);
  EXPECT_LT(lambda_cal, 1.4);
  // both beat their tails; the calibration is not a smaller beat
  EXPECT_GT(metric(cal, "tail_excursion_pp_l"), 0.10);
}

TEST(CalibratedTrout, ASymmetricPatternKeepsCourseOverItsFirstCycles) {
  // 60-41-220 is left–right symmetric: the left side repeats the right side's excitation half a
  // cycle later, so over whole cycles neither side dominates; only the start breaks the symmetry
  // (the right side fires first). The calibrated trout at the default 100 lu/L in water,
  // neutrally buoyant and strongly coupled, is the configuration in which the fish really swims
  // (at 40 lu/L it hardly advances, and a fish that does not swim is no test of its course), in
  // the small test domain, for 2 cycles. Measured (0.8.0): advance 0.0733 L, heading +0.229°,
  // drift +0.0008 L, marker gap 0.777 lu (0.7.0, open joints: 0.0733 L, +0.271°, +0.0008 L).
  // Tolerance: the cycle-mean heading within 2° of the initial heading and the lateral drift
  // within 0.01 L after 2 cycles, while the fish advances by more than 0.03 L. In the full
  // domain the 10 s run measured +0.27° and 0.0006 L at 1 s (cycle-mean heading −2.5° over the
  // first cycle, the start's asymmetry, then +0.3°, −0.1°, +1.8°). Not covered: from the 4th
  // cycle on the same fish turns steadily at 100 lu/L, +38° in 10 s (+1° at 150 lu/L; a known
  // limit, docs/COUPLING.md "The calibration with the 0.6.0 forcing").
  const fsi::EpisodeConfig c = calibrated_episode(fsi_test::at_default_resolution(fsi_test::coarse(1.0)));
  std::vector<std::unique_ptr<fsi::BodyPort>> bodies;
  bodies.push_back(fsi_test::trout(c, calibrated_model()));
  double x0, y0, u0, v0;
  bodies[0]->com(x0, y0, u0, v0);
  fsi::EpisodeBatch batch(c, std::move(bodies), {fsi::EpisodeDrive{muscle::parse_mode("60-41-220")}});
  while (batch.step()) {
  }
  const fsi::EpisodeResult r = batch.results()[0];
  ASSERT_EQ(r.status, sweep::Status::ok) << r.message;
  double x, y, u, v;
  batch.body(0).com(x, y, u, v);
  const double advance_l = (x0 - x) / 0.1;  // heading −x
  std::printf("symmetric pattern, calibrated trout, 2 cycles at 100 lu/L: advance %.4f L, U_mean %.4f BL/s, heading "
              "change %+.3f deg, lateral drift %+.5f L, largest marker gap %.3f lu\n",
              advance_l, metric(r, "u_mean_bl_s"), metric(r, "heading_change_deg"), metric(r, "lateral_drift_bl"),
              metric(r, "marker_gap_max_lu"));
  EXPECT_GT(advance_l, 0.03);
  // SPEC §2: the markers keep their spacing on the swimming (bent) body
  EXPECT_LE(metric(r, "marker_gap_max_lu"), 1.0);
  EXPECT_GT(metric(r, "marker_gap_max_lu"), 0.5);
  EXPECT_LT(std::abs(metric(r, "heading_change_deg")), 2.0);
  EXPECT_LT(std::abs(metric(r, "lateral_drift_bl")), 0.01);
}

TEST(CalibratedTrout, ASwimmerReachingTheLeftWallEndsAsHitWallAndItsDomainStops) {
  // SPEC §6: an episode ends when the snout reaches the left wall. The calibrated trout (the
  // configuration of the test above, which advances 0.073 L in 2 cycles) starts with its snout
  // 0.01 L outside the wall margin (wall_margin_l 0.2 L); a passive fish shares the batch. The
  // swimmer must end as hit_wall within 0.5 s, with a message naming the wall; its domain is
  // then frozen (its fields do not change any more) while the other episode runs to the end, ok.
  fsi::EpisodeConfig c = calibrated_episode(fsi_test::at_default_resolution(fsi_test::coarse(0.5)));
  c.snout_x_l = c.wall_margin_l + 0.01;
  std::vector<std::unique_ptr<fsi::BodyPort>> bodies;
  bodies.push_back(fsi_test::trout(c, calibrated_model()));
  bodies.push_back(fsi_test::trout(c, calibrated_model()));
  fsi::EpisodeDrive swim{muscle::parse_mode("60-41-220")}, rest = swim;
  rest.passive = true;
  fsi::EpisodeBatch batch(c, std::move(bodies), {swim, rest});
  // the density: the velocity of fields() includes half the IB force of the latest forcing, which
  // is still evaluated (on the frozen state) for the ended domain's last markers
  std::vector<float> rho_at_end;
  double t_end = -1.0;
  while (batch.step()) {
    if (t_end < 0.0 && !batch.running(0)) {
      t_end = batch.time_s();
      rho_at_end = batch.fluid().fields(0).rho;
    }
  }
  const auto r = batch.results();
  std::printf("swimmer: %s at %.3f s: %s; resting fish: %s after %.2f s\n", sweep::status_name(r[0].status), t_end,
              r[0].message.c_str(), sweep::status_name(r[1].status), r[1].simulated_s);
  EXPECT_EQ(r[0].status, sweep::Status::hit_wall) << r[0].message;
  EXPECT_NE(r[0].message.find("the body reached a wall"), std::string::npos) << r[0].message;
  EXPECT_GT(t_end, 0.0);
  EXPECT_LT(t_end, 0.5);
  EXPECT_EQ(r[1].status, sweep::Status::ok) << r[1].message;
  EXPECT_NEAR(r[1].simulated_s, 0.5, 1e-9);
  ASSERT_FALSE(rho_at_end.empty());
  const std::vector<float> rho_now = batch.fluid().fields(0).rho;
  ASSERT_EQ(rho_now.size(), rho_at_end.size());
  std::size_t changed = 0;
  for (std::size_t k = 0; k < rho_now.size(); ++k) changed += rho_now[k] != rho_at_end[k];
  EXPECT_EQ(changed, 0u) << "the ended episode's fluid was still advanced";
}

}  // namespace
