// Validation of the self-propelled swimmer against a published forward speed (issue 4, item 5):
// the 2D eel of Bhalla, Bale, Griffith & Patankar (2013, J. Comput. Phys. 250, 446), run as a
// validation case by Zhang, Pan, Chao & Zhang (2018, Phys. Fluids 30, 071902, §II.D), who report
// a mean forward speed U_0 = 0.61 L/T for it (T the undulation period).
//
// Case (studies/swimmers/eel2d_{model,episode}.json): half-width w = sqrt(2 w_h s − s²) for
// s < s_h, w_h (L − s)/(L − s_h) beyond, w_h = s_h = 0.04 L; midline y = A(s) sin 2π(s/L − t/T),
// A(s) = 0.125 L (s/L + 0.03125)/1.03125; Re = V_max L/ν = 5609 with V_max = 2π A(L)/T
// (ν = 2.8004e-6 m²/s for L = 0.1 m, T = 0.5 s); neutrally buoyant; free to translate and turn.
//
// Measured here (CPU, 100 lu/L, the episode defaults), with the marker layout of 0.7.0: the
// 15 L × 5 L domain for 10 cycles gave 0.244, 0.342, 0.404, 0.440, 0.462, 0.474, 0.481, 0.485,
// 0.487 L/T over cycles 2–10, Aitken extrapolation 0.488 L/T: 20 % below the reference. In the
// smaller domain of this test the first five cycles agreed with the big domain to 0.1 %, and the
// extrapolation from cycles 3–5 gave 0.493 L/T. With the closed joints of 0.8.0 (markers at the
// links' ends and on the joints' convex arcs, marker_layout.h) this test gives 0.455 L/T (−25 %;
// the end markers alone 0.473), and the same at 150 lu/L gives 0.519 L/T (−15 %): the speed rises
// towards the reference with resolution. At 40 lu/L (eel thickness 3.2 lu, tail amplitude 5 lu,
// about the kernel's 4-lu support) the eel reached only 0.14 L/T (COUPLING.md): 100 lu/L is
// about the coarsest resolution at which it swims at all like the reference.
//
// Tolerance: ±30 % of 0.61 L/T (the measured −25 % at 100 lu/L, a diffuse-interface IB with a
// half-width of 4 lu against the reference's adaptive, body-resolving grid; the reference value
// itself is read from a secondary transcription of Zhang et al. 2018, see COUPLING.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "coarse_episode.h"
#include "fsi/episode.h"
#include "fsi/trout_body.h"

namespace {

const int kOneThread = fsi_test::one_thread();

nlohmann::json read_json(const std::string& rel) {
  std::ifstream in(std::string(TROUTSWEEP_SOURCE_DIR) + "/" + rel);
  EXPECT_TRUE(in.good()) << rel;
  return nlohmann::json::parse(in);
}

TEST(Eel2dValidation, CruisingSpeedIsWithin30PercentOfThePublishedOne) {
  constexpr double kPublishedLPerT = 0.61;  // Zhang et al. 2018, §II.D (Bhalla et al. 2013's eel)
  nlohmann::json ej = read_json("studies/swimmers/eel2d_episode.json");
  // the test's smaller domain and five cycles (the case file: 15 L × 5 L, ten cycles)
  ej["duration_s"] = 2.5;
  ej["domain_length_l"] = 5.0;
  ej["domain_height_l"] = 2.5;
  ej["snout_x_l"] = 2.5;
  ej["backend"] = "cpu";
  const fsi::EpisodeConfig c = fsi::parse_episode_config(ej, "eel2d_episode.json");
  const body::Model m = fsi::episode_model(read_json("studies/swimmers/eel2d_model.json"), "eel2d_model.json");
  std::vector<std::unique_ptr<fsi::BodyPort>> bodies;
  bodies.push_back(std::make_unique<fsi::TroutBody>(m, fsi::initial_placement(c, m.length_m)));
  fsi::EpisodeDrive drive;
  drive.prescribed = true;
  fsi::EpisodeBatch batch(c, std::move(bodies), {drive});
  EXPECT_NEAR(batch.body_fluid_mass_ratio(0), 1.0, 2e-3);  // neutrally buoyant, as the reference
  while (batch.step()) {
  }
  const fsi::EpisodeResult r = batch.results()[0];
  ASSERT_EQ(r.status, sweep::Status::ok) << r.message;
  const std::vector<fsi::CycleSpeed> cyc = batch.cycle_speeds(0);
  ASSERT_EQ(cyc.size(), 5u);
  const double T = 0.5, L = 0.1;
  for (std::size_t k = 0; k < cyc.size(); ++k) std::printf("cycle %zu: %.4f L/T\n", k + 1, cyc[k].u_m_s * T / L);
  // accelerating towards a cruise: the speed rises in every cycle by less than in the one before
  for (std::size_t k = 2; k < cyc.size(); ++k) {
    EXPECT_GT(cyc[k].u_m_s, cyc[k - 1].u_m_s) << "cycle " << k + 1;
    EXPECT_LT(cyc[k].u_m_s - cyc[k - 1].u_m_s, cyc[k - 1].u_m_s - cyc[k - 2].u_m_s) << "cycle " << k + 1;
  }
  const double u_inf = fsi::extrapolated_cruise_m_s(cyc) * T / L;
  std::printf("2D eel, 100 lu/L: cruise %.4f L/T (Aitken, cycles 3-5) vs published %.2f L/T: %+.1f %%\n", u_inf,
              kPublishedLPerT, 100.0 * (u_inf / kPublishedLPerT - 1.0));
  EXPECT_NEAR(u_inf, kPublishedLPerT, 0.30 * kPublishedLPerT);
  // it swims straight: the reference's mean lateral speed is ~3 % of its forward speed
  EXPECT_LT(std::abs(cyc.back().heading_rad - 3.14159265358979), 0.1);
}

}  // namespace
