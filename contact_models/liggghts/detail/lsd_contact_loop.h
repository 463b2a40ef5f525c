// The pack's own pair loop for its lsd contact model (model lsd tangential lsd rolling_friction
// lsd, dry or with cohesion liquid_bridge): a specialisation of wetpack::FastPairLoop
// (wetpack_fast_loop.h) that LIGGGHTS' generic loop (PairStyles::Granular::compute_force,
// pair_gran_base.h) calls first.
//
// What it does, per pass over the half neighbour list (the structure of LAMMPS'
// PairGranHookeHistory::compute):
//   1. d = x_i - x_j, r^2 and r_i + r_j from the atom arrays; nothing else is touched before the
//      squared-distance test, and a pair beyond the contact range costs those few operations;
//   2. dry, with one set of coefficients for every type pair and every element on (pass_batched,
//      the pack's dry cases): touching pairs are gathered into a batch of kLanes and evaluated
//      side by side by the vectorised kernels/lsd_contact_lanes.h (kinematics, normal,
//      tangential, rolling and twisting elements: kernels/lsd_contact.h, which the adapters call
//      too); pairs inside the contact distance factor that do not touch wait in the batch; a full
//      batch is written back pair by pair in the order of the list: the history, the forces and
//      torques;
//   3. otherwise (pass; every wet pass): a touching pair fills a lean record (LeanContact,
//      below) with exactly the members the elements read and calls the adapters' element
//      functions in LIGGGHTS' order (NormalModel<LSD>::contact,
//      CohesionModel<COHESION_LIQUID_BRIDGE>::contact, TangentialModel<TANGENTIAL_LSD>::contact),
//      the history read and written in place; a pair inside the interaction range but not
//      touching calls the elements' close functions.
// The physics, the order of the floating-point operations and the order of the sums into each
// particle's force are LIGGGHTS' loop's; the trajectories of the loops are bit-identical
// (tests/scenes/loop/test_contact_loop.py).
//
// LIGGGHTS' generic loop runs instead, for the whole pass, whenever the pass needs something the
// pack's loop does not do (fast_loop_applies below): setting fast_loop off, energy or virial
// tallies (thermo pressure, compute pressure), compute pair/gran/local (pair dumps), contact
// force storage (fix contactproperty/atom users), multicontact, fix relax/contacts, fix rigid,
// a frozen group, fix insert/stream/predefined, non-spherical particles, or a pass that does
// not update the history.
#ifndef WETDEM_LSD_CONTACT_LOOP_H
#define WETDEM_LSD_CONTACT_LOOP_H

#include <cmath>
#include <cstdio>
#include <type_traits>
#include "atom.h"
#include "fix_wall_gran.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair_gran.h"
#include "primitive_wall.h"
#include "vector_liggghts.h"
#include "wetpack_fast_loop.h"
#include "kernels/contact_kinematics.h"
#include "kernels/lsd_contact_lanes.h"
#include "kernels/inline.h"

// the vector width the build chose (CMakeLists.txt, WETPACK_SIMD)
#ifndef WETPACK_SIMD_NAME
#define WETPACK_SIMD_NAME "unknown width"
#endif

namespace wetdem_liggghts {

// The members of LIGGGHTS' SurfacesIntersectData that the pack's elements read or write, and
// nothing else: a local record the compiler keeps in registers. What is fixed for the pack's
// loop (a particle pair, forces and history written) is a compile-time constant, so the
// elements' branches on it fold away.
struct LeanContact {
  static constexpr bool is_wall = false;
  static constexpr int computeflag = 1;
  static constexpr int shearupdate = 1;
  double radi, radj, radsum, rsq, delta[3], area_ratio;
  int *contact_flags;
  double *contact_history;
  int i, j, itype, jtype;
  bool has_force_update;
  double *v_i, *v_j, *omega_i, *omega_j;
  double r, rinv, en[3];
  double kt, kn, gammat, gamman, Fn;
  double vn, deltan, cri, crj, vtr1, vtr2, vtr3;
  double mi, mj, meff;
};

// The same for a particle on a primitive wall (the pack's loop over the wall's neighbours): what
// is fixed there (a wall, forces and history written, no contact flags, the whole area) is a
// compile-time constant, so the elements' wall branches are chosen at compile time.
struct LeanWallContact {
  static constexpr bool is_wall = true;
  static constexpr int computeflag = 1;
  static constexpr int shearupdate = 1;
  static constexpr int *contact_flags = nullptr;
  static constexpr double area_ratio = 1.0;
  double radi, radj, radsum, rsq, delta[3];
  double *contact_history;
  int i, j, itype, jtype;
  bool has_force_update;
  double *v_i, *v_j, *omega_i, *omega_j;
  double r, rinv, en[3];
  double kt, kn, gammat, gamman, Fn;
  double vn, deltan, cri, crj, vtr1, vtr2, vtr3;
  double mi, mj, meff;
};

// Whether the pack's loop can do this pass (header comment). If not, reason says why, and
// periodic whether it is a pass that recurs by design (tallies, pair dumps) rather than a
// setting of the whole run.
inline bool fast_loop_applies(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::PairGran *pg, bool fast_loop,
                              int eflag, int vflag, int addflag, const char *&reason,
                              bool &periodic)
{
  LAMMPS_NS::Atom *atom = lmp->atom;
  reason = NULL;
  periodic = false;
  if (!fast_loop) reason = "fast_loop off";
  else if (eflag || vflag) reason = "energy or virial tallies";
  else if (pg->cpl() && addflag) reason = "compute pair/gran/local";
  else if (!pg->computeflag() || !pg->shearupdate()) reason = "a pass without history update";
  if (reason) {
    periodic = fast_loop;
    return false;
  }
  if (pg->storeContactForces() || pg->storeContactForcesStress() || pg->storeSumDelta() ||
      pg->store_sum_normal_force())
    reason = "stored contact forces";
  else if (pg->fr_pair() || pg->has_relax() || pg->freeze_group_bit())
    reason = "fix rigid, fix relax/contacts or fix freeze";
  else if (lmp->modify->n_fixes_style("insert/stream/predefined") > 0)
    reason = "fix insert/stream/predefined";
  else if (!atom->sphere_flag || atom->shapetype_flag || !atom->rmass || !atom->omega)
    reason = "non-spherical particles";
  else if (!pg->listgranhistory) reason = "no contact history";
  return reason == NULL;
}

// The log says once which loop a pair style runs; and once if the generic loop ran a pass for a
// reason other than the setting.
inline void report_contact_loop(LAMMPS_NS::LAMMPS *lmp, bool fast, const char *reason,
                                bool &said_fast, bool &said_generic, const char *how = "")
{
  bool &said = fast ? said_fast : said_generic;
  if (said || lmp->comm->me != 0) return;
  said = true;
  char msg[300];
  if (fast)
    snprintf(msg, sizeof msg,
             "model lsd contact loop: the pack's own, %s (fast_loop on; LIGGGHTS' "
             "generic loop runs the passes that need tallies, pair dumps or stored forces)\n",
             how);
  else
    snprintf(msg, sizeof msg, "model lsd contact loop: LIGGGHTS' generic loop for passes with %s\n",
             reason);
  if (lmp->screen) fputs(msg, lmp->screen);
  if (lmp->logfile) fputs(msg, lmp->logfile);
}

template<class Force>
WETDEM_HOT_INLINE void add_force_torque(double *f, double *torque, const Force &d)
{
  for (int c = 0; c < 3; ++c) {
    f[c] += d.delta_F[c];
    torque[c] += d.delta_torque[c];
  }
}

// The cohesion element of a pass: none (dry), or cohesion liquid_bridge's (kWet).
template<bool kWet>
struct CohesionStep {
  template<class Model, class Data, class Force>
  WETDEM_HOT_INLINE static void contact(Model &, Data &, Force &, Force &)
  {}
  template<class Model, class Data, class Force>
  WETDEM_HOT_INLINE static void close(Model &, Data &, Force &, Force &)
  {}
};

template<>
struct CohesionStep<true> {
  template<class Model, class Data, class Force>
  WETDEM_HOT_INLINE static void contact(Model &m, Data &c, Force &fi, Force &fj)
  {
    m.contact(c, fi, fj);
  }
  template<class Model, class Data, class Force>
  WETDEM_HOT_INLINE static void close(Model &m, Data &c, Force &fi, Force &fj)
  {
    m.close(c, fi, fj);
  }
};

// A touching contact after its kinematics k (pair or wall): the elements in LIGGGHTS' order
// (normal, cohesion, tangential; rolling and twisting inside the tangential element,
// detail/lsd_coupling.h), adding to fi and fj.
template<bool kWet, class Model, class Data>
WETDEM_HOT_INLINE void touching_elements(Model &cm, Data &c,
                                         const wetdem::kinematics::PairVelocity &k,
                                         LIGGGHTS::ContactModels::ForceData &fi,
                                         LIGGGHTS::ContactModels::ForceData &fj)
{
  c.vn = k.vn;
  c.deltan = k.deltan;
  c.cri = k.cri;
  c.crj = k.crj;
  c.vtr1 = k.vt[0];
  c.vtr2 = k.vt[1];
  c.vtr3 = k.vt[2];
  cm.normal_model().contact(c, fi, fj);
  CohesionStep<kWet>::contact(cm.cohesion_model(), c, fi, fj);
  cm.tangential_model().contact(c, fi, fj);
}

// Not touching, inside the interaction range (pair or wall): the elements' close functions in
// the order of LIGGGHTS' surfacesClose.
template<bool kWet, class Model, class Data>
WETDEM_HOT_INLINE void close_elements(Model &cm, Data &c, LIGGGHTS::ContactModels::ForceData &fi,
                                      LIGGGHTS::ContactModels::ForceData &fj)
{
  cm.normal_model().close(c);
  CohesionStep<kWet>::close(cm.cohesion_model(), c, fi, fj);
  cm.tangential_model().close(c);
  cm.rolling_model().close(c);
}

}  // namespace wetdem_liggghts

namespace wetpack {

template<int C>
struct FastPairLoop<LIGGGHTS::ContactModels::ContactModel<LIGGGHTS::ContactModels::GranStyle<
    LIGGGHTS::ContactModels::LSD, LIGGGHTS::ContactModels::TANGENTIAL_LSD, C,
    LIGGGHTS::ContactModels::ROLLING_LSD, LIGGGHTS::ContactModels::SURFACE_DEFAULT>>> {
  typedef LIGGGHTS::ContactModels::ContactModel<LIGGGHTS::ContactModels::GranStyle<
      LIGGGHTS::ContactModels::LSD, LIGGGHTS::ContactModels::TANGENTIAL_LSD, C,
      LIGGGHTS::ContactModels::ROLLING_LSD, LIGGGHTS::ContactModels::SURFACE_DEFAULT>>
      Model;
  static constexpr bool kWet = C == LIGGGHTS::ContactModels::COHESION_LIQUID_BRIDGE;
  static constexpr bool kKnown = kWet || C == LIGGGHTS::ContactModels::COHESION_OFF;

  static bool run(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::PairGran *pg, Model &cm, int eflag, int vflag,
                  int addflag)
  {
    static bool said_fast = false, said_generic = false;
    const char *reason = "a cohesion model the pack's loop does not know";
    bool periodic = false;
    const bool fast =
        kKnown && wetdem_liggghts::fast_loop_applies(lmp, pg, cm.normal_model().fast_loop(), eflag,
                                                     vflag, addflag, reason, periodic);
    if (!fast) {
      if (!periodic)
        wetdem_liggghts::report_contact_loop(lmp, false, reason, said_fast, said_generic);
      return false;
    }
    pg->evflag = pg->vflag_fdotr = 0;
    if (batched(std::integral_constant<bool, !kWet>(), lmp, pg, cm, said_fast, said_generic))
      return true;
    wetdem_liggghts::report_contact_loop(
        lmp, true, NULL, said_fast, said_generic,
        kWet ? "contact by contact (wet: faster than batched for the memory-bound wet step)"
             : "contact by contact (the coefficients differ between type pairs or an element "
               "is off)");
    pass(lmp, pg, cm);
    return true;
  }

private:
  // Wet passes run contact by contact: the wet step is bound by memory traffic, and a batch's
  // copies into lanes cost more time than its fewer instructions save (full drum, 1 rank, median
  // of 5 interleaved runs of 200 steps: wet 0.057 s/step contact by contact, 0.063 batched, 0.059
  // LIGGGHTS' generic loop; dry 0.031 batched, 0.037 contact by contact).
  static bool batched(std::false_type /*wet*/, LAMMPS_NS::LAMMPS *, LAMMPS_NS::PairGran *, Model &,
                      bool &, bool &)
  {
    return false;
  }

  // A dry pass with one set of coefficients and every element on runs batched.
  static bool batched(std::true_type /*dry*/, LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::PairGran *pg,
                      Model &cm, bool &said_fast, bool &said_generic)
  {
    const wetdem::TangentialLSD *mt = NULL;
    const wetdem::RollingLSD *mr = NULL;
    const wetdem::NormalLSD *mn = cm.normal_model().uniform_coefficients();
    if (!mn || !cm.tangential_model().uniform_coefficients_all_on(mt, mr)) return false;
    char how[80];
    snprintf(how, sizeof how, "batched (%d contacts at a time, %s)", kLanes, WETPACK_SIMD_NAME);
    wetdem_liggghts::report_contact_loop(lmp, true, NULL, said_fast, said_generic, how);
    pass_batched(lmp, pg, cm, *mn, *mt, *mr);
    return true;
  }

  // One pass over the half neighbour list with the elements' begin/end-of-pass work (the liquid
  // bridge's bridge counts): visit(i, j, jj, dx, dy, dz, rsq, radsum, touching) for every pair
  // inside the interaction range (touching, or inside the contact distance factor), in the
  // list's order, then finish() before the end of the pass; the per-atom 3-vectors are
  // contiguous (LAMMPS' Memory::create): x[j] = x0 + 3 j
  template<class Visit, class Finish>
  WETDEM_HOT_INLINE static void traverse(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::PairGran *pg, Model &cm,
                                         Visit &&visit, Finish &&finish)
  {
    LAMMPS_NS::Atom *atom = lmp->atom;
    const double *const x0 = atom->x[0];
    const double *radius = atom->radius;
    LAMMPS_NS::NeighList *list = pg->list;
    const int inum = list->inum;
    const int *ilist = list->ilist, *numneigh = list->numneigh;
    int **firstneigh = list->firstneigh;
    const double cdf = lmp->neighbor->contactDistanceFactor;
    const double close_factor = cdf * cdf;
    const bool close_range = close_factor > 1.0;  // else no pair apart is inside it (dry cases)
    LIGGGHTS::ContactModels::SurfacesIntersectData pass_data;
    pass_data.computeflag = 1;
    pass_data.shearupdate = 1;
    LIGGGHTS::ContactModels::ForceData pass_fi, pass_fj;
    cm.beginPass(pass_data, pass_fi, pass_fj);
    for (int ii = 0; ii < inum; ++ii) {
      const int i = ilist[ii];
      const double xi = x0[3 * i], yi = x0[3 * i + 1], zi = x0[3 * i + 2];
      const double radi = radius[i];
      const int *const jlist = firstneigh[i];
      const int jnum = numneigh[i];
      for (int jj = 0; jj < jnum; ++jj) {
        const int j = jlist[jj] & NEIGHMASK;
        const double *const xj = x0 + 3 * j;
        const double dx = xi - xj[0], dy = yi - xj[1], dz = zi - xj[2];
        const double rsq = dx * dx + dy * dy + dz * dz;
        const double radsum = radi + radius[j];
        const bool touching = rsq < radsum * radsum;
        if (touching || (close_range && rsq < close_factor * radsum * radsum))
          visit(i, j, jj, dx, dy, dz, rsq, radsum, touching);
      }
    }
    finish();
    cm.endPass(pass_data, pass_fi, pass_fj);
  }

  // one pass, contact by contact
  static void pass(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::PairGran *pg, Model &cm)
  {
    using LIGGGHTS::ContactModels::ForceData;
    LAMMPS_NS::Atom *atom = lmp->atom;
    double **v = atom->v, **f = atom->f, **omega = atom->omega, **torque = atom->torque;
    const double *radius = atom->radius, *rmass = atom->rmass;
    const int *type = atom->type;
    const int nlocal = atom->nlocal;
    const bool newton_pair = lmp->force->newton_pair != 0;
    int **first_flag = pg->listgranhistory->firstneigh;
    double **first_hist = pg->listgranhistory->firstdouble;
    const int dnum = pg->dnum();
    traverse(
        lmp, pg, cm,
        [&](int i, int j, int jj, double dx, double dy, double dz, double rsq, double radsum,
            bool touching) __attribute__((always_inline)) {
          // inlined into traverse (GCC keeps the wet element calls out of line otherwise: -2.6 %
          // instructions per wet step of the full drum)
          wetdem_liggghts::LeanContact c;  // one per pair: kept in registers
          c.area_ratio = 1.0;
          c.i = i;
          c.j = j;
          c.itype = type[i];
          c.jtype = type[j];
          c.radi = radius[i];
          c.radj = radius[j];
          c.radsum = radsum;
          c.rsq = rsq;
          c.delta[0] = dx;
          c.delta[1] = dy;
          c.delta[2] = dz;
          c.contact_flags = &first_flag[i][jj];
          c.contact_history = &first_hist[i][dnum * jj];
          c.v_i = v[i];
          c.v_j = v[j];
          c.omega_i = omega[i];
          c.omega_j = omega[j];
          ForceData fi, fj;
          if (touching) {
            touch(cm, c, rmass, fi, fj);
          } else {
            c.has_force_update = false;
            close(cm, c, fi, fj);
            if (!c.has_force_update) return;
          }
          wetdem_liggghts::add_force_torque(f[i], torque[i], fi);
          if (newton_pair || j < nlocal) wetdem_liggghts::add_force_torque(f[j], torque[j], fj);
        },
        [] {});
  }

  // The dry pass when one set of coefficients holds for every type pair and every element is on
  // (the pack's dry cases). Touching pairs are collected into batches of kLanes and evaluated
  // side by side (kernels/lsd_contact_lanes.h, vectorised); pairs inside the contact distance
  // factor that do not touch wait in the same batch for their scalar close(). At a flush every
  // pair's history, forces and torques are written in the order of the neighbour list, so that
  // every sum is LIGGGHTS' loop's and the results are its bits.
  static constexpr int kLanes = 8;

  static void pass_batched(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::PairGran *pg, Model &cm,
                           const wetdem::NormalLSD &mn, const wetdem::TangentialLSD &mt,
                           const wetdem::RollingLSD &mr)
  {
    int **first_flag = pg->listgranhistory->firstneigh;
    double **first_hist = pg->listgranhistory->firstdouble;
    const int dnum = pg->dnum();
    Batch b(lmp, cm, mn, mt, mr);
    traverse(
        lmp, pg, cm,
        [&](int i, int j, int jj, double dx, double dy, double dz, double rsq, double,
            bool touching) {
          int *const flags = &first_flag[i][jj];
          double *const hist = &first_hist[i][dnum * jj];
          if (touching) b.add_touching(i, j, dx, dy, dz, rsq, flags, hist);
          else b.add_close(i, j, dx, dy, dz, rsq, flags, hist);
        },
        [&] { b.flush(); });
  }

  // The batch of pass_batched: gather (add_touching, add_close), evaluate and write back (flush).
  struct Batch {
    static constexpr int kEntries = 2 * kLanes;  // touching and close pairs in one batch
    struct Entry {
      int i, j;
      int *flags;
      double *hist;
      int lane;     // lane of a touching pair, -1: a close pair
      double d[3];  // close pairs only (a touching pair's are in its lane)
      double rsq;
    };
    // the per-atom arrays of the pass (contiguous 3-vectors: x[j] = x0 + 3 j, see traverse)
    LAMMPS_NS::Atom *atom;
    const double *v0, *omega0, *radius, *rmass;
    double *f0, *torque0;
    Model &cm;
    const wetdem::NormalLSD &mn;
    const wetdem::TangentialLSD &mt;
    const wetdem::RollingLSD &mr;
    int nlocal, toff, roff, n, m;
    bool newton_pair;
    double now, dt;
    Entry entries[kEntries];
    wetdem::lsd::ContactLanes<kLanes> lanes;

    Batch(LAMMPS_NS::LAMMPS *lmp, Model &model, const wetdem::NormalLSD &n_,
          const wetdem::TangentialLSD &t_, const wetdem::RollingLSD &r_)
      : atom(lmp->atom), v0(lmp->atom->v[0]), omega0(lmp->atom->omega[0]),
        radius(lmp->atom->radius), rmass(lmp->atom->rmass), f0(lmp->atom->f[0]),
        torque0(lmp->atom->torque[0]), cm(model), mn(n_), mt(t_), mr(r_), nlocal(lmp->atom->nlocal),
        toff(model.tangential_model().history_offset()),
        roff(model.tangential_model().rolling_offset()), n(0), m(0),
        newton_pair(lmp->force->newton_pair != 0), now(static_cast<double>(lmp->update->ntimestep)),
        dt(lmp->update->dt)
    {
      lanes.clear();
    }

    WETDEM_HOT_INLINE Entry &entry(int i, int j, int *flags, double *hist, int lane)
    {
      Entry &e = entries[m++];
      e.i = i;
      e.j = j;
      e.flags = flags;
      e.hist = hist;
      e.lane = lane;
      return e;
    }

    WETDEM_HOT_INLINE void add_touching(int i, int j, double dx, double dy, double dz, double rsq,
                                        int *flags, double *hist)
    {
      using namespace wetdem::lsd;
      ContactLanes<kLanes> &b = lanes;
      const double *vi = v0 + 3 * i, *vj = v0 + 3 * j, *wi = omega0 + 3 * i, *wj = omega0 + 3 * j;
      b.d[0][n] = dx;
      b.d[1][n] = dy;
      b.d[2][n] = dz;
      b.rsq[n] = rsq;
      b.radi[n] = radius[i];
      b.radj[n] = radius[j];
      b.mi[n] = rmass[i];
      b.mj[n] = rmass[j];
      for (int c = 0; c < 3; ++c) {
        b.vi[c][n] = vi[c];
        b.vj[c][n] = vj[c];
        b.wi[c][n] = wi[c];
        b.wj[c][n] = wj[c];
      }
      const double *ht = hist + toff, *hr = hist + roff;
      for (int s = 0; s < kTangentialSlots; ++s) b.tin[s][n] = ht[s];
      for (int s = 0; s < kRollingSlots; ++s)
        if (s != kRollingUnusedSlot) b.rin[s][n] = hr[s];
      entry(i, j, flags, hist, n);
      if (++n == kLanes || m == kEntries) flush();
    }

    WETDEM_HOT_INLINE void add_close(int i, int j, double dx, double dy, double dz, double rsq,
                                     int *flags, double *hist)
    {
      Entry &e = entry(i, j, flags, hist, -1);
      e.d[0] = dx;
      e.d[1] = dy;
      e.d[2] = dz;
      e.rsq = rsq;
      if (m == kEntries) flush();
    }

    void flush()
    {
      if (m == 0) return;
      if (n > 0) wetdem::lsd::contact_lanes(mn, mt, mr, now, dt, lanes);
      for (int k = 0; k < m; ++k) {
        const Entry &e = entries[k];
        LIGGGHTS::ContactModels::ForceData fi, fj;
        if (e.lane >= 0) {
          write_touching(e, fi, fj);
        } else {
          wetdem_liggghts::LeanContact c;
          lean_contact(e, e.d, e.rsq, c);
          c.has_force_update = false;
          FastPairLoop::close(cm, c, fi, fj);
          if (!c.has_force_update) continue;
        }
        wetdem_liggghts::add_force_torque(atom->f[e.i], atom->torque[e.i], fi);
        if (newton_pair || e.j < nlocal)
          wetdem_liggghts::add_force_torque(atom->f[e.j], atom->torque[e.j], fj);
      }
      n = m = 0;
    }

    // the record the elements' scalar functions read, for entry e at separation d, rsq
    WETDEM_HOT_INLINE void lean_contact(const Entry &e, const double d[3], double rsq,
                                        wetdem_liggghts::LeanContact &c) const
    {
      c.area_ratio = 1.0;
      c.i = e.i;
      c.j = e.j;
      c.itype = atom->type[e.i];
      c.jtype = atom->type[e.j];
      c.radi = radius[e.i];
      c.radj = radius[e.j];
      c.radsum = c.radi + c.radj;
      c.rsq = rsq;
      c.delta[0] = d[0];
      c.delta[1] = d[1];
      c.delta[2] = d[2];
      c.contact_flags = e.flags;
      c.contact_history = e.hist;
      c.v_i = atom->v[e.i];
      c.v_j = atom->v[e.j];
      c.omega_i = atom->omega[e.i];
      c.omega_j = atom->omega[e.j];
    }

    // a touching pair's history, flags and force/torque from its lane; the blocks' constants only
    // when the contact formed at this step (else they are unchanged)
    WETDEM_HOT_INLINE void write_touching(const Entry &e, LIGGGHTS::ContactModels::ForceData &fi,
                                          LIGGGHTS::ContactModels::ForceData &fj)
    {
      using namespace wetdem::lsd;
      const ContactLanes<kLanes> &b = lanes;
      const int l = e.lane;
      *e.flags |= LIGGGHTS::ContactModels::CONTACT_NORMAL_MODEL |
                  LIGGGHTS::ContactModels::CONTACT_TANGENTIAL_MODEL |
                  LIGGGHTS::ContactModels::CONTACT_ROLLING_MODEL;
      double *ht = e.hist + toff, *hr = e.hist + roff;
      for (int s = 0; s < kTangentialStepSlots; ++s) ht[s] = b.tout[s][l];
      for (int s = 0; s < kRollingStepSlots; ++s) hr[s] = b.rout[s][l];
      if (b.fresh[l] != 0.0) {
        for (int s = kTangentialStepSlots; s < kTangentialSlots; ++s) ht[s] = b.tout[s][l];
        for (int s = kRollingStepSlots; s < kRollingSlots; ++s)
          if (s != kRollingUnusedSlot) hr[s] = b.rout[s][l];
      }
      for (int c = 0; c < 3; ++c) {
        fi.delta_F[c] = b.Fi[c][l];
        fj.delta_F[c] = b.Fj[c][l];
        fi.delta_torque[c] = b.Ti[c][l];
        fj.delta_torque[c] = b.Tj[c][l];
      }
    }
  };

  // a touching pair: LIGGGHTS' order of the elements (surface, normal, cohesion, tangential;
  // rolling is computed by the tangential element, detail/lsd_coupling.h)
  WETDEM_HOT_INLINE static void touch(Model &cm, wetdem_liggghts::LeanContact &c,
                                      const double *rmass, LIGGGHTS::ContactModels::ForceData &fi,
                                      LIGGGHTS::ContactModels::ForceData &fj)
  {
    const double r = std::sqrt(c.rsq);
    const double rinv = 1.0 / r;
    c.r = r;
    c.rinv = rinv;
    c.en[0] = c.delta[0] * rinv;
    c.en[1] = c.delta[1] * rinv;
    c.en[2] = c.delta[2] * rinv;
    const double mi = rmass[c.i], mj = rmass[c.j];
    c.mi = mi;
    c.mj = mj;
    c.meff = mi * mj / (mi + mj);
    wetdem_liggghts::touching_elements<kWet>(
        cm, c,
        wetdem::kinematics::pair_velocity(c.v_i, c.v_j, c.omega_i, c.omega_j, c.en, c.delta, r,
                                          rinv, c.radi, c.radj, c.radsum),
        fi, fj);
  }

  // not touching, inside the contact distance factor: the order of LIGGGHTS' surfacesClose
  static void close(Model &cm, wetdem_liggghts::LeanContact &c,
                    LIGGGHTS::ContactModels::ForceData &fi, LIGGGHTS::ContactModels::ForceData &fj)
  {
    wetdem_liggghts::close_elements<kWet>(cm, c, fi, fj);
  }
};

// The wall contact of the pack's loop: one particle-primitive wall contact of fix wall/gran
// (Walls::Granular::compute_force, fix_wall_gran_base.h), the same steps in the same order with
// the element functions inlined, and without what the pack's cases do not use. LIGGGHTS' wall
// code runs instead for mesh walls, for setting fast_loop off (of the wall: after the wall's
// geometry, `fix ... wall/gran model lsd ... primitive type 1 zplane 0 fast_loop off`), for
// stored wall forces, compute wall/gran/local, heat transfer, fix rigid, summed normal forces, a
// surface model with dissipated-energy bookkeeping, or a pass without history update.
template<int C>
struct FastWallContact<LIGGGHTS::ContactModels::ContactModel<LIGGGHTS::ContactModels::GranStyle<
    LIGGGHTS::ContactModels::LSD, LIGGGHTS::ContactModels::TANGENTIAL_LSD, C,
    LIGGGHTS::ContactModels::ROLLING_LSD, LIGGGHTS::ContactModels::SURFACE_DEFAULT>>> {
  typedef LIGGGHTS::ContactModels::ContactModel<LIGGGHTS::ContactModels::GranStyle<
      LIGGGHTS::ContactModels::LSD, LIGGGHTS::ContactModels::TANGENTIAL_LSD, C,
      LIGGGHTS::ContactModels::ROLLING_LSD, LIGGGHTS::ContactModels::SURFACE_DEFAULT>>
      Model;
  static constexpr bool kWet = C == LIGGGHTS::ContactModels::COHESION_LIQUID_BRIDGE;
  static constexpr bool kKnown = kWet || C == LIGGGHTS::ContactModels::COHESION_OFF;

  static bool applies(LAMMPS_NS::FixWallGran *wg, Model &cm, LAMMPS_NS::FixMeshSurface *fix_mesh)
  {
    return kKnown && !fix_mesh && cm.normal_model().fast_wall() && wg->computeflag() &&
           wg->shearupdate() && !wg->store_force() && !wg->store_force_contact() &&
           !wg->store_force_contact_stress() && !(wg->compute_wall_gran_local() && wg->addflag()) &&
           !wg->heattransfer_flag() && !wg->fix_rigid() && !wg->store_sum_normal_force();
  }

  // the log says once that the pack's wall contact runs
  static void report(LAMMPS_NS::LAMMPS *lmp)
  {
    static bool said = false;
    if (said) return;
    said = true;
    if (lmp->comm->me == 0) {
      const char *msg = "model lsd wall contact: the pack's own (fast_loop on)\n";
      if (lmp->screen) fputs(msg, lmp->screen);
      if (lmp->logfile) fputs(msg, lmp->logfile);
    }
  }

  // The whole pass over a primitive wall's neighbours (FixWallGran::post_force_primitive hands it
  // over for spheres with contact history, without shear or multicontact; patch 0008): the steps
  // of LIGGGHTS' loop and of run() below for each neighbour, in the same order and with the same
  // operations, without the per-contact virtual call, SurfacesIntersectData and runtime wall
  // branches (LeanWallContact).
  static bool run_primitive(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::FixWallGran *wg, Model &cm,
                            const PrimitiveWallPass &p)
  {
    if (!applies(wg, cm, NULL)) return false;
    report(lmp);
    if (p.angvel_w) primitive_pass<true>(lmp, wg, cm, p);
    else primitive_pass<false>(lmp, wg, cm, p);
    return true;
  }

  static bool run(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::FixWallGran *wg, Model &cm,
                  LIGGGHTS::ContactModels::SurfacesIntersectData &sidata, bool intersectflag,
                  double *vwall, LAMMPS_NS::FixMeshSurface *fix_mesh, int, LAMMPS_NS::TriMesh *,
                  int)
  {
    if (!applies(wg, cm, fix_mesh)) return false;
    report(lmp);
    LAMMPS_NS::Atom *atom = lmp->atom;
    const int ip = sidata.i;
    LIGGGHTS::ContactModels::ForceData fi, fj;
    sidata.v_i = atom->v[ip];
    sidata.v_j = vwall;
    sidata.omega_i = atom->omega[ip];
    sidata.r = sidata.radi - sidata.deltan;  // deltan < 0 is passed
    sidata.rsq = sidata.r * sidata.r;
    const double rinv = 1.0 / sidata.r;
    sidata.rinv = rinv;
    sidata.area_ratio = 1.;
    sidata.j = -wg->atom_type_wall();
    sidata.contact_flags = NULL;
    sidata.itype = atom->type[ip];
    const double mass = atom->rmass[ip];
    sidata.meff = mass;
    sidata.mi = mass;
    sidata.computeflag = 1;
    sidata.shearupdate = 1;
    sidata.jtype = wg->atom_type_wall();
    sidata.radsum = sidata.radi;
    sidata.en[0] = sidata.delta[0] * rinv;
    sidata.en[1] = sidata.delta[1] * rinv;
    sidata.en[2] = sidata.delta[2] * rinv;
    if (intersectflag) {
      cm.surface_model().surfacesIntersect(sidata, fi, fj);
      cm.normal_model().contact(sidata, fi, fj);
      wetdem_liggghts::CohesionStep<kWet>::contact(cm.cohesion_model(), sidata, fi, fj);
      cm.tangential_model().contact(sidata, fi, fj);
      sidata.has_force_update = true;
    } else {
      sidata.has_force_update = false;
      wetdem_liggghts::close_elements<kWet>(cm, sidata, fi, fj);
    }
    if (sidata.has_force_update)
      wetdem_liggghts::add_force_torque(atom->f[ip], atom->torque[ip], fi);
    return true;
  }

private:
  // kTurning: keyword ang_vel, the wall's velocity at the contact point c = x + delta is
  // w x (c - o) (LIGGGHTS' rdist, vectorCross3D); else the wall is at rest (v_wall = 0)
  template<bool kTurning>
  static void primitive_pass(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::FixWallGran *wg, Model &cm,
                             const PrimitiveWallPass &p)
  {
    using LIGGGHTS::ContactModels::ForceData;
    LAMMPS_NS::Atom *atom = lmp->atom;
    double **v = atom->v, **omega = atom->omega, **f = atom->f, **torque = atom->torque;
    const double *rmass = atom->rmass;
    const int *type = atom->type;
    const int wall_type = wg->atom_type_wall();
    LAMMPS_NS::PrimitiveWall *const wall = p.wall;
    double v_wall[3] = {0.0, 0.0, 0.0};
    for (int n = 0; n < p.nneighbors; ++n) {
      const int ip = p.neighbors[n];
      if (!(p.mask[ip] & p.groupbit)) continue;
      double *const xi = p.x[ip];
      const double radi = p.radius[ip];
      double delta[3];                                          // from the centre to the wall
      const double dn = wall->resolveContact(xi, radi, delta);  // < 0: overlap
      if (dn > p.cutneighmax) continue;
      double *const hist = p.c_history[ip];
      if (!(dn <= 0 || dn < p.contact_distance_multiplier * p.radius[ip])) {
        for (int k = 0; k < p.dnum; ++k) hist[k] = 0.0;  // vectorZeroizeN
        continue;
      }
      if (kTurning) {
        double rdist[3];
        for (int k = 0; k < 3; k++) rdist[k] = xi[k] + delta[k] - p.angvel_o[k];
        LAMMPS_NS::vectorCross3D(p.angvel_w, rdist, v_wall);
      }
      // run() with sidata.deltan = -dn, sidata.delta = -delta
      wetdem_liggghts::LeanWallContact c;
      c.i = ip;
      c.j = -wall_type;
      c.itype = type[ip];
      c.jtype = wall_type;
      c.radi = radi;
      c.radj = 0.0;  // unread for a wall
      c.radsum = radi;
      c.contact_history = hist;
      c.v_i = v[ip];
      c.v_j = v_wall;
      c.omega_i = omega[ip];
      c.omega_j = NULL;  // unread for a wall
      c.delta[0] = -delta[0];
      c.delta[1] = -delta[1];
      c.delta[2] = -delta[2];
      const double overlap = -dn;
      c.r = radi - overlap;
      c.rsq = c.r * c.r;
      const double rinv = 1.0 / c.r;
      c.rinv = rinv;
      const double mass = rmass[ip];
      c.meff = mass;
      c.mi = mass;
      c.mj = 0.0;  // unread for a wall
      c.en[0] = c.delta[0] * rinv;
      c.en[1] = c.delta[1] * rinv;
      c.en[2] = c.delta[2] * rinv;
      ForceData fi, fj;
      if (dn <= 0) {
        // the wall branch of SurfaceModel<SURFACE_DEFAULT>::surfacesIntersect
        wetdem_liggghts::touching_elements<kWet>(
            cm, c,
            wetdem::kinematics::wall_velocity(c.v_i, c.v_j, c.omega_i, c.en, c.delta, c.r, rinv,
                                              radi, overlap),
            fi, fj);
        wetdem_liggghts::add_force_torque(f[ip], torque[ip], fi);
      } else {
        c.deltan = overlap;
        c.has_force_update = false;
        wetdem_liggghts::close_elements<kWet>(cm, c, fi, fj);
        if (c.has_force_update) wetdem_liggghts::add_force_torque(f[ip], torque[ip], fi);
      }
    }
  }
};

}  // namespace wetpack

#endif
