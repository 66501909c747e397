// `troutsweep bench` end to end on the CPU with tiny sizes: the fluid table (MLUPS against the
// measured copy bandwidth, 72 B/node) and the coupled-episode table (episodes per hour), in the
// printed table and in the JSON file.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

namespace {

struct Output {
  int rc;
  std::string text;
};

Output sh(const std::string& cmd) {
  Output o{0, ""};
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) o.text.append(buf.data(), n);
  const int st = pclose(p);
  o.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return o;
}

TEST(BenchCli, FluidAndEpisodeTablesWithJson) {
  const auto dir = std::filesystem::temp_directory_path() / ("ts_bench_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string json_path = (dir / "bench.json").string();
  const Output r = sh(std::string(TROUTSWEEP_BINARY) +
                      " bench --backend cpu --batch 1,2 --steps 3 --repeat 1 --nx 64 --ny 32 --episodes 1,2"
                      " --resolution 20 --episode-steps 3 --json " + json_path);
  ASSERT_EQ(r.rc, 0) << r.text;
  EXPECT_NE(r.text.find("bytes moved per node per step: 72"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("episodes/hour"), std::string::npos) << r.text;
  std::ifstream in(json_path);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["bytes_per_node_step"], 72);
  ASSERT_EQ(j["runs"].size(), 2u);
  for (const auto& run : j["runs"]) {
    EXPECT_GT(run["mlups"].get<double>(), 0.0);
    // MLUPS × 72 B is the bandwidth the step used; the fraction is that over the measured copy
    EXPECT_NEAR(run["gb_s"].get<double>(), run["mlups"].get<double>() * 72e6 / 1e9, 1e-9 * run["gb_s"].get<double>());
    EXPECT_GT(run["fraction_of_copy_bandwidth"].get<double>(), 0.0);
  }
  ASSERT_EQ(j["episodes"].size(), 2u);
  for (const auto& e : j["episodes"]) {
    // a 10 s episode at 20 lu/L has dt = 1 ms · 100/20 × time_step_scale 0.5 = 2.5 ms: 4000 steps
    EXPECT_EQ(e["steps_per_episode"].get<double>(), 4000.0);
    const double per_hour = 3600.0 * e["batch"].get<int>() / (e["s_per_step"].get<double>() * 4000.0);
    EXPECT_NEAR(e["episodes_per_hour"].get<double>(), per_hour, 1e-9 * per_hour);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
