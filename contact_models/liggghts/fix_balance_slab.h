// fix ID group balance/slab Nfreq thresh [axis x|y|z] [pair_cost c] [mesh_cost c] [bins N]
//
// Load balancing for slab decompositions (processors P 1 1, 1 P 1 or 1 1 P), which is what a
// thin drum is run with; LIGGGHTS-PUBLIC 3.8.0 has no `balance` / `fix balance`. At the setup of
// every run, and then at the first neighbour-list build after every Nfreq steps, the slab
// boundaries are moved so that every rank holds the same work: every particle weighs
// 1 + pair_cost x its neighbour count, every mesh element (walls) mesh_cost, binned along the
// axis over the box (`bins`, default 1000); the boundaries go to the quantiles
// (kernels/slab_balance.h). Nothing changes while max/mean of the slab work is <= thresh. A
// boundary moves at most to the neighbouring old boundary per re-balancing (no particle skips a
// rank), and no slab gets narrower than the neighbour cutoff.
//   Nfreq      >= 0 steps; 0 = only at the setup of each run
//   thresh     >= 1.0, e.g. 1.05
//   pair_cost  >= 0 [0]: work of a neighbour pair relative to a particle
//   mesh_cost  >= 0 [0.35]: work of a mesh element relative to a particle
// The defaults are measured (per-rank instructions, benchmarks/README.md "MPI"): on the rotating
// demo drum (557 beads, 744 moving facets) a facet costs 0.36 particle per step (rotation,
// mesh neighbour lists), and neighbour weights moved the cut the wrong way (work imbalance 1.08
// with particles only, 1.10 with pair_cost 1, 1.01 with mesh_cost 0.35).
// Output: scalar = imbalance after the last re-balancing (from the histogram);
// vector = (imbalance before it, number of re-balancings, position of the first cut [m]).
// Docs: docs/drum-cases.md "MPI".
#ifdef FIX_CLASS

// LIGGGHTS turns the style name into a string: no spaces in it
// clang-format off
FixStyle(balance/slab,FixBalanceSlab)
// clang-format on

#else

#ifndef WETDEM_FIX_BALANCE_SLAB_H
#define WETDEM_FIX_BALANCE_SLAB_H

#include <vector>
#include "fix.h"

namespace LAMMPS_NS {

class FixBalanceSlab : public Fix
{
public:
  FixBalanceSlab(class LAMMPS *, int, char **);
  int setmask();
  void init();
  void setup_pre_exchange();
  void pre_exchange();
  double compute_scalar();
  double compute_vector(int);

private:
  void rebalance(bool report);
  void histogram(std::vector<double> &hist) const;
  double *split() const;

  int nfreq_;
  double thresh_;
  int axis_;  // 0, 1, 2; -1 = the axis with more than one rank (set in init)
  int nbins_;
  double pair_cost_;  // weight of a particle = 1 + pair_cost * its neighbour count
  double mesh_cost_;  // weight of a mesh element (owned by this rank, at its centre)
  bigint next_;
  double imb_before_, imb_after_;
  int count_;
  bool reported_;
};

}  // namespace LAMMPS_NS

#endif
#endif
