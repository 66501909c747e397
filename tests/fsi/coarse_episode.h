// The small, coarse episode the CPU tests of the coupling share (tests/fsi/episode.cpp,
// tests/fsi/prescribed_swimmer.cpp): 40 lu per body length (dt = 2.5 ms, 200 steps per
// tail-beat cycle at the full step; the episode default halves it), a 5 L × 2.5 L domain, the
// snout 1.5 L from the left wall, and water 10× more viscous than SPEC §1, which keeps these
// short coarse runs far from the stability limit (water itself runs stably since the episode's
// MRT energy-flux rate is fixed, COUPLING.md; studies/quick.json uses it at 40 lu/L).
#pragma once

#include <omp.h>

#include <functional>
#include <memory>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fsi/episode.h"
#include "fsi/episode_config.h"
#include "fsi/trout_body.h"

namespace fsi_test {

// CI runs the tests in parallel on 2 cores; OpenMP's spinning barriers then oversubscribe the
// cores and slow a coupled step (many short parallel loops) by an order of magnitude. One
// thread per test process is the fastest configuration there. Call once at static-init time.
inline int one_thread() {
  omp_set_num_threads(1);
  return 1;
}

inline fsi::EpisodeConfig coarse(double duration_s) {
  fsi::EpisodeConfig c;
  c.resolution_lu = 40;
  c.duration_s = duration_s;
  c.domain_length_l = 5.0;
  c.domain_height_l = 2.5;
  c.snout_x_l = 1.5;
  c.viscosity_m2_s = 1.0e-5;
  c.backend = "cpu";
  c.wake_every_steps = 20;
  return c;
}

// the episodes' trout with the body-model overrides `model` (fsi::episode_model: the calibrated
// muscle stress of fsi/calibration.h unless they set one), placed as episode c places it
inline std::unique_ptr<fsi::TroutBody> trout(const fsi::EpisodeConfig& c, const nlohmann::json& model) {
  const body::Model m = fsi::episode_model(model, "test");
  return std::make_unique<fsi::TroutBody>(m, fsi::initial_placement(c, m.length_m));
}

// the episodes' default trout, or one with a uniform f0 [N] when f0_n > 0
inline std::unique_ptr<fsi::TroutBody> trout(const fsi::EpisodeConfig& c, double f0_n = 0.0) {
  return trout(c, f0_n > 0.0 ? nlohmann::json{{"muscles", {{"f0_n", f0_n}}}} : nlohmann::json::object());
}

// the metric `name` of an episode's result (fsi::episode_metrics)
inline double metric(const fsi::EpisodeResult& r, const char* name) {
  const int i = fsi::metric_index(name);
  EXPECT_GE(i, 0) << name;
  return r.metrics[static_cast<std::size_t>(i)];
}

// A trout behind a BodyPort that forwards the geometry, queries, prescribed mode and step to a
// TroutBody but not its state saving (BodyPort's defaults): the base of the tests' modified
// bodies (HeldTrout in prescribed_swimmer.cpp, a stateless one in implicit_coupling.cpp), which
// override what they change.
class WrappedTrout : public fsi::BodyPort {
 public:
  explicit WrappedTrout(std::unique_ptr<fsi::TroutBody> b) : b_(std::move(b)) {}
  double length_m() const override { return b_->length_m(); }
  double mass_kg() const override { return b_->mass_kg(); }
  double link_mass_kg(int i) const override { return b_->link_mass_kg(i); }
  int links() const override { return b_->links(); }
  std::vector<double> link_edges_m() const override { return b_->link_edges_m(); }
  double half_width_m(double s) const override { return b_->half_width_m(s); }
  void outline_point(double s, double side, double& x, double& y, double& u, double& v) const override {
    b_->outline_point(s, side, x, y, u, v);
  }
  void link_point(int i, double s, double side, double& x, double& y, double& u, double& v) const override {
    b_->link_point(i, s, side, x, y, u, v);
  }
  fsi::LinkState link(int i) const override { return b_->link(i); }
  void com(double& x, double& y, double& u, double& v) const override { b_->com(x, y, u, v); }
  double heading_rad() const override { return b_->heading_rad(); }
  int joints() const override { return b_->joints(); }
  double joint_angle_rad(int j) const override { return b_->joint_angle_rad(j); }
  bool supports_prescribed() const override { return true; }
  void prescribe(std::function<void(double, double*)> a) override { b_->prescribe(std::move(a)); }
  void step(double dt_s, const double* u, const fsi::LinkLoadsSI& loads) override { b_->step(dt_s, u, loads); }

 protected:
  std::unique_ptr<fsi::TroutBody> b_;
};

// the same small domain at the episode's default resolution (100 lu/L) and fluid (water): where
// the fish must actually swim (at 40 lu/L its tail excursion is no wider than the IB kernel)
inline fsi::EpisodeConfig at_default_resolution(fsi::EpisodeConfig c) {
  const fsi::EpisodeConfig defaults;
  c.resolution_lu = defaults.resolution_lu;
  c.viscosity_m2_s = defaults.viscosity_m2_s;
  return c;
}

}  // namespace fsi_test
