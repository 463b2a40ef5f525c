// fix balance/slab: see fix_balance_slab.h; the cut positions come from kernels/slab_balance.h.
#include "fix_balance_slab.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mpi.h>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_mesh_surface.h"
#include "force.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "tri_mesh.h"
#include "update.h"

#include "kernels/slab_balance.h"

using namespace LAMMPS_NS;
using namespace FixConst;

FixBalanceSlab::FixBalanceSlab(LAMMPS *lmp, int narg, char **arg)
  : Fix(lmp, narg, arg), nfreq_(0), thresh_(1.0), axis_(-1), nbins_(1000), pair_cost_(0.0),
    mesh_cost_(0.35), next_(0), imb_before_(1.0), imb_after_(1.0), count_(0), reported_(false)
{
  if (narg < 5)
    error->all(FLERR,
               "fix balance/slab: expected 'fix ID group balance/slab Nfreq thresh "
               "[axis x|y|z] [pair_cost c] [mesh_cost c] [bins N]'");
  char *end = NULL;
  nfreq_ = static_cast<int>(strtol(arg[3], &end, 10));
  if (*end != '\0' || nfreq_ < 0)
    error->all(FLERR,
               "fix balance/slab: Nfreq must be an integer >= 0 (steps; 0 = only at the "
               "setup of each run)");
  thresh_ = strtod(arg[4], &end);
  if (*end != '\0' || !(thresh_ >= 1.0))
    error->all(FLERR,
               "fix balance/slab: thresh must be a number >= 1.0 (max/mean of the slab "
               "weights above which the slabs are moved), e.g. 1.05");
  for (int iarg = 5; iarg < narg; iarg += 2) {
    if (iarg + 1 >= narg)
      error->all(FLERR,
                 "fix balance/slab: keyword without a value (axis, pair_cost, mesh_cost, bins)");
    const char *key = arg[iarg], *val = arg[iarg + 1];
    if (strcmp(key, "axis") == 0) {
      if (strcmp(val, "x") == 0) axis_ = 0;
      else if (strcmp(val, "y") == 0) axis_ = 1;
      else if (strcmp(val, "z") == 0) axis_ = 2;
      else error->all(FLERR, "fix balance/slab: axis must be x, y or z");
    } else if (strcmp(key, "pair_cost") == 0) {
      pair_cost_ = strtod(val, &end);
      if (*end != '\0' || !(pair_cost_ >= 0.0))
        error->all(FLERR,
                   "fix balance/slab: pair_cost must be a number >= 0 (cost of a neighbour "
                   "pair relative to a particle)");
    } else if (strcmp(key, "mesh_cost") == 0) {
      mesh_cost_ = strtod(val, &end);
      if (*end != '\0' || !(mesh_cost_ >= 0.0))
        error->all(FLERR,
                   "fix balance/slab: mesh_cost must be a number >= 0 (cost of a mesh "
                   "element relative to a particle)");
    } else if (strcmp(key, "bins") == 0) {
      nbins_ = static_cast<int>(strtol(val, &end, 10));
      if (*end != '\0' || nbins_ < 10 || nbins_ > 1000000)
        error->all(FLERR, "fix balance/slab: bins must be an integer in [10, 1000000]");
    } else {
      char msg[200];
      snprintf(msg, sizeof msg,
               "fix balance/slab: unknown keyword '%s' (allowed: axis, pair_cost, mesh_cost, bins)",
               key);
      error->all(FLERR, msg);
    }
  }
  // sub-domains change: Verlet then re-runs comm->setup() and the bins at every re-neighbouring
  // (and meshes re-distribute their elements); on one rank nothing changes and nothing is paid
  box_change_domain = comm->nprocs > 1 ? 1 : 0;
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extscalar = 0;
  extvector = 0;
}

int FixBalanceSlab::setmask() { return PRE_EXCHANGE; }

void FixBalanceSlab::init()
{
  if (domain->triclinic) error->all(FLERR, "fix balance/slab: triclinic boxes are not supported");
  const int *g = comm->procgrid;
  int cut_dims = 0, dim = -1;
  for (int d = 0; d < 3; ++d)
    if (g[d] > 1) {
      ++cut_dims;
      dim = d;
    }
  if (cut_dims > 1) {
    char msg[250];
    snprintf(msg, sizeof msg,
             "fix balance/slab: the processor grid must be slabs (one dimension "
             "> 1, e.g. processors * 1 1), got %d %d %d",
             g[0], g[1], g[2]);
    error->all(FLERR, msg);
  }
  if (axis_ >= 0 && dim >= 0 && axis_ != dim) {
    char msg[250];
    snprintf(msg, sizeof msg,
             "fix balance/slab: axis %c given, but the processor grid %d %d %d "
             "cuts along %c",
             "xyz"[axis_], g[0], g[1], g[2], "xyz"[dim]);
    error->all(FLERR, msg);
  }
  if (axis_ < 0) axis_ = dim >= 0 ? dim : 0;
}

double *FixBalanceSlab::split() const
{
  return axis_ == 0 ? comm->xsplit : axis_ == 1 ? comm->ysplit : comm->zsplit;
}

void FixBalanceSlab::setup_pre_exchange()
{
  next_ = update->ntimestep + nfreq_;
  if (comm->nprocs > 1) rebalance(true);
}

void FixBalanceSlab::pre_exchange()
{
  if (comm->nprocs == 1 || nfreq_ == 0 || update->ntimestep < next_) return;
  next_ = update->ntimestep + nfreq_;
  rebalance(false);
}

// Work along the axis, summed over ranks: every local particle weighs 1 + pair_cost x its
// neighbour count, every local mesh element mesh_cost, binned over the global box. Neighbour
// counts come from the pair style's list of the last build, when it still matches the
// local particles (it does at every re-neighbouring: particles are exchanged after this fix);
// particles not in it (just inserted, or no list yet) weigh 1 + the mean count.
void FixBalanceSlab::histogram(std::vector<double> &hist) const
{
  const int nlocal = atom->nlocal;
  double **x = atom->x;
  std::vector<double> w(nlocal, 1.0);
  const NeighList *list = (pair_cost_ > 0.0 && force->pair) ? force->pair->list : NULL;
  if (list && list->ilist && list->numneigh && list->inum <= nlocal) {
    std::vector<char> seen(nlocal, 0);
    double sum = 0.0;
    int n = 0;
    for (int ii = 0; ii < list->inum; ++ii) {
      const int i = list->ilist[ii];
      if (i < 0 || i >= nlocal) continue;
      w[i] = 1.0 + pair_cost_ * list->numneigh[i];
      seen[i] = 1;
      sum += list->numneigh[i];
      ++n;
    }
    const double mean = n ? sum / n : 0.0;
    for (int i = 0; i < nlocal; ++i)
      if (!seen[i]) w[i] = 1.0 + pair_cost_ * mean;
  }
  const double lo = domain->boxlo[axis_], prd = domain->boxhi[axis_] - domain->boxlo[axis_];
  std::vector<double> mine(nbins_, 0.0);
  for (int i = 0; i < nlocal; ++i) {
    int b = static_cast<int>((x[i][axis_] - lo) / prd * nbins_);
    b = b < 0 ? 0 : (b >= nbins_ ? nbins_ - 1 : b);
    mine[b] += w[i];
  }
  // mesh elements (walls): every rank moves, communicates and bins its own elements
  if (mesh_cost_ > 0.0)
    for (int f = 0; f < modify->nfix; ++f) {
      if (strncmp(modify->fix[f]->style, "mesh/surface", 12) != 0) continue;
      TriMesh *mesh = static_cast<FixMeshSurface *>(modify->fix[f])->triMesh();
      double c[3];
      for (int e = 0; e < mesh->sizeLocal(); ++e) {
        mesh->center(e, c);
        int b = static_cast<int>((c[axis_] - lo) / prd * nbins_);
        b = b < 0 ? 0 : (b >= nbins_ ? nbins_ - 1 : b);
        mine[b] += mesh_cost_;
      }
    }
  hist.assign(nbins_, 0.0);
  MPI_Allreduce(mine.data(), hist.data(), nbins_, MPI_DOUBLE, MPI_SUM, world);
}

void FixBalanceSlab::rebalance(bool report)
{
  const int P = comm->procgrid[axis_];
  if (P < 2) return;
  std::vector<double> hist;
  histogram(hist);
  double *s = split();
  const std::vector<double> old(s, s + P + 1);
  imb_before_ = wetdem::slab_imbalance(hist, old);
  imb_after_ = imb_before_;
  const double prd = domain->boxhi[axis_] - domain->boxlo[axis_];
  if (imb_before_ > thresh_) {
    const std::vector<double> cuts =
        wetdem::equal_weight_cuts(hist, P, neighbor->cutneighmax / prd, old);
    for (int k = 0; k <= P; ++k) s[k] = cuts[k];
    comm->uniform = 0;
    domain->set_local_box();
    imb_after_ = wetdem::slab_imbalance(hist, cuts);
    ++count_;
  }
  // one line per run setup that moved the slabs, and at the first setup (settling loops run
  // many short runs)
  if (report && comm->me == 0 && (imb_after_ != imb_before_ || !reported_)) {
    char line[300];
    snprintf(line, sizeof line,
             "balance/slab: %d slabs along %c, first cut at %.6g m, work "
             "imbalance (max/mean) %.3f -> %.3f\n",
             P, "xyz"[axis_], domain -> boxlo[axis_] + s[1] * prd, imb_before_, imb_after_);
    if (screen) fputs(line, screen);
    if (logfile) fputs(line, logfile);
    reported_ = true;
  }
}

double FixBalanceSlab::compute_scalar() { return imb_after_; }

double FixBalanceSlab::compute_vector(int i)
{
  if (i == 0) return imb_before_;
  if (i == 1) return count_;
  const int P = comm->procgrid[axis_ < 0 ? 0 : axis_];
  if (P < 2) return domain->boxhi[axis_ < 0 ? 0 : axis_];
  return domain->boxlo[axis_] + split()[1] * (domain->boxhi[axis_] - domain->boxlo[axis_]);
}
