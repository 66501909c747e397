// Batches: domains of one batch are independent (each node of domain b reads domain b only), and
// a diverging domain is detected and frozen without disturbing the others.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "lbm_test_util.h"

namespace {

using namespace lbm;
using namespace lbm::test;

constexpr int kNx = 40, kNy = 24;

// three different set-ups of the same size
DomainConfig channel_mrt() {
  DomainConfig d = box(kNx, kNy, 0.7, Collision::mrt);
  set_edges(d, edge_periodic, edge_periodic, edge_wall, edge_wall);
  d.force_x = 2e-5f;
  return d;
}
DomainConfig inlet_bgk() {
  DomainConfig d = box(kNx, kNy, 0.9, Collision::bgk);
  set_edges(d, edge_velocity, edge_outflow, edge_wall, edge_wall);
  d.edges[edge_left].ux = 0.03f;
  return d;
}
DomainConfig cavity_mrt() {
  DomainConfig d = box(kNx, kNy, 0.6, Collision::mrt);
  set_edges(d, edge_pressure, edge_pressure, edge_wall, edge_wall);
  d.edges[edge_left].rho = 1.002f;
  d.edges[edge_right].rho = 0.998f;
  d.edges[edge_top].ux = 0.05f;  // moving lid
  d.force_y = -1e-5f;
  return d;
}

// a force box in domain b of the lattice, filled with a fixed pattern
void place_box(CpuLattice& lat, int b) {
  const ForceBox box{10, 6, 8, 5};
  lat.set_force_box(b, box);
  float* fx = lat.box_fx() + b * lat.box_capacity();
  float* fy = lat.box_fy() + b * lat.box_capacity();
  for (int i = 0; i < box.nx * box.ny; ++i) {
    fx[i] = 1e-4f * std::sin(0.3f * i);
    fy[i] = -1e-4f * std::cos(0.2f * i);
  }
}

}  // namespace

TEST(Batch, DomainsAreIndependentBitwise) {
  const std::vector<DomainConfig> cases = {channel_mrt(), inlet_bgk(), cavity_mrt()};
  BatchConfig all{cases, kNx * kNy};
  CpuLattice batch(all);
  place_box(batch, 0);
  batch.step(300);
  const std::vector<float> fb = batch.populations();
  const std::size_t per = static_cast<std::size_t>(Q) * kNx * kNy;
  for (int b = 0; b < 3; ++b) {
    CpuLattice alone(BatchConfig{{cases[b]}, kNx * kNy});
    if (b == 0) place_box(alone, 0);
    alone.step(300);
    const std::vector<float> fa = alone.populations();
    ASSERT_EQ(fa.size(), per);
    EXPECT_EQ(std::memcmp(fa.data(), fb.data() + b * per, per * sizeof(float)), 0) << "domain " << b;
    for (float v : fa) ASSERT_TRUE(std::isfinite(v)) << "domain " << b;
  }
}

TEST(Batch, DivergedDomainIsFrozenOthersGoOn) {
  DomainConfig bad = channel_mrt();
  bad.force_x = 0.05f;  // accelerates past |u| = 0.3 lu/ts within a few steps
  CpuLattice batch(BatchConfig{{channel_mrt(), bad, inlet_bgk()}});
  std::vector<int> diverged;
  for (int k = 0; k < 20 && diverged.empty(); ++k) {
    batch.step(10);
    diverged = batch.check_divergence();
  }
  ASSERT_EQ(diverged, std::vector<int>{1});
  EXPECT_TRUE(batch.frozen(1));
  EXPECT_FALSE(batch.frozen(0));
  const long t_detect = batch.time_step();
  batch.step(100);
  EXPECT_TRUE(batch.check_divergence().empty());  // reported once, then frozen
  // the healthy domains are exactly what they would be alone
  const std::size_t per = static_cast<std::size_t>(Q) * kNx * kNy;
  const std::vector<float> fb = batch.populations();
  const DomainConfig healthy[2] = {channel_mrt(), inlet_bgk()};
  for (int k = 0; k < 2; ++k) {
    CpuLattice alone(BatchConfig{{healthy[k]}});
    alone.step(static_cast<int>(t_detect + 100));
    const std::vector<float> fa = alone.populations();
    const int b = k == 0 ? 0 : 2;
    EXPECT_EQ(std::memcmp(fa.data(), fb.data() + b * per, per * sizeof(float)), 0) << "domain " << b;
  }
}

// a domain frozen by the host keeps its state exactly, after an odd and an even number of
// further steps (the step swaps the two population buffers and does not write a frozen
// domain: before the freeze copied its state into the other buffer, it alternated between its
// last two states), and is resumed from that state
TEST(Batch, AFrozenDomainKeepsItsStateWhileTheOthersGoOn) {
  CpuLattice batch(BatchConfig{{channel_mrt(), inlet_bgk(), cavity_mrt()}});
  batch.step(37);
  const std::size_t per = static_cast<std::size_t>(Q) * kNx * kNy;
  const std::vector<float> f0 = batch.populations();
  batch.freeze(1);
  for (int n : {1, 2, 3}) {
    batch.step(n);
    const std::vector<float> f = batch.populations();
    EXPECT_EQ(std::memcmp(f.data() + per, f0.data() + per, per * sizeof(float)), 0) << "after " << n << " more steps";
    EXPECT_NE(std::memcmp(f.data(), f0.data(), per * sizeof(float)), 0) << "domain 0 must go on";
  }
  // resumed, the frozen domain continues from the state it was frozen in: 37 steps before the
  // freeze and 5 after the resume are 42 steps of the domain alone
  batch.freeze(1, false);
  batch.step(5);
  CpuLattice alone(BatchConfig{{inlet_bgk()}});
  alone.step(37 + 5);
  const std::vector<float> fa = alone.populations(), fb = batch.populations();
  EXPECT_EQ(std::memcmp(fa.data(), fb.data() + per, per * sizeof(float)), 0);
}
