// The sub-iterations of the strongly coupled scheme (EpisodeConfig::coupling = implicit,
// docs/COUPLING.md): within one time step, the loads x given to the body are iterated until the
// fluid's answer h = H(x) — the body stepped with x, its markers forced into the fluid, the
// fluid's loads on the links — equals them. H is a steep map for a light body: the fluid that
// the markers drag along answers the body's acceleration within the step, dH/dx ≈ −(m_f + m_k)/M
// per link, −12 … −25 for the neutrally buoyant trout (load_relaxation.h), so the plain
// fixed point x ← H(x) diverges and a relaxed one needs ~1/(1 + r) steps per decade.
//
// The update is the interface quasi-Newton method with an inverse Jacobian from least squares
// (IQN-ILS, Degroote, Bathe & Vierendeels 2009, Comput. Struct. 87, 793), with the secant
// columns of the last `reuse_steps` time steps kept (Degroote & Vierendeels 2011, Comput. Struct.
// 89, 2011): with the residual r = h − x and the columns V = [Δr], X = [Δx] of successive
// iterates, c = argmin ‖V c + r‖ and
//     x_next = x + X c + ω0 (r + V c),
// the secant step in the span of V and a relaxed fixed-point step (weight ω0, the explicit
// scheme's load_relaxation) in what V does not span. On a linear H with n unknowns the iteration
// converges in at most n + 1 evaluations; with reused columns of a slowly changing H, in a few.
// Columns of earlier steps describe a slightly different map: when an iteration fails to halve the
// residual, the rest of that step uses its own columns only (they limit the reachable accuracy
// otherwise: at a tolerance of 1e-6 the neutral trout needed 30 answers a step with them, 9
// without). Forces [N] and torques [N·m] are compared after dividing the torques by a length
// (`scale`).
//
// Example:
//   fsi::LoadCoupler qn(33, scale, fsi::CouplerOptions{0.04, 4});
//   qn.begin_step();
//   for (int k = 0; k < 30; ++k) {
//     h = fluid_answer(x);
//     if (qn.update(x.data(), h.data(), next.data()) <= tol * std::max(qn.answer_norm(), floor)) break;
//     x = next;
//   }
#pragma once

#include <deque>
#include <vector>

namespace fsi {

struct CouplerOptions {
  double first_weight = 0.1;  // ω0, relaxation where the columns give no secant information
  int reuse_steps = 4;        // time steps whose secant columns are kept (0: this step's only)
};

class LoadCoupler {
 public:
  // n unknowns; scale[i] > 0 divides unknown i before norms and least squares
  LoadCoupler(int n, std::vector<double> scale, CouplerOptions opt);

  // a new time step: this step's columns join the kept ones, the oldest step's are dropped
  void begin_step();
  // x: the loads the body was stepped with; h: the fluid's answer H(x). Writes the next guess and
  // returns the scaled residual norm ‖h − x‖.
  double update(const double* x, const double* h, double* next);
  double answer_norm() const { return answer_norm_; }  // scaled ‖h‖ of the last update

 private:
  struct Column {
    std::vector<double> dr, dx;  // scaled
  };
  int n_;
  std::vector<double> scale_;
  CouplerOptions opt_;
  std::deque<std::vector<Column>> kept_;  // columns of earlier steps, newest first
  std::vector<Column> now_;               // this step's
  std::vector<double> x_prev_, r_prev_;   // scaled, of the previous update of this step
  bool have_prev_ = false;
  bool use_kept_ = true;  // this step still trusts the columns of earlier steps
  double res_prev_ = 0.0;
  double answer_norm_ = 0.0;
};

}  // namespace fsi
