// Tests of the quasi-Newton sub-iterations of the strongly coupled scheme (fsi/coupling_qn.h) on
// maps with a known fixed point: a steep linear map like the added-mass answer of a light
// articulated body, dH/dx with eigenvalues −2 … −25, where the plain fixed point diverges.
#include "fsi/coupling_qn.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace {

constexpr int kN = 33;  // 11 links × (Fx, Fy, Tz)

// H(x) = A x + b with A = −(D + C): D the per-link "added-mass ratios" 2 … 25, C a symmetric
// coupling of neighbours (the joints)
struct SteepMap {
  Eigen::MatrixXd A;
  SteepMap() : A(Eigen::MatrixXd::Zero(kN, kN)) {
    for (int i = 0; i < kN; ++i) {
      A(i, i) = -(2.0 + 23.0 * (i % 11) / 10.0);
      if (i + 3 < kN) A(i, i + 3) = A(i + 3, i) = -1.5;
    }
  }
  Eigen::VectorXd fixed_point(const Eigen::VectorXd& b) const {
    return (Eigen::MatrixXd::Identity(kN, kN) - A).lu().solve(b);
  }
};

// iterations until ‖h − x‖ ≤ tol ‖h‖ (at most `max`), from x = x0; the converged x in *out
int iterate(fsi::LoadCoupler& qn, const SteepMap& m, const Eigen::VectorXd& b, Eigen::VectorXd x, int max,
            double tol, Eigen::VectorXd* out) {
  qn.begin_step();
  Eigen::VectorXd next(kN);
  for (int k = 1; k <= max; ++k) {
    const Eigen::VectorXd h = m.A * x + b;
    const double res = qn.update(x.data(), h.data(), next.data());
    if (res <= tol * qn.answer_norm()) {
      *out = x;
      return k;
    }
    x = next;
  }
  *out = x;
  return max + 1;
}

}  // namespace

TEST(LoadCoupler, ConvergesOnASteepLinearMapWhereThePlainFixedPointDiverges) {
  const SteepMap m;
  Eigen::VectorXd b(kN);
  for (int i = 0; i < kN; ++i) b[i] = std::sin(0.7 * i) + 0.3;
  const Eigen::VectorXd xs = m.fixed_point(b);
  // the plain fixed point x ← H(x) grows by the spectral radius (≥ 25) per step
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kN);
  for (int k = 0; k < 5; ++k) x = m.A * x + b;
  EXPECT_GT((x - xs).norm(), 1e5 * xs.norm());

  fsi::LoadCoupler qn(kN, std::vector<double>(kN, 1.0), fsi::CouplerOptions{1.0 / 27.0, 4});
  Eigen::VectorXd sol;
  const int k = iterate(qn, m, b, Eigen::VectorXd::Zero(kN), 100, 1e-10, &sol);
  std::printf("first step: %d evaluations, error %.3e\n", k, (sol - xs).norm() / xs.norm());
  EXPECT_LE(k, kN + 2);  // a secant method on a linear map: at most n + 1 steps (+ the check)
  EXPECT_LT((sol - xs).norm(), 1e-8 * xs.norm());
}

TEST(LoadCoupler, ColumnsOfEarlierStepsMakeTheNextStepsConvergeInAFewIterations) {
  const SteepMap m;
  fsi::LoadCoupler reuse(kN, std::vector<double>(kN, 1.0), fsi::CouplerOptions{1.0 / 27.0, 4});
  fsi::LoadCoupler fresh(kN, std::vector<double>(kN, 1.0), fsi::CouplerOptions{1.0 / 27.0, 0});
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kN), y = x, sol;
  int k_reuse = 0, k_fresh = 0;
  for (int step = 0; step < 6; ++step) {
    Eigen::VectorXd b(kN);
    for (int i = 0; i < kN; ++i) b[i] = std::sin(0.7 * i + 0.2 * step) + 0.3;  // a slowly changing load
    const Eigen::VectorXd xs = m.fixed_point(b);
    k_reuse = iterate(reuse, m, b, x, 100, 1e-6, &sol);
    EXPECT_LT((sol - xs).norm(), 1e-5 * xs.norm()) << "step " << step;
    x = sol;
    k_fresh = iterate(fresh, m, b, y, 100, 1e-6, &sol);
    y = sol;
    std::printf("step %d: %d evaluations with the kept columns, %d without\n", step, k_reuse, k_fresh);
  }
  EXPECT_LE(k_reuse, 3);  // the Jacobian is known from the earlier steps
  EXPECT_GT(k_fresh, 10);
}

TEST(LoadCoupler, ScalesTorquesAgainstForces) {
  // the same map in other units: unknown i multiplied by u_i; with scale u_i the iterates are the
  // same numbers in those units
  const SteepMap m;
  Eigen::VectorXd u(kN), b(kN);
  for (int i = 0; i < kN; ++i) {
    u[i] = (i % 3 == 2) ? 1e-2 : 1.0;  // torques [N m] over a lever of 1 cm
    b[i] = std::cos(0.3 * i);
  }
  fsi::LoadCoupler a(kN, std::vector<double>(kN, 1.0), fsi::CouplerOptions{0.05, 2});
  fsi::LoadCoupler s(kN, std::vector<double>(u.data(), u.data() + kN), fsi::CouplerOptions{0.05, 2});
  a.begin_step();
  s.begin_step();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kN), xu = x, nx(kN), nxu(kN);
  for (int k = 0; k < 8; ++k) {
    const Eigen::VectorXd h = m.A * x + b;
    const Eigen::VectorXd hu = (u.array() * (m.A * (xu.array() / u.array()).matrix() + b).array()).matrix();
    a.update(x.data(), h.data(), nx.data());
    s.update(xu.data(), hu.data(), nxu.data());
    x = nx;
    xu = nxu;
    EXPECT_LT((xu.array() / u.array() - x.array()).matrix().norm(), 1e-9 * (1.0 + x.norm())) << "iteration " << k;
  }
}

TEST(LoadCoupler, RejectsBadOptions) {
  EXPECT_THROW(fsi::LoadCoupler(0, {}, fsi::CouplerOptions{}), std::invalid_argument);
  EXPECT_THROW(fsi::LoadCoupler(2, {1.0}, fsi::CouplerOptions{}), std::invalid_argument);
  EXPECT_THROW(fsi::LoadCoupler(2, {1.0, 0.0}, fsi::CouplerOptions{}), std::invalid_argument);
  EXPECT_THROW(fsi::LoadCoupler(1, {1.0}, fsi::CouplerOptions{0.0, 1}), std::invalid_argument);
  EXPECT_THROW(fsi::LoadCoupler(1, {1.0}, fsi::CouplerOptions{0.5, -1}), std::invalid_argument);
}
