// Per-marker immersed-boundary physics on the force box: interpolation, spreading, the
// multi-direct forcing correction and the force and torque per marker group. Written once as
// TS_HD functors; the CPU backend and the CUDA backend launch the same code.
//
// Data (all flat, B domains, capacity M markers and `box_cap` box nodes per domain):
//   markers  x, y (lu), u, v (lu/ts, the wanted velocity), ds (arc length per marker, lu),
//            group (0 .. G−1), the Lagrangian force density F (force per unit length, lattice
//            units; what the boundary does ON the fluid) and its last increment dF.
//   box      per domain an origin (ox, oy) and a size (w, h) in nodes; at local node
//            n = j*w + i (global node (ox + i, oy + j)): ρ, u* (the fluid velocity without the
//            IB force) and the IB force density f.
//
// The fluid velocity the IB sees is Guo's, u = u* + f / (2ρ) (Guo, Zheng & Shi 2002), so a
// force increment Δf changes it by Δf / (2ρ): the multi-direct forcing correction is
// ΔF = 2ρ (U_wanted − U) at each marker (Wu & Shu 2009, eq. 20, uses the same 2ρ/δt factor;
// iterated as in Wang, Fan & Luo 2008 and Kang & Hassan 2011).
//
// Spreading from many markers to shared nodes is deterministic on both backends: ordered on the
// CPU (the reference), fixed-point integer atomics on the GPU (see "Spreading" below).
#pragma once

#include <cmath>
#include <cstdint>

#include "kernels/exec.h"
#include "kernels/ibm_delta.h"

namespace ibm {

struct MarkerView {
  const float* x;
  const float* y;
  const float* u;
  const float* v;
  const float* ds;
  const int* group;
  const int* count;  // markers in use per domain
  float* Fx;
  float* Fy;
  float* dFx;
  float* dFy;
  float* rho;  // ρ interpolated at the marker
  int capacity;  // M
};

struct BoxView {
  const int* ox;  // per domain: origin and size of the box (nodes)
  const int* oy;
  const int* w;
  const int* h;
  int nx;  // the lattice size, the same for every domain (stencil nodes outside it are skipped)
  int ny;
  float* rho;
  float* ux;  // u* (without the IB force)
  float* uy;
  float* fx;  // IB force density, lattice units (force per node area)
  float* fy;
  std::int64_t capacity;  // box nodes per domain
};

// the velocity u = u* + f/(2ρ) and the density interpolated to one marker; nodes outside the
// lattice (markers within the kernel support of an edge) are skipped
struct Interpolated {
  float u, v, rho;
};

TS_HD inline Interpolated interpolate_at(const BoxView& bx, int b, DeltaKind kind, float X, float Y) {
  const Stencil1 sx = stencil(kind, X);
  const Stencil1 sy = stencil(kind, Y);
  const int ox = bx.ox[b], oy = bx.oy[b], w = bx.w[b], h = bx.h[b];
  const int nx = bx.nx, ny = bx.ny;
  const std::int64_t base = static_cast<std::int64_t>(b) * bx.capacity;
  float U = 0.0f, V = 0.0f, R = 0.0f;
  for (int jy = 0; jy < kStencil; ++jy) {
    const int gy = sy.i0 + jy;
    const int ly = gy - oy;
    if (sy.w[jy] == 0.0f || gy < 0 || gy >= ny || ly < 0 || ly >= h) continue;
    for (int jx = 0; jx < kStencil; ++jx) {
      const int gx = sx.i0 + jx;
      const int lx = gx - ox;
      if (sx.w[jx] == 0.0f || gx < 0 || gx >= nx || lx < 0 || lx >= w) continue;
      const std::int64_t n = base + static_cast<std::int64_t>(ly) * w + lx;
      const float wt = sx.w[jx] * sy.w[jy];
      const float r = bx.rho[n];
      const float half = 0.5f / r;
      U += wt * (bx.ux[n] + bx.fx[n] * half);
      V += wt * (bx.uy[n] + bx.fy[n] * half);
      R += wt * r;
    }
  }
  return {U, V, R};
}

// call add(n, w) for each box node n (index into the box arrays) in the kernel support of (X, Y)
// with its weight w, skipping nodes outside the lattice or the domain's box
template <class Add>
TS_HD inline void for_support(const BoxView& bx, int b, DeltaKind kind, float X, float Y, const Add& add) {
  const Stencil1 sx = stencil(kind, X);
  const Stencil1 sy = stencil(kind, Y);
  const int ox = bx.ox[b], oy = bx.oy[b], w = bx.w[b], h = bx.h[b];
  const int nx = bx.nx, ny = bx.ny;
  const std::int64_t base = static_cast<std::int64_t>(b) * bx.capacity;
  for (int jy = 0; jy < kStencil; ++jy) {
    const int gy = sy.i0 + jy;
    const int ly = gy - oy;
    if (sy.w[jy] == 0.0f || gy < 0 || gy >= ny || ly < 0 || ly >= h) continue;
    for (int jx = 0; jx < kStencil; ++jx) {
      const int gx = sx.i0 + jx;
      const int lx = gx - ox;
      if (sx.w[jx] == 0.0f || gx < 0 || gx >= nx || lx < 0 || lx >= w) continue;
      add(base + static_cast<std::int64_t>(ly) * w + lx, sx.w[jx] * sy.w[jy]);
    }
  }
}

// one multi-direct forcing correction at every marker (index = b*M + j): interpolate the current
// velocity, ΔF = 2ρ(U_wanted − U), accumulate F += ΔF and keep ΔF for spreading. With
// `first`, ρ at the marker is interpolated and stored (it does not change within a step).
struct CorrectMarkers {
  MarkerView mk;
  BoxView bx;
  DeltaKind kind;
  bool first;
  TS_HD void operator()(std::int64_t i) const {
    const int b = static_cast<int>(i / mk.capacity);
    const int j = static_cast<int>(i % mk.capacity);
    if (j >= mk.count[b]) return;
    const Interpolated ip = interpolate_at(bx, b, kind, mk.x[i], mk.y[i]);
    if (first) mk.rho[i] = ip.rho;
    const float two_rho = 2.0f * mk.rho[i];
    const float dfx = two_rho * (mk.u[i] - ip.u);
    const float dfy = two_rho * (mk.v[i] - ip.v);
    mk.dFx[i] = dfx;
    mk.dFy[i] = dfy;
    mk.Fx[i] += dfx;
    mk.Fy[i] += dfy;
  }
};

// ---- Spreading. Many markers add to the same box nodes. Two ways, both deterministic:
//
// ordered      one thread per domain walks that domain's markers in order and adds in float
//              (the CPU reference; domains own disjoint boxes, so no two threads touch a node).
// fixed point  one thread per marker; each contribution w·F·ds is rounded to a multiple of
//              2^-kFixedBits (lattice force density) and added with 64-bit integer atomics to an
//              accumulator per box node; ResolveFixed then adds the sums to f in float. Integer
//              addition is associative, so a node's sum is the same in whatever order the
//              threads run, which float atomics do not give (fixed-point force accumulation as in
//              GPU molecular dynamics: Le Grand, Götz & Walker, "SPFP: speed without compromise",
//              Comput. Phys. Commun. 184 (2013) 374). The GPU's default.
//
// Fixed-point range: with kFixedBits = 40 the resolution is 2^-40 ≈ 9.1e-13 and a node's sum
// may reach ±2^23 ≈ 8.4e6; a contribution that is not finite or exceeds kFixedLimit (far beyond
// any force a stable lattice carries) marks the domain, and ResolveFixed sets that domain's box
// force to NaN, so that a diverging domain fails as it does on the CPU instead of wrapping.
constexpr int kFixedBits = 40;
constexpr float kFixedLimit = 65536.0f;

TS_HD TS_FORCEINLINE unsigned long long to_fixed(float v) {
  const double scaled = static_cast<double>(v) * static_cast<double>(1ull << kFixedBits);
#if defined(__CUDA_ARCH__)
  return static_cast<unsigned long long>(__double2ll_rn(scaled));
#else
  return static_cast<unsigned long long>(std::llrint(scaled));  // to nearest, ties to even, as on the GPU
#endif
}
TS_HD TS_FORCEINLINE float from_fixed(unsigned long long q) {
  return static_cast<float>(static_cast<double>(static_cast<long long>(q)) /
                            static_cast<double>(1ull << kFixedBits));
}

// the fixed-point accumulators: per box node (the box's indexing) and a flag per domain
struct FixedView {
  unsigned long long* qx;
  unsigned long long* qy;
  unsigned long long* bad;  // per domain: > 0 when a contribution was out of range
};

struct AddFloat {
  float* fx;
  float* fy;
  float Fx, Fy;
  TS_HD void operator()(std::int64_t n, float w) const {
    fx[n] += w * Fx;
    fy[n] += w * Fy;
  }
};
struct AddFixed {
  FixedView q;
  float Fx, Fy;
  TS_HD void operator()(std::int64_t n, float w) const {
    ts::atomic_add(&q.qx[n], to_fixed(w * Fx));
    ts::atomic_add(&q.qy[n], to_fixed(w * Fy));
  }
};

// the force (Fx, Fy)·ds that marker i spreads: ΔF·ds, or with `total` F·ds
TS_HD TS_FORCEINLINE void spread_force(const MarkerView& mk, std::int64_t i, bool total, float& fx, float& fy) {
  const float s = mk.ds[i];
  fx = (total ? mk.Fx[i] : mk.dFx[i]) * s;
  fy = (total ? mk.Fy[i] : mk.dFy[i]) * s;
}

// fixed point: one marker (index = b*M + j)
struct SpreadMarkerFixed {
  MarkerView mk;
  BoxView bx;
  FixedView q;
  DeltaKind kind;
  bool total;
  TS_HD void operator()(std::int64_t i) const {
    const int b = static_cast<int>(i / mk.capacity);
    const int j = static_cast<int>(i % mk.capacity);
    if (j >= mk.count[b]) return;
    float fx, fy;
    spread_force(mk, i, total, fx, fy);
    // |w| ≤ 1, so the marker's force bounds each of its contributions
    if (!(fabsf(fx) <= kFixedLimit) || !(fabsf(fy) <= kFixedLimit)) {  // also catches NaN
      ts::atomic_add(&q.bad[b], 1ull);
      return;
    }
    for_support(bx, b, kind, mk.x[i], mk.y[i], AddFixed{q, fx, fy});
  }
};

// fixed point: add the sums to f and zero the accumulators (index = b*max_area + n, n < w*h)
struct ResolveFixed {
  BoxView bx;
  FixedView q;
  std::int64_t max_area;
  TS_HD void operator()(std::int64_t i) const {
    const int b = static_cast<int>(i / max_area);
    const std::int64_t n = i % max_area;
    if (n >= static_cast<std::int64_t>(bx.w[b]) * bx.h[b]) return;
    const std::int64_t k = b * bx.capacity + n;
    if (q.bad[b] != 0ull) {
      bx.fx[k] = bx.fy[k] = NAN;
    } else {
      bx.fx[k] += from_fixed(q.qx[k]);
      bx.fy[k] += from_fixed(q.qy[k]);
    }
    q.qx[k] = 0ull;
    q.qy[k] = 0ull;
  }
};

// ordered: one thread per domain walking its markers in order
struct SpreadDomain {
  MarkerView mk;
  BoxView bx;
  DeltaKind kind;
  bool total;
  TS_HD void operator()(std::int64_t b) const {
    const int n = mk.count[b];
    for (int j = 0; j < n; ++j) {
      const std::int64_t i = b * mk.capacity + j;
      float fx, fy;
      spread_force(mk, i, total, fx, fy);
      for_support(bx, static_cast<int>(b), kind, mk.x[i], mk.y[i], AddFloat{bx.fx, bx.fy, fx, fy});
    }
  }
};

// interpolate the box velocity to the markers (no correction): out_u, out_v per marker
struct InterpolateMarkers {
  MarkerView mk;
  BoxView bx;
  DeltaKind kind;
  float* out_u;
  float* out_v;
  TS_HD void operator()(std::int64_t i) const {
    const int b = static_cast<int>(i / mk.capacity);
    const int j = static_cast<int>(i % mk.capacity);
    if (j >= mk.count[b]) return;
    const Interpolated ip = interpolate_at(bx, b, kind, mk.x[i], mk.y[i]);
    out_u[i] = ip.u;
    out_v[i] = ip.v;
  }
};

// zero the force density of every domain's box (index = b*max_area + n, n < w*h) and, where
// `bad` is given, each domain's fixed-point range flag
struct ZeroBox {
  BoxView bx;
  std::int64_t max_area;
  unsigned long long* bad = nullptr;
  TS_HD void operator()(std::int64_t i) const {
    const int b = static_cast<int>(i / max_area);
    const std::int64_t n = i % max_area;
    if (n >= static_cast<std::int64_t>(bx.w[b]) * bx.h[b]) return;
    bx.fx[b * bx.capacity + n] = 0.0f;
    bx.fy[b * bx.capacity + n] = 0.0f;
    if (bad != nullptr && n == 0) bad[b] = 0ull;
  }
};

// force, torque and power of the FLUID ON marker group g of domain b (index = b*G + g): minus
// the sum of F·ds over the group's markers, torque about (cx, cy) of the group (z component,
// counter-clockwise positive), and the power sums of f = −F ds with the markers' wanted (body)
// velocities u: Pxx = Σ f_x u_x, Pyy = Σ f_y u_y, Pxy = Σ (f_x u_y + f_y u_x). The power of the
// fluid on the group is Pxx + Pyy, and along any unit direction e (the swimming axis, or the
// lateral one) the part Σ (f·e)(u·e) = Pxx e_x² + Pyy e_y² + Pxy e_x e_y. These are the marker
// sums themselves, so they hold for markers that do not move rigidly with one link (the joint
// arcs), where F·V + Tz·ω of the group does not.
// out[(b*G + g)*6 + {0, …, 5}] = Fx, Fy, Tz, Pxx, Pyy, Pxy. Summed in double, in marker order,
// on both backends (deterministic).
struct GroupForces {
  MarkerView mk;
  const float* cx;  // per (b, g)
  const float* cy;
  int groups;  // G
  double* out;
  TS_HD void operator()(std::int64_t k) const {
    const int b = static_cast<int>(k / groups);
    const int g = static_cast<int>(k % groups);
    const int n = mk.count[b];
    double fx = 0.0, fy = 0.0, tz = 0.0, pxx = 0.0, pyy = 0.0, pxy = 0.0;
    const double px = cx[k], py = cy[k];
    for (int j = 0; j < n; ++j) {
      const std::int64_t i = static_cast<std::int64_t>(b) * mk.capacity + j;
      if (mk.group[i] != g) continue;
      const double s = mk.ds[i];
      const double Fx = -static_cast<double>(mk.Fx[i]) * s;
      const double Fy = -static_cast<double>(mk.Fy[i]) * s;
      const double u = mk.u[i], v = mk.v[i];
      fx += Fx;
      fy += Fy;
      tz += (mk.x[i] - px) * Fy - (mk.y[i] - py) * Fx;
      pxx += Fx * u;
      pyy += Fy * v;
      pxy += Fx * v + Fy * u;
    }
    double* o = out + k * 6;
    o[0] = fx;
    o[1] = fy;
    o[2] = tz;
    o[3] = pxx;
    o[4] = pyy;
    o[5] = pxy;
  }
};

}  // namespace ibm
