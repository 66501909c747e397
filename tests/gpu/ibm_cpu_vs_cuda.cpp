// The immersed-boundary fluid batch on CUDA against the CPU reference: the same random marker
// sets (moving every step; new weights in the later steps, some forces reset) in the same random
// initial fields give the same fields and group forces within 1e-5 relative; two CUDA runs give
// the same bits (fixed-point spreading, kernels/ibm_forcing.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "ibm/fluid_batch.h"
#include "../ibm/repeat_force.h"

namespace {

lbm::BatchConfig random_batch(int nb, int nx, int ny, std::mt19937& rng) {
  std::uniform_real_distribution<float> du(-0.03f, 0.03f), dr(0.99f, 1.01f);
  lbm::BatchConfig cfg;
  for (int b = 0; b < nb; ++b) {
    lbm::DomainConfig d;
    d.nx = nx;
    d.ny = ny;
    d.tau = 0.6 + 0.1 * b;
    d.collision = b % 2 ? lbm::Collision::bgk : lbm::Collision::mrt;
    if (b == 0) {
      for (auto& e : d.edges) e.kind = lbm::edge_periodic;
    } else {
      d.edges[lbm::edge_left].kind = lbm::edge_velocity;
      d.edges[lbm::edge_left].ux = 0.04f;
      d.edges[lbm::edge_right].kind = lbm::edge_outflow;
    }
    d.init.kind = lbm::InitialKind::fields;
    const std::size_t n = static_cast<std::size_t>(nx) * ny;
    for (std::size_t i = 0; i < n; ++i) {
      d.init.rho_field.push_back(dr(rng));
      d.init.ux_field.push_back(du(rng));
      d.init.uy_field.push_back(du(rng));
    }
    cfg.domains.push_back(d);
  }
  return cfg;
}

using ibm_test::max_rel;

// what the random-marker run leaves: per step the group forces and power, at the end the fields
struct RunResult {
  std::vector<std::vector<double>> forces, power;
  std::vector<lbm::Fields> fields;
};

// the same random marker sets (moving every step; new weights in the later steps, some forces
// reset) in the same random initial fields, driven identically in every batch of `runs`
std::vector<RunResult> random_marker_runs(const std::vector<ibm::FluidBatch*>& runs, int nb, int M, int steps,
                                          std::mt19937& rng) {
  std::uniform_real_distribution<float> pos(0.0f, 30.0f), vel(-0.02f, 0.02f), ds(0.4f, 1.0f);
  std::vector<std::vector<float>> x(nb), y(nb);
  for (int b = 0; b < nb; ++b) {  // per domain: random markers in a 30 x 30 patch (many share nodes), 3 groups
    const int n = M - 20 * b;
    std::vector<float> w(n);
    std::vector<int> g(n);
    for (int j = 0; j < n; ++j) {
      x[b].push_back(30.0f + pos(rng));
      y[b].push_back(17.0f + pos(rng));
      w[j] = ds(rng);
      g[j] = j % 3;
    }
    for (auto* f : runs) {
      f->set_layout(b, n, w.data(), g.data(), 3);
      for (int k = 0; k < 3; ++k) f->set_torque_point(b, k, 45.0f, 32.0f);
    }
  }
  std::vector<RunResult> out(runs.size());
  for (int s = 0; s < steps; ++s) {
    for (int b = 0; b < nb; ++b) {
      const int n = M - 20 * b;
      std::vector<float> u(n), v(n);
      for (int j = 0; j < n; ++j) {
        u[j] = vel(rng);
        v[j] = vel(rng);
        x[b][j] += u[j];
        y[b][j] += v[j];
      }
      // from step 10 on, new weights every step, some of them 0 (a bending body's joint arcs,
      // FluidBatch::set_weights, which keeps the warm start)
      std::vector<float> w(n);
      if (s >= 10)
        for (int j = 0; j < n; ++j) w[j] = j % 7 == 0 ? 0.0f : ds(rng);
      for (auto* f : runs) {
        if (s >= 10) f->set_weights(b, w.data());
        if (s % 5 == 4) f->reset_forces(b, 10, 15);  // and some markers start again from zero force
        f->set_markers(b, x[b].data(), y[b].data(), u.data(), v.data());
      }
    }
    for (std::size_t r = 0; r < runs.size(); ++r) {
      runs[r]->step();
      out[r].forces.push_back(runs[r]->group_forces());
      out[r].power.push_back(runs[r]->group_power());
    }
  }
  for (std::size_t r = 0; r < runs.size(); ++r)
    for (int b = 0; b < nb; ++b) out[r].fields.push_back(runs[r]->fields(b));
  return out;
}

struct Difference {
  double force = 0.0, power = 0.0, field = 0.0;
};
Difference difference(const RunResult& a, const RunResult& c) {
  Difference d;
  for (std::size_t s = 0; s < a.forces.size(); ++s) {
    EXPECT_EQ(a.forces[s].size(), c.forces[s].size());
    EXPECT_EQ(a.power[s].size(), c.power[s].size());
    d.force = std::max(d.force, max_rel(a.forces[s], c.forces[s]));
    d.power = std::max(d.power, max_rel(a.power[s], c.power[s]));
  }
  for (std::size_t b = 0; b < a.fields.size(); ++b) {
    const lbm::Fields& p = a.fields[b];
    const lbm::Fields& q = c.fields[b];
    d.field = std::max({d.field, max_rel(p.rho, q.rho), max_rel(p.ux, q.ux), max_rel(p.uy, q.uy)});
  }
  return d;
}

// CUDA (fixed-point spreading) against the CPU reference (ordered float spreading): the same
// within 1e-5 relative; what differs is the summation's rounding, not the order of atomics
TEST(IbmGpu, CpuAndCudaAgreeOnRandomMarkerSets) {
  if (!ibm::cuda_available()) GTEST_SKIP() << "no CUDA device";
  const int nb = 3, nx = 96, ny = 64, M = 120, steps = 20;
  std::mt19937 rng(2024);
  const lbm::BatchConfig cfg = random_batch(nb, nx, ny, rng);
  ibm::FluidOptions fo;
  fo.marker_capacity = M;
  auto cpu = ibm::FluidBatch::create(ibm::Backend::cpu, cfg, fo);
  auto gpu = ibm::FluidBatch::create(ibm::Backend::cuda, cfg, fo);
  const std::vector<RunResult> r = random_marker_runs({cpu.get(), gpu.get()}, nb, M, steps, rng);
  const Difference d = difference(r[0], r[1]);
  std::printf("[ibm cpu vs cuda] %d steps: max relative difference of group forces %.3g, of group power %.3g, of "
              "fields %.3g\n",
              steps, d.force, d.power, d.field);
  EXPECT_LE(d.force, 1e-5);
  EXPECT_LE(d.power, 1e-5);
  EXPECT_LE(d.field, 1e-5);
}

// Results must be reproducible for the same inputs and backend: two CUDA runs of the random
// marker sets give the same bits (fixed-point spreading; float atomics did not), and the
// ordered spreading run on the GPU (one thread per domain) agrees with them to rounding
TEST(IbmGpu, CudaRunsAreBitwiseReproducible) {
  if (!ibm::cuda_available()) GTEST_SKIP() << "no CUDA device";
  const int nb = 3, nx = 96, ny = 64, M = 120, steps = 20;
  std::mt19937 rng(2025);
  const lbm::BatchConfig cfg = random_batch(nb, nx, ny, rng);
  ibm::FluidOptions fo;
  fo.marker_capacity = M;
  auto g1 = ibm::FluidBatch::create(ibm::Backend::cuda, cfg, fo);
  auto g2 = ibm::FluidBatch::create(ibm::Backend::cuda, cfg, fo);
  ibm::FluidOptions fo_ordered = fo;
  fo_ordered.ib.spreading = ibm::Spreading::ordered;
  auto go = ibm::FluidBatch::create(ibm::Backend::cuda, cfg, fo_ordered);
  const std::vector<RunResult> r = random_marker_runs({g1.get(), g2.get(), go.get()}, nb, M, steps, rng);
  const Difference same = difference(r[0], r[1]);
  const Difference ordered = difference(r[0], r[2]);
  std::printf("[ibm cuda] two runs: forces %.3g, power %.3g, fields %.3g; fixed point vs ordered on the GPU: "
              "forces %.3g, power %.3g, fields %.3g\n",
              same.force, same.power, same.field, ordered.force, ordered.power, ordered.field);
  EXPECT_EQ(same.force, 0.0);
  EXPECT_EQ(same.power, 0.0);
  EXPECT_EQ(same.field, 0.0);
  EXPECT_LE(ordered.force, 1e-5);
  EXPECT_LE(ordered.power, 1e-5);
  EXPECT_LE(ordered.field, 1e-5);
}

// force() repeated within one step on the device (the implicit coupling's sub-iterations,
// tests/ibm/repeat_force.h): the same answer for the same markers, to the bit as on the CPU
// (fixed-point spreading)
TEST(IbmGpu, RepeatedForceDependsOnTheMarkersOnly) {
  if (!ibm::cuda_available()) GTEST_SKIP() << "no CUDA device";
  const ibm_test::RepeatForceResult r = ibm_test::repeat_force(ibm::Backend::cuda);
  std::printf("[ibm cuda] repeat: same markers %.3g, other markers %.3g, fields %.3g\n", r.same_markers, r.other_markers,
              r.fields);
  EXPECT_EQ(r.same_markers, 0.0);
  EXPECT_GT(r.other_markers, 0.1);
  EXPECT_EQ(r.fields, 0.0);
}

// the wake metrics' row sums formed on the device (FluidBatch::wake_row_sums, kernels/
// wake_sums.h) against the same sums on the CPU backend, and against the host functor run on
// the velocity field the GPU hands out: a rotated window whose clip box is offset in each domain
TEST(IbmGpu, WakeRowSumsOnTheDeviceMatchTheCpu) {
  if (!ibm::cuda_available()) GTEST_SKIP() << "no CUDA device";
  const int nb = 3, nx = 96, ny = 64;
  std::mt19937 rng(77);
  const lbm::BatchConfig cfg = random_batch(nb, nx, ny, rng);
  ibm::FluidOptions fo;
  auto cpu = ibm::FluidBatch::create(ibm::Backend::cpu, cfg, fo);
  auto gpu = ibm::FluidBatch::create(ibm::Backend::cuda, cfg, fo);
  for (int s = 0; s < 5; ++s) {
    cpu->step();
    gpu->step();
  }
  lbm::WakeGeometry g;
  g.sx = 27.3;  // snout, node coordinates of the domain
  g.sy = 29.6;
  const double h = 3.14159265358979323846 + 0.4;  // heading, rotated from −x
  g.tx = -std::cos(h);
  g.ty = -std::sin(h);
  g.nx = -g.ty;
  g.ny = g.tx;
  g.length_lu = 10.0;
  g.i0 = 8; g.i1 = 85; g.j0 = 6; g.j1 = 53;  // clip box: the device forms u on nodes 7 … 86 × 5 … 54
  double worst = 0.0, worst_host = 0.0, nodes = 0.0;
  for (int b = 0; b < nb; ++b) {
    const std::vector<double> rc = cpu->wake_row_sums(b, g), rg = gpu->wake_row_sums(b, g);
    ASSERT_EQ(rc.size(), static_cast<std::size_t>(g.rows()) * lbm::kWakeSums);
    ASSERT_EQ(rg.size(), rc.size());
    const lbm::Fields f = gpu->fields(b);
    std::vector<double> rh(rc.size());
    ts::CpuExec::for_each(g.rows(), lbm::WakeRowSums{f.ux.data(), f.uy.data(), f.nx, g, rh.data()});
    double tc[lbm::kWakeSums] = {}, tg[lbm::kWakeSums] = {}, th[lbm::kWakeSums] = {};
    for (std::size_t k = 0; k < rc.size(); ++k) {
      tc[k % lbm::kWakeSums] += rc[k];
      tg[k % lbm::kWakeSums] += rg[k];
      th[k % lbm::kWakeSums] += rh[k];
    }
    EXPECT_EQ(tc[0], tg[0]) << "the window's node count must be the same on both backends";
    nodes += tg[0];
    for (int k = 1; k < lbm::kWakeSums; ++k) {
      worst = std::max(worst, std::abs(tg[k] - tc[k]) / std::abs(tc[k]));
      worst_host = std::max(worst_host, std::abs(tg[k] - th[k]) / std::abs(th[k]));
    }
  }
  std::printf("[wake row sums] %.0f window nodes: max relative difference cuda vs cpu %.3g, device vs host functor %.3g\n",
              nodes, worst, worst_host);
  EXPECT_GT(nodes, 500.0);
  EXPECT_LE(worst, 1e-4);
  EXPECT_LE(worst_host, 1e-12);
}

}  // namespace
