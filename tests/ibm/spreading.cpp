// The two spreading modes of kernels/ibm_forcing.h ("Spreading"), both on the CPU backend: the
// ordered float sums (the CPU's default) and the fixed-point integer sums (the GPU's default,
// run here on CPU threads with OpenMP atomics, so the same functors are exercised). The GPU's
// own checks are in tests/gpu/ibm_cpu_vs_cuda.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>
#include <vector>

#include "ibm/forcing.h"

namespace {

// two domains, each with n markers scattered in a 14 × 14 patch (many share box nodes), in a
// random flow; the markers of domain b in the order perm[b]
struct Scene {
  int n = 150;
  std::vector<std::vector<float>> x, y, u, v, ds;
  std::vector<std::vector<int>> group;
};

Scene scene(unsigned seed) {
  Scene s;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> p(0.0f, 14.0f), w(-0.03f, 0.03f), d(0.3f, 1.1f);
  for (int b = 0; b < 2; ++b) {
    s.x.emplace_back();
    s.y.emplace_back();
    s.u.emplace_back();
    s.v.emplace_back();
    s.ds.emplace_back();
    s.group.emplace_back();
    for (int j = 0; j < s.n; ++j) {
      s.x[b].push_back(10.0f + 8.0f * b + p(rng));
      s.y[b].push_back(9.0f + p(rng));
      s.u[b].push_back(w(rng));
      s.v[b].push_back(w(rng));
      s.ds[b].push_back(d(rng));
      s.group[b].push_back(j % 3);
    }
  }
  return s;
}

// the flow every box sees: ρ and u* of the global node (x, y)
void flow(int x, int y, float& rho, float& u, float& v) {
  rho = 1.0f + 0.01f * std::sin(0.3f * x + 0.2f * y);
  u = 0.04f * std::cos(0.25f * y) + 0.001f * x;
  v = -0.03f * std::sin(0.2f * x);
}

struct Solved {
  std::vector<float> fx, fy;  // the box force density of each domain, rows of its box
  std::vector<float> Fx, Fy;  // marker forces, in the scene's marker order
  std::size_t area0 = 0;      // nodes of domain 0's box (its rows come first in fx, fy)
};

// solve `steps` steps of the scene (the markers moving by their velocities, warm-started) with
// the given spreading and the markers of each domain in the order `order`
Solved solve(const Scene& s, ibm::Spreading mode, const std::vector<int>& order, int steps = 3) {
  ibm::IbOptions opt;
  opt.spreading = mode;
  const int nx = 48, ny = 40;
  ibm::Forcing<ts::CpuExec> ib(2, nx, ny, s.n, opt);
  auto pick = [&](const std::vector<float>& a) {
    std::vector<float> r(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) r[k] = a[order[k]];
    return r;
  };
  for (int b = 0; b < 2; ++b) {
    std::vector<int> g(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) g[k] = s.group[b][order[k]];
    const std::vector<float> ds = pick(s.ds[b]);
    ib.set_layout(b, s.n, ds.data(), g.data(), 3);
  }
  for (int t = 0; t < steps; ++t) {
    for (int b = 0; b < 2; ++b) {
      std::vector<float> x = pick(s.x[b]), y = pick(s.y[b]);
      const std::vector<float> u = pick(s.u[b]), v = pick(s.v[b]);
      for (std::size_t k = 0; k < x.size(); ++k) {
        x[k] += t * u[k];
        y[k] += t * v[k];
      }
      ib.set_markers(b, x.data(), y.data(), u.data(), v.data());
    }
    ibm::BoxView bx = ib.box();
    for (int b = 0; b < 2; ++b) {
      const ibm::BoxRect r = ib.rect(b);
      for (int j = 0; j < r.h; ++j)
        for (int i = 0; i < r.w; ++i) {
          const std::int64_t n = b * bx.capacity + static_cast<std::int64_t>(j) * r.w + i;
          flow(r.ox + i, r.oy + j, bx.rho[n], bx.ux[n], bx.uy[n]);
        }
    }
    ib.solve();
  }
  Solved out;
  ibm::BoxView bx = ib.box();
  for (int b = 0; b < 2; ++b) {
    const ibm::BoxRect r = ib.rect(b);
    if (b == 0) out.area0 = static_cast<std::size_t>(r.w) * r.h;
    for (std::int64_t n = 0; n < static_cast<std::int64_t>(r.w) * r.h; ++n) {
      out.fx.push_back(bx.fx[b * bx.capacity + n]);
      out.fy.push_back(bx.fy[b * bx.capacity + n]);
    }
  }
  std::vector<float> Fx, Fy;
  ib.marker_forces(Fx, Fy);
  out.Fx.assign(Fx.size(), 0.0f);
  out.Fy.assign(Fy.size(), 0.0f);
  for (int b = 0; b < 2; ++b)
    for (std::size_t k = 0; k < order.size(); ++k) {
      out.Fx[b * s.n + order[k]] = Fx[b * s.n + k];
      out.Fy[b * s.n + order[k]] = Fy[b * s.n + k];
    }
  return out;
}

double max_abs(const std::vector<float>& a) {
  double m = 0.0;
  for (float v : a) m = std::max(m, static_cast<double>(std::fabs(v)));
  return m;
}
double max_diff(const std::vector<float>& a, const std::vector<float>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::fabs(static_cast<double>(a[i]) - b[i]));
  return m;
}
bool bitwise_equal(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

std::vector<int> identity(int n) {
  std::vector<int> o(n);
  std::iota(o.begin(), o.end(), 0);
  return o;
}

// Fixed-point sums differ from the ordered float sums only by rounding: each contribution is
// rounded to 2^-40 and the float sum carries about 6e-8 of the largest value, so after three
// warm-started steps of four iterations the two agree to 1e-5 of the largest force.
TEST(IbmSpreading, FixedPointAgreesWithOrderedSums) {
  const Scene s = scene(11);
  const Solved a = solve(s, ibm::Spreading::ordered, identity(s.n));
  const Solved f = solve(s, ibm::Spreading::fixed_point, identity(s.n));
  ASSERT_EQ(a.fx.size(), f.fx.size());
  const double scale = std::max(max_abs(a.fx), max_abs(a.fy));
  const double fscale = std::max(max_abs(a.Fx), max_abs(a.Fy));
  const double box = std::max(max_diff(a.fx, f.fx), max_diff(a.fy, f.fy)) / scale;
  const double mk = std::max(max_diff(a.Fx, f.Fx), max_diff(a.Fy, f.Fy)) / fscale;
  std::printf("[spreading] fixed point vs ordered: box force %.3g, marker force %.3g (relative to the largest)\n",
              box, mk);
  EXPECT_GT(scale, 1e-3);
  EXPECT_LE(box, 1e-5);
  EXPECT_LE(mk, 1e-5);
}

// The point of fixed-point sums: the same markers in another order give the same bits. The
// ordered float sums of the same permutation do not (this is what float atomics on the GPU
// did from run to run), so the check can fail.
TEST(IbmSpreading, FixedPointSumsDoNotDependOnTheMarkerOrder) {
  const Scene s = scene(12);
  std::vector<int> shuffled = identity(s.n);
  std::mt19937 rng(5);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  const Solved f1 = solve(s, ibm::Spreading::fixed_point, identity(s.n));
  const Solved f2 = solve(s, ibm::Spreading::fixed_point, shuffled);
  EXPECT_TRUE(bitwise_equal(f1.fx, f2.fx));
  EXPECT_TRUE(bitwise_equal(f1.fy, f2.fy));
  EXPECT_TRUE(bitwise_equal(f1.Fx, f2.Fx));
  EXPECT_TRUE(bitwise_equal(f1.Fy, f2.Fy));
  const Solved o1 = solve(s, ibm::Spreading::ordered, identity(s.n));
  const Solved o2 = solve(s, ibm::Spreading::ordered, shuffled);
  EXPECT_FALSE(bitwise_equal(o1.fx, o2.fx) && bitwise_equal(o1.fy, o2.fy))
      << "float sums in another order came out bitwise equal: the scene no longer tests the order";
  std::printf("[spreading] shuffled markers: ordered float sums differ by up to %.3g (relative), fixed point by 0\n",
              std::max(max_diff(o1.fx, o2.fx), max_diff(o1.fy, o2.fy)) / max_abs(o1.fx));
}

// A contribution out of the fixed-point range (here a marker that wants 1e6 lu/ts) makes its
// own domain's box force NaN, as a diverging domain is on the CPU, and leaves the other
// domain's as it was.
TEST(IbmSpreading, AnOutOfRangeForceMakesOnlyItsDomainNaN) {
  Scene s = scene(13);
  const Solved ok = solve(s, ibm::Spreading::fixed_point, identity(s.n), 1);
  s.u[1][7] = 1.0e6f;
  const Solved bad = solve(s, ibm::Spreading::fixed_point, identity(s.n), 1);
  ASSERT_EQ(ok.fx.size(), bad.fx.size());
  const std::size_t n0 = bad.area0;
  ASSERT_GT(n0, 0u);
  ASSERT_LT(n0, bad.fx.size());
  for (std::size_t k = 0; k < n0; ++k) {
    ASSERT_EQ(ok.fx[k], bad.fx[k]) << "domain 0, box node " << k;
    ASSERT_EQ(ok.fy[k], bad.fy[k]) << "domain 0, box node " << k;
  }
  for (std::size_t k = n0; k < bad.fx.size(); ++k) {
    ASSERT_TRUE(std::isnan(bad.fx[k]) && std::isnan(bad.fy[k])) << "domain 1, box node " << k - n0;
  }
}

}  // namespace
