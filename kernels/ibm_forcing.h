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
// Spreading from many markers to shared nodes: on the GPU every marker adds with atomics; on the
// CPU (the reference) one thread per domain walks that domain's markers in order, which makes
// the CPU result deterministic.
#pragma once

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

// add a point force (Fx, Fy)·ds at (X, Y) to the box force density with the kernel's weights
TS_HD inline void spread_at(const BoxView& bx, int b, DeltaKind kind, float X, float Y, float Fx, float Fy,
                            bool atomic) {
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
      const std::int64_t n = base + static_cast<std::int64_t>(ly) * w + lx;
      const float wt = sx.w[jx] * sy.w[jy];
      if (atomic) {
        ts::atomic_add(&bx.fx[n], wt * Fx);
        ts::atomic_add(&bx.fy[n], wt * Fy);
      } else {
        bx.fx[n] += wt * Fx;
        bx.fy[n] += wt * Fy;
      }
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

// spread ΔF·ds (or, with `total`, F·ds) of one marker (index = b*M + j), with atomics (GPU)
struct SpreadMarker {
  MarkerView mk;
  BoxView bx;
  DeltaKind kind;
  bool total;
  TS_HD void operator()(std::int64_t i) const {
    const int b = static_cast<int>(i / mk.capacity);
    const int j = static_cast<int>(i % mk.capacity);
    if (j >= mk.count[b]) return;
    const float s = mk.ds[i];
    const float fx = total ? mk.Fx[i] : mk.dFx[i];
    const float fy = total ? mk.Fy[i] : mk.dFy[i];
    spread_at(bx, b, kind, mk.x[i], mk.y[i], fx * s, fy * s, true);
  }
};

// the same, one thread per domain walking its markers in order (the deterministic CPU path;
// domains own disjoint boxes, so no two threads touch the same node)
struct SpreadDomain {
  MarkerView mk;
  BoxView bx;
  DeltaKind kind;
  bool total;
  TS_HD void operator()(std::int64_t b) const {
    const int n = mk.count[b];
    for (int j = 0; j < n; ++j) {
      const std::int64_t i = b * mk.capacity + j;
      const float s = mk.ds[i];
      const float fx = total ? mk.Fx[i] : mk.dFx[i];
      const float fy = total ? mk.Fy[i] : mk.dFy[i];
      spread_at(bx, static_cast<int>(b), kind, mk.x[i], mk.y[i], fx * s, fy * s, false);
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

// zero the force density of every domain's box (index = b*max_area + n, n < w*h)
struct ZeroBox {
  BoxView bx;
  std::int64_t max_area;
  TS_HD void operator()(std::int64_t i) const {
    const int b = static_cast<int>(i / max_area);
    const std::int64_t n = i % max_area;
    if (n >= static_cast<std::int64_t>(bx.w[b]) * bx.h[b]) return;
    bx.fx[b * bx.capacity + n] = 0.0f;
    bx.fy[b * bx.capacity + n] = 0.0f;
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
