// The random-marker run behind IbmGpu.CpuAndCudaAgreeOnRandomMarkerSets,
// IbmGpu.CudaRunsAreBitwiseReproducible (CUDA) and IbmFluid.FixedPointSpreadingMatchesOrdered
// (CPU): B domains of random initial fields (periodic or inflow/outflow, MRT or BGK), random
// markers in a 30 × 30 patch of each (many share nodes) that move every step, get new weights
// from step 10 on (some 0) and have some forces reset every 5 steps; every batch of a run is
// driven identically, and the group forces and power of every step and the final fields are kept.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "ibm/fluid_batch.h"
#include "repeat_force.h"

namespace ibm_test {

inline lbm::BatchConfig random_batch(int nb, int nx, int ny, std::mt19937& rng) {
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

// what the random-marker run leaves: per step the group forces and power, at the end the fields
struct RunResult {
  std::vector<std::vector<double>> forces, power;
  std::vector<lbm::Fields> fields;
};

// the same random marker sets (moving every step; new weights in the later steps, some forces
// reset) in the same random initial fields, driven identically in every batch of `runs`
inline std::vector<RunResult> random_marker_runs(const std::vector<ibm::FluidBatch*>& runs, int nb, int M, int steps,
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

// the set-up the random-marker tests share: 3 domains of 96 × 64 nodes, up to 120 markers,
// 20 steps; the generator goes on from the initial fields to the markers, as one stream
struct RandomMarkerCase {
  static constexpr int nb = 3, nx = 96, ny = 64, M = 120, steps = 20;
  std::mt19937 rng;
  lbm::BatchConfig cfg;
  ibm::FluidOptions fo;  // marker capacity M, the other options at their defaults
  explicit RandomMarkerCase(unsigned seed) : rng(seed), cfg(random_batch(nb, nx, ny, rng)) { fo.marker_capacity = M; }
  std::vector<RunResult> run(const std::vector<ibm::FluidBatch*>& runs) {
    return random_marker_runs(runs, nb, M, steps, rng);
  }
};

struct Difference {
  double force = 0.0, power = 0.0, field = 0.0;
};
inline Difference difference(const RunResult& a, const RunResult& c) {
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

}  // namespace ibm_test
