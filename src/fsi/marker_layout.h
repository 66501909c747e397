// Where the immersed-boundary markers sit on the trout: points of the body outline named by
// their arclength s along the midline and their side ∈ [−1, 1] of the local half-width (the body
// module's outline query convention: +1 and −1 the two flanks, 0 the midline), grouped per link.
//
// The layout is made once, on the straight body: both flanks are walked by equal steps of outline
// arclength (so the rounded snout, where w(s) rises steeply, gets as many markers as its length
// needs), the snout tip and the tail tip carry one marker each, and where the body is thinner
// than `collapse_width_lu` the two flanks merge into one row of midline markers (two markers
// closer than the delta-kernel width would force the same nodes twice). The markers ride rigidly
// on their links, so when the body bends the convex flank opens at each joint by the chord
// 2 w sin(θ/2) (θ the joint angle): the spacing exceeds 1 lu where w θ > 0.2 lu, e.g. ≈ 1.6 lu at
// the calibrated trout's caudal joints (28–30°) at 100 lu/L (COUPLING.md, a known limit).
//
// Example:
//   auto layout = fsi::make_marker_layout(half_width_m, link_edges_m, units.dx_m(), 0.8);
//   for (const auto& m : layout.markers) { ... body.outline_point(m.s_m, m.side) ... }
#pragma once

#include <functional>
#include <vector>

namespace fsi {

struct MarkerSpec {
  double s_m;     // arclength along the midline from the snout [m]
  double side;    // −1, 0 or +1: which flank (0: on the midline)
  int group;      // link index holding s (one marker group per link)
  double ds_lu;   // outline length this marker stands for [lu] (IB weight)
};

struct MarkerLayout {
  std::vector<MarkerSpec> markers;
  int groups = 0;               // number of links
  double max_spacing_lu = 0.0;  // largest distance between neighbours on the straight body [lu]
};

// half_width_m(s): the body's half-width at arclength s ∈ [0, L] [m];
// link_edges_m: n_links + 1 increasing arclengths, from 0 (snout) to L (tail tip) [m];
// dx_m: one lattice unit [m]; spacing_lu: target marker spacing on the straight outline [lu].
MarkerLayout make_marker_layout(const std::function<double(double)>& half_width_m,
                                const std::vector<double>& link_edges_m, double dx_m,
                                double spacing_lu = 0.8, double collapse_width_lu = 1.0);

// The link holding arclength s (the last link holds s = L).
int link_of(const std::vector<double>& link_edges_m, double s_m);

}  // namespace fsi
