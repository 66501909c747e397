// fsi::EpisodeEvaluator: declares the sweep's core metrics (and its own) up front, returns one
// result per point in order with every declared metric, series when asked, and refuses bad
// episode settings with the study's path and JSON pointer.
#include "fsi/evaluator.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

namespace {

const int kOneThread = [] {
  omp_set_num_threads(1);  // see tests/fsi/episode.cpp
  return 1;
}();

sweep::EvaluatorConfig coarse_config() {
  sweep::EvaluatorConfig c;
  c.study_path = "studies/test.json";
  c.episode = {{"duration_s", 0.3}, {"resolution_lu", 30}, {"domain_length_l", 4.0}, {"domain_height_l", 2.0},
               {"snout_x_l", 1.2}, {"viscosity_m2_s", 1e-5}, {"wake_every_steps", 10}};
  c.backend = "cpu";
  c.batch_size = 2;
  return c;
}

TEST(EpisodeEvaluator, DeclaresCoreMetricsFirst) {
  fsi::EpisodeEvaluator ev(coarse_config());
  const auto core = sweep::core_metrics();
  ASSERT_GE(ev.info().metrics.size(), core.size());
  for (std::size_t i = 0; i < core.size(); ++i) {
    EXPECT_EQ(ev.info().metrics[i].name, core[i].name);
    EXPECT_EQ(ev.info().metrics[i].units, core[i].units) << core[i].name;
  }
  std::set<std::string> names;
  for (const auto& m : ev.info().metrics) EXPECT_TRUE(names.insert(m.name).second) << "duplicate " << m.name;
  EXPECT_EQ(ev.info().name, "fsi");
  EXPECT_EQ(ev.info().backend, "cpu");
}

TEST(EpisodeEvaluator, ReturnsTheDeclaredMetricsForEveryPoint) {
  auto cfg = coarse_config();
  cfg.series = true;
  fsi::EpisodeEvaluator ev(cfg);
  std::vector<sweep::Point> pts = {{7, muscle::parse_mode("60-41-220")}, {3, muscle::parse_mode("139-1-90")},
                                   {11, muscle::parse_mode("1-1-250")}};
  auto r = ev.evaluate(pts, nullptr);
  ASSERT_EQ(r.size(), 3u);
  for (std::size_t k = 0; k < r.size(); ++k) {
    EXPECT_EQ(r[k].id, pts[k].id);
    EXPECT_EQ(r[k].status, sweep::Status::ok) << r[k].message;
    EXPECT_TRUE(r[k].finished);
    ASSERT_EQ(r[k].metrics.size(), ev.info().metrics.size());
    for (const char* name : {"u_mean_bl_s", "work_active_j", "power_mean_w", "tail_amplitude_pp_l", "wke_m2_s2",
                             "enstrophy_1_s2", "aatv_pos_1_s", "dke_mean_m3_s2", "simulated_s", "wall_time_s"}) {
      const double v = r[k].metrics[static_cast<std::size_t>(fsi::metric_index(name))];
      EXPECT_TRUE(std::isfinite(v)) << name << " of point " << pts[k].id;
    }
    EXPECT_GT(r[k].metrics[static_cast<std::size_t>(fsi::metric_index("work_active_j"))], 0.0);
    std::set<std::string> series;
    for (const auto& s : r[k].series) {
      series.insert(s.name);
      std::size_t n = 1;
      for (auto d : s.shape) n *= d;
      EXPECT_EQ(n, s.data.size()) << s.name;
      EXPECT_EQ(s.shape.size(), s.dims.size()) << s.name;
    }
    for (const char* name : {"com_x_m", "heading_rad", "joint_angle_rad", "muscle_excitation", "muscle_activation",
                             "muscle_force_n", "tail_y_m", "envelope_pp_l", "force_map_fy_n_m", "muscle_origin_l",
                             "muscle_insertion_l"})
      EXPECT_TRUE(series.count(name)) << "series " << name;
    // the muscle layout the plots shade: SPEC §4's default, myomere i over [0.3 + 0.1 i, 0.4 + 0.1 i] L,
    // the left side (muscles 7..13) mirroring the right
    for (const auto& s : r[k].series) {
      if (s.name != "muscle_origin_l" && s.name != "muscle_insertion_l") continue;
      ASSERT_EQ(s.data.size(), 14u) << s.name;
      EXPECT_EQ(s.units, "L");
      EXPECT_EQ(s.dims, std::vector<std::string>{"muscle"});
      const double end = s.name == "muscle_insertion_l" ? 0.1 : 0.0;
      for (int m = 0; m < 14; ++m) EXPECT_NEAR(s.data[static_cast<std::size_t>(m)], 0.3 + 0.1 * (m % 7) + end, 1e-6) << s.name << m;
    }
  }
  // mode 139-1-90 excites the first four myomeres only (SPEC §5): its span is 0.4 L
  EXPECT_NEAR(r[1].metrics[static_cast<std::size_t>(fsi::metric_index("activation_span_l"))], 0.4, 1e-12);
}

TEST(EpisodeEvaluator, WritesVorticitySnapshotsOfTheChosenPointsBesideTheResults) {
  auto cfg = coarse_config();
  cfg.episode["duration_s"] = 0.1;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("ts_snap_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  cfg.snapshots = 3;
  cfg.snapshot_points = {5};
  cfg.snapshot_stem = (dir / "study").string();
  fsi::EpisodeEvaluator ev(cfg);
  auto r = ev.evaluate({{4, muscle::parse_mode("60-41-220")}, {5, muscle::parse_mode("139-1-90")}}, nullptr);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_FALSE(std::filesystem::exists(dir / "study_point4_vorticity.h5"));
  ASSERT_TRUE(std::filesystem::exists(dir / "study_point5_vorticity.h5"));
  ASSERT_TRUE(std::filesystem::exists(dir / "study_point5_vorticity.xmf"));
  // the .xmf lists one time step per snapshot
  std::ifstream in(dir / "study_point5_vorticity.xmf");
  const std::string xmf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t steps = 0;
  for (std::size_t p = xmf.find("<Time "); p != std::string::npos; p = xmf.find("<Time ", p + 1)) ++steps;
  EXPECT_EQ(steps, 3u) << xmf;
  std::filesystem::remove_all(dir);
}

TEST(EpisodeEvaluator, BadEpisodeKeyNamesStudyAndPointer) {
  auto cfg = coarse_config();
  cfg.episode["resolution"] = 40;
  try {
    fsi::EpisodeEvaluator ev(cfg);
    FAIL() << "accepted an unknown key";
  } catch (const fsi::ConfigError& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("studies/test.json: /episode/resolution"), std::string::npos) << m;
    EXPECT_NE(m.find("resolution_lu"), std::string::npos) << m;
  }
}

}  // namespace
