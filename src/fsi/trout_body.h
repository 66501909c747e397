// The digital trout (body::Trout) behind the coupling's BodyPort: SI queries of the outline,
// links, centre of mass, joints and muscles, the prescribed-kinematics mode, and the step with
// the fluid loads. Also where the episode applies the calibrated f0 (calibration.h) to the model.
//
// Example:
//   body::Model m = fsi::episode_model(study_model_json, "study.json");
//   fsi::Placement p = fsi::initial_placement(cfg, m.length_m);
//   auto fish = std::make_unique<fsi::TroutBody>(m, p);
#pragma once

#include <memory>

#include "body/trout.h"
#include "fsi/body_port.h"
#include "fsi/episode.h"

namespace fsi {

// the body model of an episode: the default trout with the calibrated f0 (calibration.h), then
// the study's `model` overrides (which may set muscles/f0_n themselves); errors name `source`
body::Model episode_model(const nlohmann::json& overrides, const std::string& source);

class TroutBody final : public BodyPort {
 public:
  TroutBody(const body::Model& model, const Placement& placement);

  double length_m() const override;
  double mass_kg() const override;
  double link_mass_kg(int i) const override;
  double link_inertia_kg_m2(int i) const override;
  int links() const override { return body::kLinks; }
  std::vector<double> link_edges_m() const override;
  double half_width_m(double s_m) const override;

  void outline_point(double s_m, double side, double& x, double& y, double& u, double& v) const override;
  void link_point(int i, double s_m, double side, double& x, double& y, double& u, double& v) const override;
  LinkState link(int i) const override;
  void com(double& x, double& y, double& vx, double& vy) const override;
  double heading_rad() const override;

  int joints() const override { return body::kJoints; }
  double joint_angle_rad(int j) const override;
  int muscles() const override { return muscle::kActuators; }
  MuscleState muscle(int k) const override;
  bool muscle_span_m(int k, double& s_origin_m, double& s_insertion_m) const override;
  double active_power_w() const override { return power_w_; }

  bool supports_prescribed() const override { return true; }
  void prescribe(std::function<void(double, double*)> angles) override;

  void step(double dt_s, const double* excitation, const LinkLoadsSI& loads) override;

  bool supports_state() const override { return true; }
  void save_state() override {
    saved_ = trout_.save();
    saved_power_w_ = power_w_;
  }
  void restore_state() override {
    trout_.restore(saved_);
    power_w_ = saved_power_w_;
  }
  bool set_extra_inertia(const std::vector<double>& mass_kg, const std::vector<double>& inertia_kg_m2) override;

  const body::Trout& trout() const { return trout_; }

 private:
  body::Trout trout_;
  double power_w_ = 0.0;
  body::Trout::Snapshot saved_;
  double saved_power_w_ = 0.0;
};

}  // namespace fsi
