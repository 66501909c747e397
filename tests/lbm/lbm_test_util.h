// Helpers shared by the lbm tests: channel set-ups, error norms, convergence orders.
#pragma once

#include <omp.h>

#include <cmath>
#include <vector>

#include "kernels/exec.h"
#include "lbm/lattice.h"

namespace lbm::test {

using CpuLattice = Lattice<ts::CpuExec>;

inline DomainConfig box(int nx, int ny, double tau, Collision c) {
  DomainConfig d;
  d.nx = nx;
  d.ny = ny;
  d.tau = tau;
  d.collision = c;
  return d;
}

inline void set_edges(DomainConfig& d, EdgeKind left, EdgeKind right, EdgeKind bottom, EdgeKind top) {
  d.edges[edge_left].kind = left;
  d.edges[edge_right].kind = right;
  d.edges[edge_bottom].kind = bottom;
  d.edges[edge_top].kind = top;
}

// u_x of the nodes of column x of a domain's fields, bottom to top
inline std::vector<double> column_ux(const Fields& f, int x) {
  std::vector<double> u(f.ny);
  for (int y = 0; y < f.ny; ++y) u[y] = f.ux[static_cast<std::size_t>(y) * f.nx + x];
  return u;
}

// Plane Poiseuille profile at the node centres of a column of ny nodes between half-way
// bounce-back walls (at y = -1/2 and ny - 1/2), body force density g, viscosity nu, density rho:
// u(y) = g / (2 rho nu) (y + 1/2)(ny - 1/2 - y) (tests/lbm/poiseuille_test.cpp gives the source)
inline std::vector<double> poiseuille_profile(int ny, double g, double nu, double rho = 1.0) {
  std::vector<double> u(ny);
  for (int y = 0; y < ny; ++y) u[y] = g / (2.0 * rho * nu) * (y + 0.5) * (ny - 0.5 - y);
  return u;
}

// relative L2 norm sqrt(sum (a - b)^2 / sum b^2)
inline double rel_l2(const std::vector<double>& a, const std::vector<double>& b) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    num += (a[i] - b[i]) * (a[i] - b[i]);
    den += b[i] * b[i];
  }
  return std::sqrt(num / den);
}

// observed order between two resolutions n1 < n2 with errors e1, e2
inline double order(double e1, double e2, double n1, double n2) { return std::log(e1 / e2) / std::log(n2 / n1); }

// Runs the CPU kernels on one thread while alive: the test domains are a few hundred to a few
// thousand nodes, for which the OpenMP fork/join of every step costs more than the step.
class SerialOmp {
 public:
  SerialOmp() : saved_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~SerialOmp() { omp_set_num_threads(saved_); }
  SerialOmp(const SerialOmp&) = delete;
  SerialOmp& operator=(const SerialOmp&) = delete;

 private:
  int saved_;
};

}  // namespace lbm::test
