// The immersed-boundary forcing of a batch of B domains on its force boxes (host side).
//
// Markers: per domain up to M Lagrangian markers with per-step positions and wanted velocities
// (lattice units, set from the host: a moving body drives them), an arc-length weight ds and a
// group id (each body link is a group). Force box: per domain the rectangle of nodes that covers
// the markers' kernel support; it is placed on the host from the marker positions at every
// set_markers().
//
// No-slip: multi-direct forcing (Wang, Fan & Luo, "Multi-direct forcing method", J. Comput.
// Phys. 227 (2008); Kang & Hassan, Int. J. Numer. Meth. Fluids 66 (2011)): starting from the
// velocity u* the fluid would have without the IB, `iterations` times interpolate
// u = u* + f/(2ρ) to the markers, add ΔF = 2ρ(U_wanted − U) to the marker force and spread ΔF·ds
// back to the box. With `warm_start` the iteration starts from the previous step's marker forces
// (spread once at the start) instead of zero: the fixed point F* (interpolated velocity equal to
// the wanted one) is the same, but at a steady or slowly changing boundary the residual slip
// after a few iterations is much smaller.
//
// Sign convention: F is the force density the boundary exerts ON THE FLUID. The force of the
// fluid on group g is −Σ_{m∈g} F_m ds_m (group_forces()). For a moving body this is the force on
// the body together with the fluid inside it; the internal-fluid correction
// (+ d/dt ∫_inside ρ u dA, Uhlmann 2005; Suzuki & Inamuro 2011) is the coupling's (fsi).
//
// Example:
//   ibm::Forcing<ts::CpuExec> ib(/*domains*/ 1, /*nx*/ 64, /*ny*/ 64, /*markers*/ 100, ibm::IbOptions{});
//   ib.set_layout(0, n, ds.data(), group.data(), 1);
//   ib.set_markers(0, x.data(), y.data(), u.data(), v.data());
//   // ... fill ρ and u* in the box (ib.box()), then
//   ib.solve();                       // leaves the IB force density in the box
//   auto f = ib.group_forces();       // B × G × 3: Fx, Fy, Tz of the fluid on each group
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "kernels/exec.h"
#include "kernels/ibm_delta.h"
#include "kernels/ibm_forcing.h"

namespace ibm {

// how markers add to shared box nodes (kernels/ibm_forcing.h, "Spreading"); both are
// deterministic. automatic: ordered on the CPU, fixed_point on the GPU.
enum class Spreading { automatic, ordered, fixed_point };

struct IbOptions {
  DeltaKind kernel = DeltaKind::peskin4;
  int iterations = 4;      // multi-direct forcing iterations per step
  bool warm_start = true;  // start each step from the previous marker forces
  Spreading spreading = Spreading::automatic;
};

// the rectangle of nodes of one domain's force box
struct BoxRect {
  int ox = 0, oy = 0, w = 0, h = 0;
};

// the box that covers the kernel support of markers at (x[i], y[i]), clipped to [0,nx)×[0,ny)
BoxRect box_for_markers(DeltaKind kind, int nx, int ny, const float* x, const float* y, int n);

template <class Exec>
class Forcing {
 public:
  // box_capacity: nodes per domain's box (0: nx·ny, any box fits); set_markers throws if a
  // box does not fit.
  Forcing(int domains, int nx, int ny, int marker_capacity, IbOptions opt, std::int64_t box_capacity = 0);

  int domains() const { return B_; }
  int marker_capacity() const { return M_; }
  std::int64_t box_capacity() const { return box_cap_; }
  const IbOptions& options() const { return opt_; }
  int groups() const { return G_; }

  // n markers of domain b with arc-length weights ds (lu) and group ids in [0, groups); the
  // group count is the batch's (the largest given). Resets that domain's warm-start forces.
  void set_layout(int b, int n, const float* ds, const int* group, int groups);
  // new arc-length weights (lu, ≥ 0; 0: the marker spreads nothing) of the n markers of domain b,
  // keeping its warm-start forces (a body whose outline length changes as it bends)
  void set_weights(int b, const float* ds);
  // zero the warm-start forces of markers [first, first + count) of domain b (markers that moved
  // to another place, e.g. a joint arc whose convex side changed)
  void reset_forces(int b, int first, int count);
  // positions (lu) and wanted velocities (lu/ts) of the n markers of domain b; places its box
  void set_markers(int b, const float* x, const float* y, const float* u, const float* v);
  // the point about which the torque of group g of domain b is taken (lu); default (0, 0)
  void set_torque_point(int b, int g, float cx, float cy);

  // use these device arrays (B × box_capacity each, e.g. the lattice's force box) for the box
  // force density instead of the Forcing's own
  void attach_force(float* fx, float* fy) {
    fx_ext_ = fx;
    fy_ext_ = fy;
  }

  const BoxRect& rect(int b) const { return rects_[b]; }
  // the largest box area of the batch (nodes): per-box-node kernels run over B × max_area
  std::int64_t max_area() const;
  int marker_count(int b) const { return counts_[b]; }

  // device views for the kernels (and for the fluid, which fills ρ, u* and reads f)
  BoxView box();
  MarkerView markers();

  // the multi-direct forcing iterations: needs ρ and u* in the box; leaves f in the box and
  // the marker forces F
  void solve();
  // interpolate u = u* + f/(2ρ) to the markers (host arrays of B*M, index b*M + j)
  void interpolate(std::vector<float>& u, std::vector<float>& v);
  // force and torque of the fluid ON each group, lattice units: B × G × 3 (Fx, Fy, Tz)
  std::vector<double> group_forces();
  // the same, and the power sums of the fluid ON each group, B × G × 3: Pxx = Σ f_x u_x,
  // Pyy = Σ f_y u_y, Pxy = Σ (f_x u_y + f_y u_x) with f = −F ds and u the markers' wanted
  // velocities [lu force × lu/ts] (kernels/ibm_forcing.h, GroupForces); one kernel and one
  // download for both
  void group_loads(std::vector<double>& forces, std::vector<double>& power);
  // marker forces F (on the fluid), host arrays of B*M
  void marker_forces(std::vector<float>& Fx, std::vector<float>& Fy);
  // keep the marker forces that the next solve() warm-starts from, and put them back: solving
  // again for other marker velocities within one fluid step (the strongly coupled scheme) then
  // starts from the same forces, so that the result is a function of the markers alone
  void keep_start();
  void restore_start();

 private:
  void upload_rects();
  // spread ΔF·ds (F·ds with `total`); area = max_area() of this solve
  void spread(bool total, std::int64_t area);

  int B_, nx_, ny_, M_;
  IbOptions opt_;
  std::int64_t box_cap_;
  int G_ = 1;
  std::vector<int> counts_;
  std::vector<BoxRect> rects_;
  std::vector<float> cx_, cy_;  // torque points per (b, g), host
  std::vector<float> hx_, hy_, hu_, hv_;  // host mirrors of positions and velocities
  std::vector<double> sums_;              // host copy of gsum_
  bool rects_dirty_ = true;
  float* fx_ext_ = nullptr;
  float* fy_ext_ = nullptr;
  // device
  ts::Buffer<float, Exec> x_, y_, u_, v_, ds_, Fx_, Fy_, dFx_, dFy_, rho_m_, Fx0_, Fy0_;
  ts::Buffer<int, Exec> group_, count_;
  ts::Buffer<int, Exec> ox_, oy_, w_, h_;
  ts::Buffer<float, Exec> rho_, ux_, uy_, fx_, fy_;
  bool fixed_ = false;  // fixed-point spreading (resolved from opt_.spreading)
  ts::Buffer<unsigned long long, Exec> qx_, qy_, bad_;  // its accumulators (empty when ordered)
  ts::Buffer<float, Exec> dcx_, dcy_;
  ts::Buffer<double, Exec> gsum_;
  ts::Buffer<float, Exec> iu_, iv_;
};

}  // namespace ibm
