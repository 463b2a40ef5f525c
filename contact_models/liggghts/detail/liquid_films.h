// LIGGGHTS bookkeeping of liquid migration for cohesion liquid_bridge liquid_migration on
// (detail/cohesion_model_liquid_bridge_impl.h holds one, the pair style's and each fix
// wall/gran's; the physics is kernels/liquid_migration.h, docs/liquid-bridge.md "Liquid
// migration"). It owns the per-atom fix property/atom of the films:
//   liquidFilm        film volume of every particle [m^3] (restart)
//   liquidInBridges   half of each pair bridge + each wall bridge, recomputed every pass
//   liquidWallLedger  liquid of the particle's wall bridges (restart)
//   liquidWallSeen    liquid of the wall bridges evaluated since the last pair pass (restart)
//   liquidFilmChange  takes and returns of one pair pass (scratch)
//   liquidFilmDemand  Phi of one pair pass (scratch)
// and offers the pair pass's begin (films of new atoms, wall ledger, demand sweep) and end (the
// takes and returns into the films), the take and the give-back of one bridge (out of line, on
// plain values: the static film's contact stays small where the contact loops inline it), the
// count of a live bridge's liquid, and the refusals of setups that would make or lose liquid.
#ifndef WETDEM_LIQUID_FILMS_H
#define WETDEM_LIQUID_FILMS_H

#include <cstdio>
#include <mpi.h>
#include "pointers.h"
#include "global_properties.h"
#include "fix_property_atom.h"
#include "pair_gran.h"
#include "neigh_list.h"
#include "atom.h"
#include "comm.h"
#include "modify.h"
#include "force.h"
#include "error.h"
#include "kernels/liquid_bridge_toroidal.h"
#include "kernels/liquid_migration.h"

namespace wetdem_liquid_bridge_params {

inline ScalarProperty *createLiquidRuptureSplitLB(PropertyRegistry &registry, const char *caller,
                                                  bool)
{
  return MODEL_PARAMS::createScalarProperty(registry, "liquidRuptureSplit", caller);
}

}  // namespace wetdem_liquid_bridge_params

namespace wetdem_liggghts {

class LiquidFilms : protected LAMMPS_NS::Pointers
{
  typedef LAMMPS_NS::FixPropertyAtom FixPropertyAtom;

public:
  LiquidFilms(LAMMPS_NS::LAMMPS *lmp, bool is_wall)
    : Pointers(lmp), is_wall_(is_wall), split_p_(3.0), count_all_j_(false), nlocal_(0), film_(NULL),
      inbr_(NULL), dv_(NULL), demand_(NULL), ledger_(NULL), seen_(NULL)
  {}

  // largest liquid content the model accepts (pendular regime): V_max of a bridge is the static
  // rule's volume at this content
  static double pendular_content() { return 0.2; }

  // the pair style's per-atom films and scratch; a restart file read before (its per-atom data
  // still pending) that holds no films is refused rather than read with unknown films
  void create_films(const char *caller)
  {
    char msg[512];
    const bool existed = find_property_atom("liquidFilm", caller) != NULL;
    char unset[32];
    snprintf(unset, sizeof unset, "%g", unset_film());
    film_ = property_atom("liquidFilm", "yes", "yes", "no", unset, caller);
    if (!existed && modify->nfix_restart_peratom > 0 && !film_->recent_restart) {
      snprintf(msg, sizeof msg,
               "%s: liquid_migration on, but the restart file has no liquidFilm (written with "
               "liquid_migration off): the particle films are unknown; start from a restart "
               "written with liquid_migration on",
               caller);
      error->all(FLERR, msg);
    }
    inbr_ = property_atom("liquidInBridges", "no", "no", "yes", "0.", caller);
    ledger_ = property_atom("liquidWallLedger", "yes", "no", "no", "0.", caller);
    seen_ = property_atom("liquidWallSeen", "yes", "no", "no", "0.", caller);
    dv_ = property_atom("liquidFilmChange", "no", "no", "yes", "0.", caller);
    demand_ = property_atom("liquidFilmDemand", "no", "yes", "yes", "0.", caller);
  }

  // liquidRuptureSplit (3 or 0) and, for a wall, the pair style's films
  void connect_migration(PropertyRegistry &registry, const char *caller)
  {
    char msg[512];
    using namespace wetdem_liquid_bridge_params;
    registry.registerProperty("liquidRuptureSplit", &createLiquidRuptureSplitLB);
    registry.connect("liquidRuptureSplit", split_p_, caller);
    if (!(split_p_ == 3.0 || split_p_ == 0.0)) {
      snprintf(msg, sizeof msg,
               "%s: liquidRuptureSplit (fix property/global, exponent p of the rupture split "
               "r^p) must be 3 (volumes, as easo) or 0 (halves, as MercuryDPM), got %g",
               caller, split_p_);
      error->all(FLERR, msg);
    }
    if (!is_wall_) {
      create_films(caller);
      check_films(caller);
      return;
    }
    film_ = find_property_atom("liquidFilm", caller);
    inbr_ = find_property_atom("liquidInBridges", caller);
    ledger_ = find_property_atom("liquidWallLedger", caller);
    seen_ = find_property_atom("liquidWallSeen", caller);
    if (!film_ || !inbr_ || !ledger_ || !seen_) {
      snprintf(msg, sizeof msg,
               "%s (wall): liquid_migration on needs the films of the pair style: "
               "pair_style gran ... cohesion liquid_bridge liquid_migration on",
               caller);
      error->all(FLERR, msg);
    }
  }

  // a wall without migration next to a pair style with it would make liquid from nothing
  void check_static_wall(const char *caller)
  {
    if (!is_wall_ || !find_property_atom("liquidFilm", caller)) return;
    char msg[512];
    snprintf(msg, sizeof msg,
             "%s (wall): the pair style moves liquid (liquid_migration on): set "
             "liquid_migration on for fix wall/gran too (got off)",
             caller);
    error->all(FLERR, msg);
  }

  // start of a pair pass: films of new atoms (c V_p, c = content), wall bridges reconciled,
  // scratch zeroed (the liquid in bridges starts from the wall ledger), films and Phi to the
  // ghosts. count_all_j: the pass's values of j are counted for every j (newton on), else only
  // for local j. live(history of a pair): the pair has a live bridge (it forms none this pass)
  template<class Live>
  void migration_begin(double content, bool off, bool count_all_j, const Live &live)
  {
    count_all_j_ = count_all_j;
    nlocal_ = atom->nlocal;
    const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
    init_films(nlocal, content);
    if (off) return;
    reconcile_walls(nlocal);
    double *dv = dv_->vector_atom, *dm = demand_->vector_atom, *b = inbr_->vector_atom;
    const double *led = ledger_->vector_atom;
    for (int k = 0; k < nall; ++k) {
      dv[k] = dm[k] = 0.0;
      b[k] = k < nlocal ? led[k] : 0.0;
    }
    film_->do_forward_comm();
    sweep_demand(live);
    if (count_all_j_) demand_->do_reverse_comm();
    demand_->do_forward_comm();
  }

  // end of a pair pass: the takes and returns of the pass go into the films
  void migration_end()
  {
    if (count_all_j_) {
      dv_->do_reverse_comm();
      inbr_->do_reverse_comm();
    }
    double *film = film_->vector_atom, *dv = dv_->vector_atom;
    for (int k = 0; k < atom->nlocal; ++k) {
      film[k] += dv[k];
      dv[k] = 0.0;
      if (!(film[k] >= 0.0)) {
        char msg[300];
        snprintf(msg, sizeof msg,
                 "cohesion liquid_bridge: internal error: film of atom %ld went negative (%g m^3)",
                 static_cast<long>(atom->tag[k]), film[k]);
        error->one(FLERR, msg);
      }
    }
  }

  // a bridge forms: its volume from the two films (pair: the takes go to liquidFilmChange, in
  // tag order so that both processes of a pair across a boundary decide alike; wall: after the
  // pair pass, straight from the film)
  __attribute__((noinline)) double take_films(int i, int j, double ri, double rj, bool wall)
  {
    namespace lm = wetdem::liquid_migration;
    namespace lb = wetdem::liquid_bridge;
    double *film = film_->vector_atom;
    if (wall) {
      const lm::FilmSide a = {film[i], lm::film_fraction(ri, 0.0), 1.0};
      const lm::FilmSide none = {0.0, 0.0, 0.0};
      const lm::Formation f =
          lm::form(a, none, lb::shi_mccarthy_wall_volume(ri, pendular_content()));
      film[i] -= f.volume;
      ledger_->vector_atom[i] += f.volume;
      inbr_->vector_atom[i] += f.volume;
      return f.volume;
    }
    const double *dm = demand_->vector_atom;
    const lm::FilmSide si = {film[i], lm::film_fraction(ri, 1.0 / rj), dm[i]};
    const lm::FilmSide sj = {film[j], lm::film_fraction(rj, 1.0 / ri), dm[j]};
    const double vmax = lb::shi_mccarthy_pair_volume(ri, rj, pendular_content());
    const bool i_first = atom->tag[i] < atom->tag[j];
    const lm::Formation f = i_first ? lm::form(si, sj, vmax) : lm::form(sj, si, vmax);
    double *dv = dv_->vector_atom;
    dv[i] -= i_first ? f.take_a : f.take_b;
    if (count_all_j_ || j < nlocal_) dv[j] -= i_first ? f.take_b : f.take_a;
    return f.volume;
  }

  // a bridge ruptures (or a pair bridge is stale): its liquid back to the films (split r^p; a
  // wall: all)
  __attribute__((noinline)) void give_back(int i, int j, double ri, double rj, bool wall, double V)
  {
    if (wall) {  // at most what the particle lent (a copied history's bridge is not paid twice)
      const double back = wetdem::liquid_migration::wall_return(V, ledger_->vector_atom[i]);
      film_->vector_atom[i] += back;
      ledger_->vector_atom[i] -= back;
      inbr_->vector_atom[i] -= back;
      return;
    }
    const bool i_first = atom->tag[i] < atom->tag[j];
    const wetdem::liquid_migration::Rupture r =
        i_first ? wetdem::liquid_migration::rupture(V, ri, rj, split_p_)
                : wetdem::liquid_migration::rupture(V, rj, ri, split_p_);
    double *dv = dv_->vector_atom;
    dv[i] += i_first ? r.give_a : r.give_b;
    if (count_all_j_ || j < nlocal_) dv[j] += i_first ? r.give_b : r.give_a;
  }

  // true with migration (the films are connected): live bridges are counted
  bool counting() const { return inbr_ != NULL; }

  // a live bridge of volume V in this pass: half of a pair's to each particle's
  // liquidInBridges, a wall's to liquidWallSeen; inlined into apply(), on plain values
  __attribute__((always_inline)) inline void count_in_bridges(int i, int j, bool wall, double V)
  {
    double *b = inbr_->vector_atom;
    if (wall) {
      seen_->vector_atom[i] += V;  // (its liquid is in the ledger)
    } else {
      b[i] += 0.5 * V;
      if (count_all_j_ || j < nlocal_) b[j] += 0.5 * V;
    }
  }

private:
  // liquidFilm of an atom the pair style has not seen yet (set to c V_p at the next pass)
  static double unset_film() { return -1e300; }

  FixPropertyAtom *find_property_atom(const char *name, const char *caller) const
  {
    return static_cast<FixPropertyAtom *>(
        modify->find_fix_property(name, "property/atom", "scalar", 0, 0, caller, false));
  }

  // the fix property/atom `name` (ID = name), created if absent
  FixPropertyAtom *property_atom(const char *name, const char *restart, const char *ghost,
                                 const char *reverse, const char *value, const char *caller)
  {
    if (FixPropertyAtom *f = find_property_atom(name, caller)) return f;
    const char *args[9] = {name,    "all", "property/atom", name, "scalar",
                           restart, ghost, reverse,         value};
    modify->add_fix(9, const_cast<char **>(args));
    FixPropertyAtom *f = find_property_atom(name, caller);
    // the values are set here and by the model: not again by Modify::setup of the first run
    // (which would reset them after the setup pass)
    f->just_created = 0;
    return f;
  }

  // at every run's init: a negative film (set by the user) is refused, naming the first atom
  void check_films(const char *caller)
  {
    const double *film = film_->vector_atom;
    struct {
      double tag;
      int rank;
    } mine = {1e300, comm->me}, first;
    double bad[2] = {0.0, 0.0};  // value, type
    for (int k = 0; k < atom->nlocal; ++k) {
      const bool unset = film[k] <= 0.5 * unset_film();
      if (unset || (film[k] >= 0.0 && film[k] < 1e300) || atom->tag[k] >= mine.tag) continue;
      mine.tag = static_cast<double>(atom->tag[k]);
      bad[0] = film[k];
      bad[1] = atom->type[k];
    }
    MPI_Allreduce(&mine, &first, 1, MPI_DOUBLE_INT, MPI_MINLOC, world);
    if (first.tag >= 1e300) return;
    MPI_Bcast(bad, 2, MPI_DOUBLE, first.rank, world);
    char msg[512];
    snprintf(msg, sizeof msg,
             "%s: liquidFilm (fix property/atom, film volume in m^3) must be >= 0, got %g for "
             "atom %.0f of type %.0f",
             caller, bad[0], first.tag, bad[1]);
    error->all(FLERR, msg);
  }

  // films of atoms not seen before: c V_p (a negative film here is a bug: refused at init)
  void init_films(int nlocal, double content)
  {
    double *film = film_->vector_atom;
    for (int k = 0; k < nlocal; ++k) {
      if (film[k] <= 0.5 * unset_film()) {
        const double r = atom->radius[k];
        film[k] = content * (4.0 / 3.0) * wetdem::liquid_bridge::kPi * r * r * r;
      } else if (!(film[k] >= 0.0 && film[k] < 1e300)) {
        char msg[512];
        snprintf(msg, sizeof msg,
                 "cohesion liquid_bridge: liquidFilm (fix property/atom, film volume in m^3) "
                 "must be >= 0, got %g for atom %ld of type %d",
                 film[k], static_cast<long>(atom->tag[k]), atom->type[k]);
        error->one(FLERR, msg);
      }
    }
  }

  // Phi of every atom: the sum of phi over the pairs that form a bridge in this pass (touching,
  // no live bridge), as contact() will find them
  template<class Live>
  void sweep_demand(const Live &live)
  {
    LAMMPS_NS::PairGran *pg = static_cast<LAMMPS_NS::PairGran *>(force->pair);
    if (!pg->listgranhistory || !pg->listgranhistory->firstdouble) return;
    double **first_hist = pg->listgranhistory->firstdouble;
    const int dnum = pg->dnum();
    LAMMPS_NS::NeighList *list = pg->list;
    const double *const x0 = atom->x[0];  // contiguous 3-vectors (LAMMPS' Memory::create)
    const double *radius = atom->radius;
    double *dm = demand_->vector_atom;
    const int inum = list->inum;
    for (int ii = 0; ii < inum; ++ii) {
      const int i = list->ilist[ii];
      const int *const jlist = list->firstneigh[i];
      const int jnum = list->numneigh[i];
      const double xi = x0[3 * i], yi = x0[3 * i + 1], zi = x0[3 * i + 2], radi = radius[i];
      for (int jj = 0; jj < jnum; ++jj) {
        // the pair loop's touching test, the same operations (lsd_contact_loop.h traverse)
        const int j = jlist[jj] & NEIGHMASK;
        const double *const xj = x0 + 3 * j;
        const double dx = xi - xj[0], dy = yi - xj[1], dz = zi - xj[2];
        const double rsq = dx * dx + dy * dy + dz * dz;
        const double radsum = radi + radius[j];
        if (!(rsq < radsum * radsum)) continue;
        if (live(&first_hist[i][dnum * jj])) continue;
        dm[i] += wetdem::liquid_migration::film_fraction(radi, 1.0 / radius[j]);
        if (count_all_j_ || j < nlocal_)
          dm[j] += wetdem::liquid_migration::film_fraction(radius[j], 1.0 / radi);
      }
    }
  }

  // Wall bridges whose contact history LIGGGHTS dropped without a rupture (a mesh triangle left
  // behind) or copied to a neighbour triangle: the ledger settled against the wall bridges seen in
  // the last step (kernels/liquid_migration.h settle_wall_ledger; film + ledger unchanged).
  void reconcile_walls(int nlocal)
  {
    double *film = film_->vector_atom, *led = ledger_->vector_atom, *seen = seen_->vector_atom;
    for (int k = 0; k < nlocal; ++k) {
      const wetdem::liquid_migration::WallLedger w =
          wetdem::liquid_migration::settle_wall_ledger(film[k], led[k], seen[k]);
      film[k] = w.film;
      led[k] = w.ledger;
      seen[k] = 0.0;
    }
  }

  bool is_wall_;
  double split_p_;    // liquidRuptureSplit: exponent p of the rupture split
  bool count_all_j_;  // values of the current pair pass (migration_begin)
  int nlocal_;
  FixPropertyAtom *film_, *inbr_, *dv_, *demand_;  // liquidFilm, liquidInBridges, scratch
  FixPropertyAtom *ledger_, *seen_;                // liquidWallLedger, liquidWallSeen
};

}  // namespace wetdem_liggghts

#endif
