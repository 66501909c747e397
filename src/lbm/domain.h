// Configuration of a lattice-Boltzmann batch: B domains of the same nx x ny nodes, each with its
// own relaxation, collision model, edge boundary conditions, body force and initial condition.
// Validated once (BatchConfig::validate) before anything is allocated; the kernels never see it.
//
// Example: a body-force driven channel, periodic in x, walls in y, MRT, tau = 0.8
//   lbm::DomainConfig d;
//   d.nx = 4; d.ny = 32; d.tau = 0.8;
//   d.edges[lbm::edge_left].kind = d.edges[lbm::edge_right].kind = lbm::edge_periodic;
//   d.force_x = 1e-6f;
//   lbm::BatchConfig batch{{d}};
//   batch.validate();   // throws std::invalid_argument naming the domain and the field
#pragma once

#include <array>
#include <string>
#include <vector>

#include "kernels/lbm_view.h"

namespace lbm {

enum class Collision { bgk, mrt };

// Boundary condition of one edge (see kernels/lbm_boundary.h for the schemes).
struct EdgeConfig {
  EdgeKind kind = edge_wall;
  // wall / velocity edges: uniform wall or inlet velocity [lu/ts], used when no profile is given
  float ux = 0.0f, uy = 0.0f;
  // optional per-node velocity along the edge (left/right: ny values, bottom/top: nx values)
  std::vector<float> profile_ux, profile_uy;
  // pressure edges: prescribed density (p = cs^2 rho) [lattice density]
  float rho = 1.0f;
};

// MRT rates other than the shear rate s_nu = 1/tau. Defaults: s_e = 1.64 and s_eps = 1.54 as in
// Lallemand & Luo (2000), §IV; s_q < 0 selects s_q = 8(2 - s_nu)/(8 - s_nu), which makes
// Lambda = (1/s_nu - 1/2)(1/s_q - 1/2) = 3/16 so that half-way bounce-back walls lie exactly
// half-way for any viscosity (Ginzburg & d'Humières 2003, Phys. Rev. E 68, 066614).
struct MrtRates {
  float s_e = 1.64f;
  float s_eps = 1.54f;
  float s_q = -1.0f;
};

enum class InitialKind { rest, uniform, fields };

// Initial populations are the equilibrium of (rho, u): at rest (rho = 1, u = 0), uniform
// (rho, ux, uy below), or given per node (fields, index y*nx + x).
struct InitialCondition {
  InitialKind kind = InitialKind::rest;
  float rho = 1.0f, ux = 0.0f, uy = 0.0f;
  std::vector<float> rho_field, ux_field, uy_field;
};

struct DomainConfig {
  int nx = 0, ny = 0;  // nodes
  // relaxation: exactly one of tau (> 0.5) or the lattice viscosity nu_lu (> 0, tau = 3 nu + 1/2)
  double tau = 0.0;
  double nu_lu = 0.0;
  Collision collision = Collision::mrt;
  MrtRates mrt;
  std::array<EdgeConfig, 4> edges;  // indexed by lbm::Edge: left, right, bottom, top
  float force_x = 0.0f, force_y = 0.0f;  // uniform body force density [lattice force per node]
  // Smagorinsky constant C of a subgrid eddy viscosity (C Delta)^2 |S| added to the molecular one
  // (kernels/lbm_collision.h, smagorinsky_rate); MRT only; 0 = off (the plain kernel, bitwise).
  // Typical C: 0.1-0.2.
  double smagorinsky_c = 0.0;
  InitialCondition init;

  double relaxation_time() const { return tau > 0.0 ? tau : 3.0 * nu_lu + 0.5; }
  double viscosity_lu() const { return (relaxation_time() - 0.5) / 3.0; }
  // the MRT energy-flux rate actually used (resolves the s_q < 0 default)
  float s_q() const;
  // the kernel parameters of this domain (the edge velocities go to the edge profile array)
  DomainParams params() const;
};

struct BatchConfig {
  std::vector<DomainConfig> domains;
  // nodes of each domain's immersed-boundary force box (0: no boxes)
  long long force_box_capacity = 0;

  int size() const { return static_cast<int>(domains.size()); }
  // throws std::invalid_argument naming the domain, the field, what was expected and found
  void validate() const;
};

const char* edge_name(int e);
const char* edge_kind_name(EdgeKind k);

}  // namespace lbm
