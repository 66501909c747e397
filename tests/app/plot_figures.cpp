// End-to-end tests of `troutsweep plot` on synthetic results files written by
// tools/make_synthetic_results.py (results schema 1; analytic fields with a known answer).
// The images are checked from their pixels by tools/plotlib/imagecheck.py. Every test that
// needs Python skips, saying so, when no Python 3 with h5py and matplotlib is found.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kSource = TROUTSWEEP_SOURCE_DIR;

struct Output {
  int status = -1;
  std::string output;  // stdout and stderr together
};

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

Output shell(const std::string& command) {
  Output r;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// the interpreter troutsweep plot would pick (app/plot.h), or "" when there is none
std::string plot_python() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("TROUTSWEEP_PYTHON"); env && *env) candidates.push_back(env);
  candidates.insert(candidates.end(), {"/usr/bin/python3", "python3"});
  for (const auto& c : candidates) {
    if (shell(quote(c) + " -c 'import h5py, matplotlib, numpy' >/dev/null").status == 0) return c;
  }
  return "";
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class Plot : public ::testing::Test {
 protected:
  void SetUp() override {
    python_ = plot_python();
    if (python_.empty()) {
      GTEST_SKIP() << "no Python 3 with h5py and matplotlib: install the Debian packages "
                      "python3-h5py python3-matplotlib (or set TROUTSWEEP_PYTHON)";
    }
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("ts_plot_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty() && !HasFailure()) fs::remove_all(dir_);
  }

  // writes a synthetic results file; `args` go to make_synthetic_results.py
  fs::path synthetic(const std::string& name, const std::string& args = "") {
    const fs::path out = dir_ / name;
    const Output r = shell(quote(python_) + " " + quote(kSource + "/tools/make_synthetic_results.py") +
                      " " + quote(out.string()) + " " + args);
    EXPECT_EQ(r.status, 0) << r.output;
    return out;
  }

  Output plot(const fs::path& file, const std::string& args = "") {
    return shell(quote(TROUTSWEEP_BINARY) + " plot " + quote(file.string()) + " " + args);
  }

  json index(const fs::path& out_dir) {
    std::ifstream in(out_dir / "figures.json");
    EXPECT_TRUE(in.good()) << "no figures.json in " << out_dir;
    return in ? json::parse(in) : json::object();
  }

  json imagecheck(const fs::path& out_dir, const std::string& polar = "") {
    const Output r = shell(quote(python_) + " " + quote(kSource + "/tools/plotlib/imagecheck.py") + " " +
                      quote((out_dir / "figures.json").string()) +
                      (polar.empty() ? "" : " --polar " + polar));
    EXPECT_EQ(r.status, 0) << r.output;
    return r.status == 0 ? json::parse(r.output) : json::object();
  }

  // where the polar map of U_mean shows its maximum, after plotting `file`
  json located_maximum(const fs::path& file) {
    const fs::path out = dir_ / (file.stem().string() + "_maps");
    const Output r = plot(file, "--only map_u_mean --out " + quote(out.string()));
    EXPECT_EQ(r.status, 0) << r.output;
    return imagecheck(out, "map_u_mean").value("polar", json::object());
  }

  std::string python_;
  fs::path dir_;
};

double circular_difference_deg(double a, double b) {
  const double d = std::fmod(std::fabs(a - b), 360.0);
  return std::min(d, 360.0 - d);
}

// the synthetic grid: Φ steps of 18° (20 over the circle), CDT steps of 0.05 TBC
constexpr double kPhiStepDeg = 18.0;
constexpr double kCdtStepTbc = 0.05;

}  // namespace

TEST_F(Plot, EveryFigureIsDrawnSizedAndNotBlank) {
  const fs::path file = synthetic("sweep.h5");
  const fs::path out = dir_ / "figs";
  const Output r = plot(file, "--out " + quote(out.string()));
  ASSERT_EQ(r.status, 0) << r.output;

  // the sweep figures, and all five per-point figures of the point with a snapshot file (75,
  // the fastest grid point of make_synthetic_results.py)
  const json idx = index(out);
  std::set<std::string> sweep, point75;
  for (const auto& f : idx["figures"]) {
    EXPECT_TRUE(fs::exists(f["file"].get<std::string>())) << f["file"];
    EXPECT_NE(r.output.find(f["file"].get<std::string>()), std::string::npos)
        << "the CLI does not list " << f["file"];
    if (f["point"].is_null()) sweep.insert(f["name"].get<std::string>());
    else if (f["point"] == 75) point75.insert(f["name"].get<std::string>());
  }
  EXPECT_EQ(sweep, (std::set<std::string>{"map_u_mean", "map_work", "map_reward", "energy_speed"}));
  EXPECT_EQ(point75, (std::set<std::string>{"activation", "envelope", "dke", "force_maps", "vorticity"}));
  EXPECT_EQ(idx["figures"].size(), 4u + 5u + 4u + 4u);  // points 33 and 171 have no snapshots

  const json checks = imagecheck(out);
  ASSERT_EQ(checks["images"].size(), idx["figures"].size());
  for (const auto& im : checks["images"]) {
    SCOPED_TRACE(im["file"].get<std::string>());
    EXPECT_GE(im["width"].get<int>(), 600);
    EXPECT_GE(im["height"].get<int>(), 400);
    // a blank or data-less figure is nearly uniform and has no coloured pixels
    EXPECT_GT(im["grey_std"].get<double>(), 0.05);
    EXPECT_GT(im["coloured_fraction"].get<double>(), 0.003);
  }
}

TEST_F(Plot, PolarMapPutsTheMaximumAtItsAngleAndRadius) {
  // a single maximum between grid nodes, at Φ0 = 140°, CDT0 = 0.32 TBC
  const json p = located_maximum(synthetic("peak.h5", "--peak-phi 140 --peak-cdt 0.32 --series-points none"));
  ASSERT_GT(p.value("pixels", 0), 100) << p.dump();
  EXPECT_LT(p["probe_error_px"].get<double>(), 1.0);
  std::printf("located maximum: phi = %.2f deg (true 140), cdt = %.4f TBC (true 0.32)\n",
              p["phi_deg"].get<double>(), p["cdt_tbc"].get<double>());
  EXPECT_LE(circular_difference_deg(p["phi_deg"], 140.0), kPhiStepDeg);
  EXPECT_NEAR(p["cdt_tbc"].get<double>(), 0.32, kCdtStepTbc);
}

TEST_F(Plot, PolarMapWrapsAtZeroDegrees) {
  // the maximum at Φ0 = 354°: its region straddles 0° = 360° and must be drawn as one
  const json p = located_maximum(synthetic("wrap.h5", "--peak-phi 354 --peak-cdt 0.22 --series-points none"));
  ASSERT_GT(p.value("pixels", 0), 100) << p.dump();
  std::printf("located maximum: phi = %.2f deg (true 354), cdt = %.4f TBC (true 0.22)\n",
              p["phi_deg"].get<double>(), p["cdt_tbc"].get<double>());
  EXPECT_LE(circular_difference_deg(p["phi_deg"], 354.0), kPhiStepDeg);
  EXPECT_NEAR(p["cdt_tbc"].get<double>(), 0.22, kCdtStepTbc);
}

TEST_F(Plot, PolarMapFromThePointTableWhenMapsAreAbsent) {
  const json p = located_maximum(
      synthetic("nomaps.h5", "--peak-phi 250 --peak-cdt 0.41 --no-maps --series-points none"));
  ASSERT_GT(p.value("pixels", 0), 100) << p.dump();
  EXPECT_LE(circular_difference_deg(p["phi_deg"], 250.0), kPhiStepDeg);
  EXPECT_NEAR(p["cdt_tbc"].get<double>(), 0.41, kCdtStepTbc);
}

TEST_F(Plot, PolarMapOfASectorGrid) {
  // Φ = 18°…180° only: drawn as a sector (no wrap), the maximum still where it is
  const json p = located_maximum(synthetic(
      "sector.h5", "--phi-max 180 --peak-phi 100 --peak-cdt 0.25 --series-points none"));
  ASSERT_GT(p.value("pixels", 0), 100) << p.dump();
  EXPECT_LE(circular_difference_deg(p["phi_deg"], 100.0), kPhiStepDeg);
  EXPECT_NEAR(p["cdt_tbc"].get<double>(), 0.25, kCdtStepTbc);
}

TEST_F(Plot, EnergySpeedClassesAreTerciles) {
  const fs::path file = synthetic("classes.h5", "--series-points none");
  const fs::path out = dir_ / "figs";
  ASSERT_EQ(plot(file, "--only energy_speed --out " + quote(out.string())).status, 0);
  const json idx = index(out);
  ASSERT_EQ(idx["figures"].size(), 1u);
  const json counts = idx["figures"][0]["classes"]["counts"];
  // 197 ok points: each thrust class and each energy class holds a third (65 or 66)
  for (const std::string level : {"low", "medium", "high"}) {
    int thrust = 0, energy = 0;
    for (const std::string other : {"low", "medium", "high"}) {
      thrust += counts[level + " thrust, " + other + " energy"].get<int>();
      energy += counts[other + " thrust, " + level + " energy"].get<int>();
    }
    EXPECT_NEAR(thrust, 197.0 / 3.0, 1.0) << level;
    EXPECT_NEAR(energy, 197.0 / 3.0, 1.0) << level;
  }
}

TEST_F(Plot, MissingRequiredDataFailsNamingFileAndPath) {
  const fs::path file = synthetic("broken.h5", "--drop /points/work_active_j --series-points none");
  const Output r = plot(file, "--out " + quote((dir_ / "figs").string()));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find(file.string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("/points/work_active_j"), std::string::npos) << r.output;
}

TEST_F(Plot, AbsentOptionalDataIsSkippedWithANote) {
  const fs::path file = synthetic("noseries.h5", "--series-points none");
  const fs::path out = dir_ / "figs";
  const Output r = plot(file, "--out " + quote(out.string()));
  ASSERT_EQ(r.status, 0) << r.output;
  const json idx = index(out);
  EXPECT_EQ(idx["figures"].size(), 4u);
  std::set<std::string> skipped;
  for (const auto& s : idx["skipped"]) skipped.insert(s["name"].get<std::string>());
  EXPECT_EQ(skipped, (std::set<std::string>{"activation", "envelope", "dke", "force_maps", "vorticity"}));
  EXPECT_NE(r.output.find("note: skipped activation"), std::string::npos) << r.output;
}

TEST_F(Plot, OnePointFileDrawsItsSeriesAndSkipsTheMaps) {
  // the layout `troutsweep simulate --out` writes: one point with series
  const fs::path file = synthetic("one.h5", "--single");
  const fs::path out = dir_ / "figs";
  const Output r = plot(file, "--out " + quote(out.string()));
  ASSERT_EQ(r.status, 0) << r.output;
  const json idx = index(out);
  std::set<std::string> drawn, skipped;
  for (const auto& f : idx["figures"]) drawn.insert(f["name"].get<std::string>());
  for (const auto& s : idx["skipped"]) skipped.insert(s["name"].get<std::string>());
  EXPECT_EQ(drawn, (std::set<std::string>{"activation", "envelope", "dke", "force_maps", "vorticity"}));
  EXPECT_EQ(skipped, (std::set<std::string>{"map_u_mean", "map_work", "map_reward", "energy_speed"}));
  for (const auto& f : idx["figures"]) EXPECT_EQ(f["mode"], "60-41-220") << f["name"];
}

TEST_F(Plot, SeriesAsTheFsiEvaluatorNamesThem) {
  // src/fsi/episode.cpp: muscle_activation [T × 14] with dims (t, muscle) and coordinate t_s,
  // envelope_pp_l over "station" (envelope_s_l), force_map_f*_n_m over (t_force, bin)
  const fs::path file = synthetic("fsi.h5", "--single --series-style fsi");
  const fs::path out = dir_ / "figs";
  const Output r = plot(file, "--out " + quote(out.string()));
  ASSERT_EQ(r.status, 0) << r.output;
  const json idx = index(out);
  std::set<std::string> drawn;
  for (const auto& f : idx["figures"]) {
    drawn.insert(f["name"].get<std::string>());
    // every axis found its coordinate dataset (no "sample index" fallback)
    for (const char* axis : {"x_label", "y_label"}) {
      if (f.contains(axis)) {
        EXPECT_EQ(f[axis].get<std::string>().find("sample index"), std::string::npos) << f;
      }
    }
  }
  // the vorticity snapshots were found beside the file, as `troutsweep simulate` names them
  EXPECT_EQ(drawn, (std::set<std::string>{"activation", "envelope", "dke", "force_maps", "vorticity"}));
  // the envelope figure draws the joints' phase lag (joint_phase_deg at joint_s_l): the generator's
  // wave of λ = 0.95 L lags 360° (0.925 − 0.475)/0.95 = 170.53° from the joint at 0.475 L to the last
  bool phase = false;
  for (const auto& f : idx["figures"])
    if (f["name"] == "envelope" && f.contains("phase_lag_deg")) {
      EXPECT_NEAR(f["phase_lag_deg"].get<double>(), 360.0 * 0.45 / 0.95, 1e-3);
      phase = true;
    }
  EXPECT_TRUE(phase) << "the envelope figure did not draw the phase";
}

// a model may move its myomeres (studies/models/trout_calibrated.json: 0.25–0.845 L); the figures
// shade them where the point's stored layout (muscle_origin_l, muscle_insertion_l) puts them, and
// at SPEC §4's default 0.3–1.0 L for a file that stores none
TEST_F(Plot, MyomeresAreShadedWhereThePointsLayoutPutsThem) {
  for (const auto& [flags, lo, hi] : {std::tuple<std::string, double, double>{"", 0.3, 1.0},
                                      {" --myomeres 0.25,0.085", 0.25, 0.845}}) {
    const fs::path file = synthetic("layout" + std::to_string(lo) + ".h5", "--single --series-style fsi" + flags);
    const fs::path out = dir_ / ("figs" + std::to_string(lo));
    const Output r = plot(file, "--out " + quote(out.string()));
    ASSERT_EQ(r.status, 0) << r.output;
    int checked = 0;
    const json idx = index(out);
    for (const auto& f : idx["figures"]) {
      if (!f.contains("myomeres_l")) continue;
      EXPECT_NEAR(f["myomeres_l"][0].get<double>(), lo, 1e-6) << f["name"] << flags;
      EXPECT_NEAR(f["myomeres_l"][1].get<double>(), hi, 1e-6) << f["name"] << flags;
      ++checked;
    }
    EXPECT_EQ(checked, 3) << "activation, envelope and vorticity record the layout" << flags;
  }
}

TEST_F(Plot, SnapshotFileAloneDrawsItsVorticity) {
  synthetic("snap.h5", "--single --series-style fsi");
  const fs::path out = dir_ / "figs";
  const Output r = plot(dir_ / "snap_vorticity.h5", "--out " + quote(out.string()));
  ASSERT_EQ(r.status, 0) << r.output;
  const json idx = index(out);
  ASSERT_EQ(idx["figures"].size(), 1u);
  EXPECT_EQ(idx["figures"][0]["name"], "vorticity");
  const json checks = imagecheck(out);
  EXPECT_GT(checks["images"][0]["coloured_fraction"].get<double>(), 0.003);
}

TEST_F(Plot, PointsWithSnapshotsAreDrawnBeforeTheBestReward) {
  // series for points 0, 33 and 171, the snapshot file for point 0 only (the generator gives it to
  // the first listed); with room for one point, the one the study gave snapshots is drawn
  const fs::path file = synthetic("snapfirst.h5", "--series-points 0,33,171");
  const fs::path out = dir_ / "figs";
  const Output r = plot(file, "--out " + quote(out.string()) + " --max-points 1 --only vorticity,envelope");
  ASSERT_EQ(r.status, 0) << r.output;
  const json idx = index(out);
  std::set<std::string> drawn;
  for (const auto& f : idx["figures"])
    drawn.insert(f["name"].get<std::string>() + "@" + std::to_string(f["point"].get<int>()));
  EXPECT_EQ(drawn, (std::set<std::string>{"vorticity@0", "envelope@0"})) << r.output;
}

TEST_F(Plot, InputFileIsNeverModified) {
  const fs::path file = synthetic("ro.h5");
  const std::string before = read_file(file);
  const auto mtime = fs::last_write_time(file);
  ASSERT_EQ(plot(file, "--out " + quote((dir_ / "figs").string())).status, 0);
  EXPECT_EQ(read_file(file), before);
  EXPECT_EQ(fs::last_write_time(file), mtime);
}

TEST_F(Plot, SvgAndPdfOnRequestDefaultFolderBesideTheFile) {
  const fs::path file = synthetic("fmt.h5", "--series-points none");
  ASSERT_EQ(plot(file, "--only map_work --format svg").status, 0);
  const fs::path svg = dir_ / "fmt_plots" / "map_work.svg";  // default --out: stem + "_plots"
  ASSERT_TRUE(fs::exists(svg));
  EXPECT_NE(read_file(svg).find("<svg"), std::string::npos);
  ASSERT_EQ(plot(file, "--only energy_speed --format pdf").status, 0);
  const fs::path pdf = dir_ / "fmt_plots" / "energy_speed.pdf";
  ASSERT_TRUE(fs::exists(pdf));
  EXPECT_EQ(read_file(pdf).rfind("%PDF-", 0), 0u);
}

TEST_F(Plot, OnlyAndPointSelectFigures) {
  const fs::path file = synthetic("sel.h5");
  const fs::path out = dir_ / "figs";
  const Output r = plot(file, "--only envelope,map_reward --point 33 --out " + quote(out.string()));
  ASSERT_EQ(r.status, 0) << r.output;
  std::set<std::string> drawn;
  const json idx = index(out);
  for (const auto& f : idx["figures"]) {
    drawn.insert(f["name"].get<std::string>() +
                 (f["point"].is_null() ? "" : "@" + std::to_string(f["point"].get<int>())));
  }
  EXPECT_EQ(drawn, (std::set<std::string>{"map_reward", "envelope@33"}));
  const Output bad = plot(file, "--only polar_everything --out " + quote(out.string()));
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("polar_everything"), std::string::npos) << bad.output;
}

// needs no Python: it checks the message when the interpreter lacks h5py/matplotlib
TEST(PlotSetup, MissingPythonModulesNameTheDebianPackages) {
  const Output r = shell(quote(TROUTSWEEP_BINARY) + " plot " + quote(kSource + "/CMakeLists.txt") +
                    " --python /bin/false");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("python3-h5py"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("python3-matplotlib"), std::string::npos) << r.output;
}
