// Cuts of a box into P slabs of equal work along one axis (used by fix balance/slab).
//
// LIGGGHTS-PUBLIC 3.8.0 has no `balance` / `fix balance`, but its Comm keeps non-uniform
// sub-domain boundaries (comm->xsplit / ysplit / zsplit, fractions of the box) from LAMMPS.
// A thin rotating drum is decomposed into slabs along one axis; the bed fills only the lower
// part of the drum and its load moves as the bed tilts and segregates, so equal-width slabs are
// unequally loaded (benchmarks/README.md: work imbalance 1.36 on two ranks at the paper's start).
//
// The work along the axis is given as a histogram of nbins equal bins (the weight of every
// particle, e.g. 1 + its neighbour count, added to the bin of its centre). Within a bin the weight
// is taken as uniform, so the cumulative weight W(x) is piecewise linear and the cut k of P is the
// point where W(x) = (k/P) W_total. Plain C++, no LIGGGHTS types.
#ifndef WETDEM_KERNELS_SLAB_BALANCE_H
#define WETDEM_KERNELS_SLAB_BALANCE_H

#include <algorithm>
#include <vector>

namespace wetdem {

// Weight of each of the P slabs whose boundaries are the fractions cuts[0] = 0 < ... < cuts[P] = 1
// of the histogram's extent (bins cut by a boundary are shared in proportion to the overlap).
inline std::vector<double> slab_weights(const std::vector<double> &hist,
                                        const std::vector<double> &cuts)
{
  const int nbins = static_cast<int>(hist.size());
  const int P = static_cast<int>(cuts.size()) - 1;
  std::vector<double> w(std::max(P, 0), 0.0);
  for (int k = 0; k < P; ++k) {
    const double a = cuts[k] * nbins, b = cuts[k + 1] * nbins;  // in bin units
    const int ia = std::max(0, static_cast<int>(a)), ib = std::min(nbins - 1, static_cast<int>(b));
    for (int i = ia; i <= ib; ++i) {
      const double lo = std::max(a, static_cast<double>(i)), hi = std::min(b, i + 1.0);
      if (hi > lo) w[k] += hist[i] * (hi - lo);
    }
  }
  return w;
}

// Imbalance max / mean of the slab weights (1 = perfect; 1 for an empty histogram).
inline double slab_imbalance(const std::vector<double> &hist, const std::vector<double> &cuts)
{
  const std::vector<double> w = slab_weights(hist, cuts);
  double sum = 0.0, mx = 0.0;
  for (double x : w) {
    sum += x;
    mx = std::max(mx, x);
  }
  return sum > 0.0 ? mx * w.size() / sum : 1.0;
}

// Boundaries (fractions 0 = cuts[0] < ... < cuts[P] = 1) of P slabs of equal weight.
//   min_width  smallest slab width, as a fraction of the extent (0 <= min_width <= 1/P);
//              LIGGGHTS loses atoms that cross more than one sub-domain per step, and the
//              ghost layer should not be much wider than a slab
//   old_cuts   if not empty (P+1 values): each new cut k is kept inside (old k-1, old k+1), so
//              that no particle moves further than to the neighbouring slab at the re-partition
//              (comm->exchange() only talks to neighbours). A large shift of the load is then
//              followed over a few re-balancings.
// An empty histogram returns equal slabs.
inline std::vector<double> equal_weight_cuts(const std::vector<double> &hist, int P,
                                             double min_width = 0.0,
                                             const std::vector<double> &old_cuts = {})
{
  const int nbins = static_cast<int>(hist.size());
  std::vector<double> cuts(P + 1);
  for (int k = 0; k <= P; ++k) cuts[k] = static_cast<double>(k) / P;
  double total = 0.0;
  for (double h : hist) total += h;
  if (total > 0.0 && nbins > 0) {
    double acc = 0.0;  // cumulative weight up to the start of bin i
    int i = 0;
    for (int k = 1; k < P; ++k) {
      const double target = total * k / P;
      while (i < nbins - 1 && acc + hist[i] < target) acc += hist[i++];
      const double frac =
          hist[i] > 0.0 ? std::min(1.0, std::max(0.0, (target - acc) / hist[i])) : 0.5;
      cuts[k] = (i + frac) / nbins;
    }
  }
  if (static_cast<int>(old_cuts.size()) == P + 1)
    for (int k = 1; k < P; ++k)
      cuts[k] = std::min(std::max(cuts[k], old_cuts[k - 1]), old_cuts[k + 1]);
  // minimum width: push forward, then back from the end (feasible when P * min_width <= 1)
  const double mw = std::min(std::max(min_width, 0.0), 1.0 / P);
  for (int k = 1; k < P; ++k) cuts[k] = std::max(cuts[k], cuts[k - 1] + mw);
  for (int k = P - 1; k >= 1; --k) cuts[k] = std::min(cuts[k], cuts[k + 1] - mw);
  cuts[0] = 0.0;
  cuts[P] = 1.0;
  return cuts;
}

}  // namespace wetdem

#endif
