// The lattice-Boltzmann batch on CUDA against the CPU reference (the same kernel source): the
// same batch from random populations gives the same populations and fields after N steps, within
// 1e-5 relative (the GPU contracts multiply-adds into FMAs, so the last bits differ). Both
// backends' buffers are poisoned with NaN first, so a node that a step fails to write shows up.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "lbm/solver.h"

namespace {

using namespace lbm;

constexpr int kNx = 96, kNy = 64, kSteps = 300;

// six domains that between them use every edge condition, both collision models and the
// Smagorinsky subgrid model
BatchConfig mixed_batch() {
  BatchConfig c;
  DomainConfig d;
  d.nx = kNx;
  d.ny = kNy;
  // 0: periodic box, MRT, body force
  d.tau = 0.62;
  d.collision = Collision::mrt;
  for (auto& e : d.edges) e.kind = edge_periodic;
  d.force_x = 1e-5f;
  d.force_y = -2e-5f;
  c.domains.push_back(d);
  // 1: channel, BGK, velocity inlet with a profile, outflow, moving top wall
  d = DomainConfig{};
  d.nx = kNx;
  d.ny = kNy;
  d.tau = 0.8;
  d.collision = Collision::bgk;
  d.edges[edge_left].kind = edge_velocity;
  for (int y = 0; y < kNy; ++y) {
    d.edges[edge_left].profile_ux.push_back(0.05f * std::sin(3.14159f * (y + 0.5f) / kNy));
    d.edges[edge_left].profile_uy.push_back(0.0f);
  }
  d.edges[edge_right].kind = edge_outflow;
  d.edges[edge_top].ux = 0.02f;
  c.domains.push_back(d);
  // 2: pressure-driven channel, MRT with explicit rates
  d = DomainConfig{};
  d.nx = kNx;
  d.ny = kNy;
  d.nu_lu = 0.05;
  d.collision = Collision::mrt;
  d.mrt = MrtRates{1.4f, 1.3f, 1.7f};
  d.edges[edge_left].kind = edge_pressure;
  d.edges[edge_left].rho = 1.01f;
  d.edges[edge_right].kind = edge_pressure;
  d.edges[edge_right].rho = 0.99f;
  c.domains.push_back(d);
  // 3: closed box, MRT, low viscosity
  d = DomainConfig{};
  d.nx = kNx;
  d.ny = kNy;
  d.tau = 0.52;
  d.force_y = 5e-6f;
  c.domains.push_back(d);
  // 4: Smagorinsky subgrid viscosity (local tau and tied s_q), sheared by a moving lid, tau near 1/2
  d = DomainConfig{};
  d.nx = kNx;
  d.ny = kNy;
  d.tau = 0.505;
  d.smagorinsky_c = 0.15;
  d.edges[edge_left].kind = d.edges[edge_right].kind = edge_periodic;
  d.edges[edge_top].ux = 0.05f;
  c.domains.push_back(d);
  // 5: the same with a fixed energy-flux rate (the episode default)
  d.mrt.s_q = 1.9f;
  d.smagorinsky_c = 0.1;
  c.domains.push_back(d);
  return c;
}

// random populations: equilibrium of random (rho, u) plus random non-equilibrium noise
std::vector<float> random_populations(int nb) {
  std::mt19937 g(2024);
  std::uniform_real_distribution<float> r(0.97f, 1.03f), u(-0.05f, 0.05f), noise(-2e-3f, 2e-3f);
  const std::size_t n = static_cast<std::size_t>(kNx) * kNy;
  std::vector<float> f(static_cast<std::size_t>(nb) * Q * n);
  for (int b = 0; b < nb; ++b)
    for (std::size_t i = 0; i < n; ++i) {
      const float rho = r(g), ux = u(g), uy = u(g);
      for (int q = 0; q < Q; ++q) {
        const float cu = cx(q) * ux + cy(q) * uy;
        const float feq = weight(q) * rho * (1.0f + 3.0f * cu + 4.5f * cu * cu - 1.5f * (ux * ux + uy * uy));
        f[(static_cast<std::size_t>(b) * Q + q) * n + i] = feq + weight(q) * noise(g);
      }
    }
  return f;
}

std::unique_ptr<Solver> prepared(Backend backend, const std::vector<float>& f0) {
  auto s = make_solver(backend, mixed_batch());
  s->fill_populations(std::nanf(""));
  s->set_populations(f0);
  return s;
}

}  // namespace

TEST(LbmCpuVsCuda, RandomFieldsAgreeWithinOneInTenThousandth) {
  if (cuda_device_count() == 0) GTEST_SKIP() << "no CUDA device";
  std::printf("device: %s\n", cuda_device_name(0).c_str());
  const std::vector<float> f0 = random_populations(static_cast<int>(mixed_batch().size()));
  auto cpu = prepared(Backend::cpu, f0);
  auto gpu = prepared(Backend::cuda, f0);
  cpu->step(kSteps);
  gpu->step(kSteps);
  const std::vector<float> a = cpu->populations(), b = gpu->populations();
  ASSERT_EQ(a.size(), b.size());
  double max_rel = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_TRUE(std::isfinite(a[i]) && std::isfinite(b[i])) << "population " << i << " not written";
    max_rel = std::max(max_rel, std::fabs(static_cast<double>(a[i]) - b[i]) / std::fabs(static_cast<double>(a[i])));
  }
  // velocities relative to the largest speed of each domain
  double max_rel_u = 0.0;
  for (int d = 0; d < static_cast<int>(mixed_batch().size()); ++d) {
    const Fields fa = cpu->macroscopic(d), fb = gpu->macroscopic(d);
    double umax = 0.0;
    for (std::size_t i = 0; i < fa.ux.size(); ++i) umax = std::max(umax, std::hypot(fa.ux[i], fa.uy[i]) * 1.0);
    for (std::size_t i = 0; i < fa.ux.size(); ++i)
      max_rel_u = std::max(max_rel_u, std::hypot(fa.ux[i] - fb.ux[i], fa.uy[i] - fb.uy[i]) / umax);
  }
  std::printf("after %d steps: max relative population difference %.2e, max velocity difference / max |u| %.2e\n",
              kSteps, max_rel, max_rel_u);
  EXPECT_LE(max_rel, 1e-5);
  EXPECT_LE(max_rel_u, 1e-5);
}

TEST(LbmCpuVsCuda, DivergenceIsDetectedOnTheDevice) {
  if (cuda_device_count() == 0) GTEST_SKIP() << "no CUDA device";
  BatchConfig c = mixed_batch();
  c.domains[2].force_x = 0.05f;  // runs away
  auto gpu = make_solver(Backend::cuda, c);
  std::vector<int> diverged;
  for (int k = 0; k < 30 && diverged.empty(); ++k) {
    gpu->step(10);
    diverged = gpu->check_divergence();
  }
  EXPECT_EQ(diverged, std::vector<int>{2});
  EXPECT_TRUE(gpu->frozen(2));
}

// the host's freeze on the device: the frozen domain keeps its state after an odd number of
// steps (the buffers swap every step), the same as on the CPU
TEST(LbmCpuVsCuda, AFrozenDomainKeepsItsStateOnTheDevice) {
  if (cuda_device_count() == 0) GTEST_SKIP() << "no CUDA device";
  const BatchConfig c = mixed_batch();
  auto gpu = make_solver(Backend::cuda, c);
  gpu->step(11);
  const std::vector<float> f0 = gpu->populations();
  gpu->freeze(1, true);
  gpu->step(3);
  const std::vector<float> f1 = gpu->populations();
  const std::size_t per = f0.size() / c.domains.size();
  std::size_t changed = 0, moved = 0;
  for (std::size_t k = 0; k < per; ++k) {
    changed += f1[per + k] != f0[per + k];
    moved += f1[k] != f0[k];
  }
  std::printf("frozen domain on the device: %zu of %zu populations changed after 3 steps (domain 0: %zu)\n", changed, per,
              moved);
  EXPECT_EQ(changed, 0u);
  EXPECT_GT(moved, 0u);
}

