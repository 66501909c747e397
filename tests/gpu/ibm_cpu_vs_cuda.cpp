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
#include "../ibm/random_markers.h"
#include "../ibm/repeat_force.h"

namespace {

using ibm_test::difference;
using ibm_test::Difference;
using ibm_test::max_rel;
using ibm_test::random_batch;
using ibm_test::RandomMarkerCase;
using ibm_test::RunResult;

// CUDA (fixed-point spreading) against the CPU reference (ordered float spreading): the same
// within 1e-5 relative; what differs is the summation's rounding, not the order of atomics
TEST(IbmGpu, CpuAndCudaAgreeOnRandomMarkerSets) {
  if (!ibm::cuda_available()) GTEST_SKIP() << "no CUDA device";
  RandomMarkerCase c(2024);
  auto cpu = ibm::FluidBatch::create(ibm::Backend::cpu, c.cfg, c.fo);
  auto gpu = ibm::FluidBatch::create(ibm::Backend::cuda, c.cfg, c.fo);
  const std::vector<RunResult> r = c.run({cpu.get(), gpu.get()});
  const Difference d = difference(r[0], r[1]);
  std::printf("[ibm cpu vs cuda] %d steps: max relative difference of group forces %.3g, of group power %.3g, of "
              "fields %.3g\n",
              c.steps, d.force, d.power, d.field);
  EXPECT_LE(d.force, 1e-5);
  EXPECT_LE(d.power, 1e-5);
  EXPECT_LE(d.field, 1e-5);
}

// Results must be reproducible for the same inputs and backend: two CUDA runs of the random
// marker sets give the same bits (fixed-point spreading; float atomics did not), and the
// ordered spreading run on the GPU (one thread per domain) agrees with them to rounding
TEST(IbmGpu, CudaRunsAreBitwiseReproducible) {
  if (!ibm::cuda_available()) GTEST_SKIP() << "no CUDA device";
  RandomMarkerCase c(2025);
  auto g1 = ibm::FluidBatch::create(ibm::Backend::cuda, c.cfg, c.fo);
  auto g2 = ibm::FluidBatch::create(ibm::Backend::cuda, c.cfg, c.fo);
  ibm::FluidOptions fo_ordered = c.fo;
  fo_ordered.ib.spreading = ibm::Spreading::ordered;
  auto go = ibm::FluidBatch::create(ibm::Backend::cuda, c.cfg, fo_ordered);
  const std::vector<RunResult> r = c.run({g1.get(), g2.get(), go.get()});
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
