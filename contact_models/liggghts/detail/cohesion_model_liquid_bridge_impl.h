// Thin LIGGGHTS adapter of the toroidal liquid bridge (kernels/liquid_bridge_toroidal.h),
// the paper's Eq. (4): static "gorge" force + viscous force with the d_min clamp, between particles
// and between a particle and a wall (sphere-plane limit). docs/liquid-bridge.md has the details.
//
// Properties (fix property/global), SI units:
//   surfaceTension         scalar       gamma [N/m], >= 0
//   contactAngle           peratomtype  theta [deg], 0 <= theta < 90 (pair: mean of the two types)
//   fluidViscosity         scalar       mu [Pa s], >= 0 (0 switches the viscous term off)
//   minSeparationDistance  scalar       d_min [m], > 0 (the paper: 1e-5)
//   liquidContent          scalar       liquid/solid volume of every particle, 0 <= c <= 0.2
//                                       (Shi & McCarthy 2008 split; default volume rule)
//   liquidBridgeVolume     scalar       V [m^3], > 0, every bridge (only with volume_fixed on)
//   liquidRuptureSplit     scalar       exponent p of the rupture split r^p: 3 or 0 (only with
//                                       liquid_migration on)
// Settings: volume_fixed on|off (default off); liquid_migration on|off (default off: static
// film). With migration the films move (kernels/liquid_migration.h, docs/liquid-bridge.md
// "Liquid migration"): per-atom fix property/atom liquidFilm (restart), liquidInBridges (half of
// each pair bridge + each wall bridge, recomputed every pass), liquidFilmChange and
// liquidFilmDemand (scratch of one pass); their bookkeeping is detail/liquid_films.h.
//
// Bridge life (history values, all visible in compute pair/gran/local):
//   lb_state    1 while a bridge exists: formed on contact, kept while d <= D_rupt, broken
//               beyond (force exactly 0); pairs that never touched have no bridge
//   lb_beta     filling angle on the smaller sphere [rad] (warm start of the solve)
//   lb_slope    d V^(1/4) / d beta of the last solve (warm start)
//   lb_volume   bridge volume V [m^3], fixed at formation
//   lb_drupt    D_rupt = (1 + theta/2) V^(1/3) [m] (Lian et al. 1993)
//   lb_fstatic  static force [N], attractive positive
//   lb_fviscous viscous force [N], attractive positive (opposes separation / approach)
//   lb_step     last time step the bridge was evaluated: a bridge not evaluated on the previous
//               step has left the interaction range (e.g. a primitive wall's neighbour list) and
//               is broken
//   lb_gap      gap d of the last solve [m] (0 in contact; -1 before the first solve)
//   lb_rho2     gorge radius of the last solve [m]: a bridge in contact (d = 0 every step)
//               reuses lb_fstatic and lb_rho2 without solving again
//   lb_invmass  1/m* of the pair [1/kg] (LIGGGHTS' effective mass at formation; a wall: 1/m_i),
//               for the implicit viscous force
// Viscous term: implicit (kernel viscous_force_implicit, "Time integration" in
// kernels/liquid_bridge_toroidal.h), F_v = c v_n / (1 + n c dt/m*), n = the larger bridge count
// of the two particles in the previous force evaluation (at least 1), stable at any time step.
// Pairs of radii that are uniform per atom type at setup read F_static(d), rho2(d) from
// per-type-pair tables (kernel BridgeTable, built and self-checked at setup); lb_beta and
// lb_slope then stay 0.
// Per particle: fix property/atom liquidBridgeCount (created by `pair_style gran ... cohesion
// liquid_bridge`) = number of bridges (pair + wall) of the particle in the last force
// evaluation, for dumps and computes (f_liquidBridgeCount). Walls add to it only when the pair
// style uses liquid_bridge too (the pair model resets it every step). Its value of the previous
// step is kept in fix property/atom liquidBridgeCountLast (sent to ghost atoms every step) for n;
// without liquid_bridge in the pair style, walls use n = 1.
#ifndef WETDEM_COHESION_MODEL_LIQUID_BRIDGE_IMPL_H
#define WETDEM_COHESION_MODEL_LIQUID_BRIDGE_IMPL_H

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>
#include <mpi.h>
#include "contact_models.h"
#include "cohesion_model_base.h"
#include "global_properties.h"
#include "fix_property_atom.h"
#include "fix_property_global.h"
#include "neighbor.h"
#include "atom.h"
#include "comm.h"
#include "update.h"
#include "modify.h"
#include "force.h"
#include "error.h"
#include "kernels/contact_geometry.h"
#include "kernels/liquid_bridge_toroidal.h"
#include "liquid_films.h"

namespace wetdem_liquid_bridge_params {

inline ScalarProperty *createFluidViscosityLB(PropertyRegistry &registry, const char *caller, bool)
{
  return MODEL_PARAMS::createScalarProperty(registry, "fluidViscosity", caller);
}
inline ScalarProperty *createLiquidContentLB(PropertyRegistry &registry, const char *caller, bool)
{
  return MODEL_PARAMS::createScalarProperty(registry, "liquidContent", caller);
}
inline ScalarProperty *createMinSeparationDistanceLB(PropertyRegistry &registry, const char *caller,
                                                     bool)
{
  return MODEL_PARAMS::createScalarProperty(registry, "minSeparationDistance", caller);
}
inline ScalarProperty *createLiquidBridgeVolumeLB(PropertyRegistry &registry, const char *caller,
                                                  bool)
{
  return MODEL_PARAMS::createScalarProperty(registry, "liquidBridgeVolume", caller);
}
}  // namespace wetdem_liquid_bridge_params

namespace LIGGGHTS {
namespace ContactModels {

template<>
class CohesionModel<COHESION_LIQUID_BRIDGE> : public CohesionModelBase
{
  enum {
    H_STATE,
    H_BETA,
    H_SLOPE,
    H_VOLUME,
    H_DRUPT,
    H_FSTATIC,
    H_FVISC,
    H_STEP,
    H_GAP,
    H_RHO2,
    H_INVM,
    H_N
  };

  struct TypePair {
    double theta, cos_t, sin_t;
  };

  // the demand sweep's test (LiquidFilms::migration_begin): a touching pair forms a bridge in
  // this pass unless it has a live one
  struct LiveBridge {
    const CohesionModel *model;
    bool operator()(const double *history) const
    {
      const double *h = history + model->h0_;
      return h[H_STATE] == 1.0 && !model->stale(h);
    }
  };

  // the liquid's and the type pair's part of a bridge's parameters (the radii are the caller's)
  void set_liquid(wetdem::liquid_bridge::BridgeParams &p, const TypePair &c) const
  {
    p.theta = c.theta;
    p.cos_t = c.cos_t;
    p.sin_t = c.sin_t;
    p.gamma = gamma_;
    p.mu = mu_;
    p.d_min = dmin_;
  }

public:
  CohesionModel(LAMMPS *lmp, IContactHistorySetup *hsetup, class ContactModelBase *cmb)
    : CohesionModelBase(lmp, hsetup, cmb), is_wall_(cmb->is_wall()), volume_fixed_(false),
      ntypes_(0), gamma_(0.0), mu_(0.0), dmin_(0.0), content_(0.0), volume_(0.0),
      range_factor_(1.0), count_(NULL), last_(NULL), counted_passes_(0), off_(false), pass_step_(0),
      pass_count_all_j_(false), pass_nlocal_(0), pass_dt_(0.0), migration_(false),
      films_(lmp, is_wall_)
  {
    static const char *names[H_N] = {"lb_state", "lb_beta",    "lb_slope",    "lb_volume",
                                     "lb_drupt", "lb_fstatic", "lb_fviscous", "lb_step",
                                     "lb_gap",   "lb_rho2",    "lb_invmass"};
    for (int k = 0; k < H_N; ++k) {
      const int o = hsetup->add_history_value(names[k], "0");
      if (k == 0) h0_ = o;
    }
    // the per-particle bridge count exists from the pair_style command on, so that computes and
    // dumps defined before the first run can use it (f_liquidBridgeCount)
    if (!is_wall_ && !modify->find_fix_property("liquidBridgeCount", "property/atom", "scalar", 0,
                                                0, "cohesion liquid_bridge", false)) {
      const char *args[9] = {"liquidBridgeCount",
                             "all",
                             "property/atom",
                             "liquidBridgeCount",
                             "scalar",
                             "no",
                             "no",
                             "yes",
                             "0."};
      modify->add_fix(9, const_cast<char **>(args));
    }
  }

  void registerSettings(Settings &settings)
  {
    settings.registerOnOff("volume_fixed", volume_fixed_, false);
    settings.registerOnOff("liquid_migration", migration_, false);
  }

  // with migration the pair style creates the per-atom films when its command is read, so that
  // dumps can use them before the first run and a restart file read before restores them
  void postSettings(IContactHistorySetup *, ContactModelBase *)
  {
    if (!migration_) return;
    if (volume_fixed_) {
      error->all(FLERR,
                 "cohesion liquid_bridge: liquid_migration on takes the bridge volume from "
                 "the particle films: volume_fixed must be off (got on)");
    }
    if (!is_wall_) films_.create_films("cohesion liquid_bridge");
  }

  void connectToProperties(PropertyRegistry &registry)
  {
    const char *caller = "cohesion liquid_bridge";
    const double *theta = connect_liquid(registry, caller);
    if (force->cg_active()) error->cg(FLERR, caller);
    check_liquid(caller);
    if (migration_) films_.connect_migration(registry, caller);
    else films_.check_static_wall(caller);
    ntypes_ = registry.max_type();
    const double theta_max = set_type_pairs(theta, caller);
    off_ = (gamma_ == 0.0 && mu_ == 0.0) || (!volume_fixed_ && content_ == 0.0);

    double rmin, rmax;
    const bool have_atoms = radius_range(rmin, rmax);
    set_interaction_range(caller, theta_max, rmin, have_atoms);
    report_viscous_stability(caller, have_atoms);
    build_tables(caller, have_atoms);
    connect_bridge_counts(caller);
  }

  // Called by the pair style before its loop over neighbour pairs (fix wall/gran does not call
  // it, so the wall instance reads the step and the counts live): the step and the bridge-count
  // bookkeeping values are fixed for the whole pass. Out of line: inlined into the pack's pair
  // loops (as GCC does once the films' pass start is another class's), it changes the register
  // allocation of their hot part
  __attribute__((noinline)) void beginPass(SurfacesIntersectData &sidata, ForceData &, ForceData &)
  {
    pass_step_ = update->ntimestep;
    pass_count_all_j_ = force->newton_pair != 0;
    pass_nlocal_ = atom->nlocal;
    pass_dt_ = update->dt;
    if (count_ && sidata.computeflag) {
      double *c = count_->vector_atom;
      if (last_ && !off_) {
        // the counts of the last evaluation (pairs, reverse-communicated, + walls) become n. The
        // first pass of a process does not count every bridge after read_restart (LIGGGHTS
        // attaches the restored pair histories at the first neighbour build): counts are taken
        // from the second pass on; before, the restored values (or 0: n = 1) stay
        double *l = last_->vector_atom;
        if (counted_passes_ >= 2)
          for (int k = 0; k < pass_nlocal_; ++k) l[k] = c[k];
        last_->do_forward_comm();
      }
      const int n = atom->nlocal + atom->nghost;
      for (int k = 0; k < n; ++k) c[k] = 0.0;
    }
    if (migration_ && sidata.computeflag) {
      const LiveBridge live = {this};
      films_.migration_begin(content_, off_, pass_count_all_j_, live);
    }
  }

  void endPass(SurfacesIntersectData &sidata, ForceData &, ForceData &)
  {
    if (count_ && sidata.computeflag && force->newton_pair) count_->do_reverse_comm();
    if (migration_ && !off_ && sidata.computeflag) films_.migration_end();
    if (sidata.computeflag && !off_ && counted_passes_ < 2) ++counted_passes_;
  }

  inline void endSurfacesIntersect(SurfacesIntersectData &, ForceData &, ForceData &) {}

  // in contact (d <= 0): the bridge forms (if new) and acts with the d = 0 geometry
  void surfacesIntersect(SurfacesIntersectData &sidata, ForceData &i_forces, ForceData &j_forces)
  {
    contact(sidata, i_forces, j_forces);
  }

  // not touching, inside the interaction range: an existing bridge acts or breaks
  void surfacesClose(SurfacesCloseData &scdata, ForceData &i_forces, ForceData &j_forces)
  {
    close(scdata, i_forces, j_forces);
  }

  // Data: SurfacesIntersectData / SurfacesCloseData, or the pack's contact loop's lean record
  // with the same members (wetpack_fast_loop_lsd.h)
  template<class Data>
  __attribute__((always_inline)) inline void contact(Data &sidata, ForceData &i_forces,
                                                     ForceData &j_forces)
  {
    if (off_) return;
    double *h = &sidata.contact_history[h0_];
    const double radj = sidata.is_wall ? 0.0 : sidata.radj;
    if (h[H_STATE] != 1.0 || stale(h)) {
      if (!migration_) {
        form_bridge(h, static_volume(sidata.radi, radj, sidata.is_wall), sidata.radi, radj,
                    sidata.is_wall, sidata.itype, sidata.jtype, sidata.meff);
      } else {
        if (!sidata.computeflag) return;  // a pass that only reports (pair/gran/local) moves none
        form_from_films(h, sidata.i, sidata.j, sidata.radi, radj, sidata.is_wall, sidata.itype,
                        sidata.jtype, sidata.meff);
      }
    }
    apply(sidata, h, sidata.radi, radj, 0.0, sidata.vn, sidata.en[0], sidata.en[1], sidata.en[2],
          i_forces, j_forces);
  }

  // with migration: a bridge forms from the two films (a stale pair bridge returns its liquid
  // first; a wall's was returned when it was not seen, reconcile_walls). Out of line and on
  // plain values, so that the static film's contact stays small where the contact loops inline
  // it
  __attribute__((noinline)) void form_from_films(double *h, int i, int j, double ri, double rj,
                                                 bool wall, int itype, int jtype, double meff)
  {
    if (h[H_STATE] == 1.0 && !wall) films_.give_back(i, j, ri, rj, wall, h[H_VOLUME]);
    form_bridge(h, films_.take_films(i, j, ri, rj, wall), ri, rj, wall, itype, jtype, meff);
  }

  template<class Data>
  inline void close(Data &scdata, ForceData &i_forces, ForceData &j_forces)
  {
    double *h = &scdata.contact_history[h0_];
    if (off_ || h[H_STATE] != 1.0) {
      if (scdata.contact_flags) *scdata.contact_flags &= ~CONTACT_COHESION_MODEL;
      return;
    }
    const double r = std::sqrt(scdata.rsq);
    const double radj = scdata.is_wall ? 0.0 : scdata.radj;
    const double d = scdata.is_wall ? r - scdata.radi : r - scdata.radsum;
    if (d > h[H_DRUPT] || stale(h)) {
      if (migration_) {
        if (!scdata.computeflag) return;  // a pass that only reports (pair/gran/local)
        if (!(scdata.is_wall && stale(h)))
          films_.give_back(scdata.i, scdata.j, scdata.radi, radj, scdata.is_wall, h[H_VOLUME]);
      }
      break_bridge(h);
      if (scdata.contact_flags) *scdata.contact_flags &= ~CONTACT_COHESION_MODEL;
      return;
    }
    const double rinv = 1.0 / r;
    const double enx = scdata.delta[0] * rinv, eny = scdata.delta[1] * rinv,
                 enz = scdata.delta[2] * rinv;
    const double *vi = scdata.v_i, *vj = scdata.v_j;
    const double vn = (vi[0] - vj[0]) * enx + (vi[1] - vj[1]) * eny + (vi[2] - vj[2]) * enz;
    apply(scdata, h, scdata.radi, radj, d, vn, enx, eny, enz, i_forces, j_forces);
    scdata.has_force_update = true;
  }

private:
  // registers and connects the liquid's properties (fix property/global); returns the contact
  // angle per atom type [rad], index 1..ntypes
  const double *connect_liquid(PropertyRegistry &registry, const char *caller)
  {
    using namespace wetdem_liquid_bridge_params;
    registry.registerProperty("surfaceTension", &MODEL_PARAMS::createSurfaceTension);
    registry.registerProperty("contactAngle", &MODEL_PARAMS::createContactAngle);
    registry.registerProperty("fluidViscosity", &createFluidViscosityLB);
    registry.registerProperty("minSeparationDistance", &createMinSeparationDistanceLB);
    registry.connect("surfaceTension", gamma_, caller);
    registry.connect("fluidViscosity", mu_, caller);
    registry.connect("minSeparationDistance", dmin_, caller);
    double *theta = NULL;
    registry.connect("contactAngle", theta, caller);
    if (volume_fixed_) {
      registry.registerProperty("liquidBridgeVolume", &createLiquidBridgeVolumeLB);
      registry.connect("liquidBridgeVolume", volume_, caller);
    } else {
      registry.registerProperty("liquidContent", &createLiquidContentLB);
      registry.connect("liquidContent", content_, caller);
    }
    return theta;
  }

  // the scalar liquid properties against their allowed ranges (header comment)
  void check_liquid(const char *caller)
  {
    char msg[512];
    if (!(gamma_ >= 0.0)) {
      snprintf(msg, sizeof msg,
               "%s: surfaceTension (fix property/global, N/m) must be >= 0, got %g", caller,
               gamma_);
      error->all(FLERR, msg);
    }
    if (!(mu_ >= 0.0)) {
      snprintf(msg, sizeof msg,
               "%s: fluidViscosity (fix property/global, Pa s) must be >= 0, got %g", caller, mu_);
      error->all(FLERR, msg);
    }
    if (!(dmin_ > 0.0)) {
      snprintf(msg, sizeof msg,
               "%s: minSeparationDistance (fix property/global, absolute length in m, "
               "the paper's value 1e-5) must be > 0, got %g",
               caller, dmin_);
      error->all(FLERR, msg);
    }
    if (volume_fixed_ && !(volume_ > 0.0)) {
      snprintf(msg, sizeof msg,
               "%s: liquidBridgeVolume (fix property/global, m^3) must be > 0 with "
               "volume_fixed on, got %g",
               caller, volume_);
      error->all(FLERR, msg);
    }
    if (!volume_fixed_ && !(content_ >= 0.0 && content_ <= 0.2)) {
      snprintf(
          msg, sizeof msg,
          "%s: liquidContent (fix property/global, liquid volume / solid volume, a "
          "fraction: 0.03 = 3 %%) must be in [0, 0.2], got %g; above ~0.2 the liquid is no longer in "
          "pendular bridges (funicular regime) and this model does not apply",
          caller, content_);
      error->all(FLERR, msg);
    }
  }

  // checks the contact angle of every atom type and fills coeff_ (pair angle = mean of the two
  // types'); returns the largest pair angle [rad]
  double set_type_pairs(const double *theta, const char *caller)
  {
    char msg[512];
    coeff_.assign((ntypes_ + 1) * (ntypes_ + 1), TypePair());
    double theta_max = 0.0;
    for (int i = 1; i <= ntypes_; ++i) {
      if (!(theta[i] >= 0.0 && theta[i] < 0.5 * wetdem::liquid_bridge::kPi)) {
        snprintf(
            msg, sizeof msg,
            "%s: contactAngle of atom type %d is %g deg; allowed 0 <= theta < 90 deg. "
            "theta >= 90 deg is a non-wetting liquid: its bridge has positive Laplace pressure and "
            "pushes the particles apart -- not a pendular cohesion, refused",
            caller, i, theta[i] * 180.0 / wetdem::liquid_bridge::kPi);
        error->all(FLERR, msg);
      }
    }
    for (int i = 1; i <= ntypes_; ++i)
      for (int j = 1; j <= ntypes_; ++j) {
        TypePair &c = coeff_[i * (ntypes_ + 1) + j];
        c.theta = 0.5 * (theta[i] + theta[j]);
        c.cos_t = std::cos(c.theta);
        c.sin_t = std::sin(c.theta);
        theta_max = std::max(theta_max, c.theta);
      }
    return theta_max;
  }

  // particle radius range [m] over the current atoms of all processes (for the range and the
  // stability reports); false when there are no atoms yet
  bool radius_range(double &rmin, double &rmax) const
  {
    rmin = 1e300;
    rmax = 0.0;
    const int nlocal = atom->nlocal;
    for (int k = 0; k < nlocal; ++k) {
      rmin = std::min(rmin, atom->radius[k]);
      rmax = std::max(rmax, atom->radius[k]);
    }
    double g[2] = {rmin, -rmax}, gr[2];
    MPI_Allreduce(g, gr, 2, MPI_DOUBLE, MPI_MIN, world);
    rmin = gr[0];
    rmax = -gr[1];
    return rmax > 0.0;
  }

  // largest D_rupt / (r_i + r_j) of a pair (D_rupt / r_i of a wall) the liquid can form, at the
  // largest pair angle theta_max [rad] (kernels/liquid_bridge_volume.h)
  double largest_rupture_ratio(const char *caller, double theta_max, double rmin, bool have_atoms)
  {
    namespace lb = wetdem::liquid_bridge;
    if (migration_)
      return lb::largest_rupture_ratio_split(
          theta_max, wetdem_liggghts::LiquidFilms::pendular_content(), is_wall_);
    if (!volume_fixed_) return lb::largest_rupture_ratio_split(theta_max, content_, is_wall_);
    if (!have_atoms) {
      char msg[512];
      snprintf(msg, sizeof msg,
               "%s: volume_fixed on needs the particles to exist before the first run "
               "(the neighbour range is D_rupt relative to the smallest radius)",
               caller);
      error->all(FLERR, msg);
    }
    return lb::largest_rupture_ratio_fixed(theta_max, volume_, rmin, is_wall_);
  }

  // interaction range: (cdf - 1) * (r_i + r_j) >= D_rupt for pairs, (cdf - 1) * r_i for walls,
  // with a 10 % margin so that rupture is always seen inside the range; registered with the
  // neighbour lists and reported
  void set_interaction_range(const char *caller, double theta_max, double rmin, bool have_atoms)
  {
    const double need = largest_rupture_ratio(caller, theta_max, rmin, have_atoms);
    range_factor_ = off_ ? 1.0 : 1.0 + 1.1 * need;
    // a wall's range is registered apart (cmake/patches/0004): the sphere-plane rupture
    // distance, ~0.43 r, would otherwise widen every particle-pair neighbour list
    if (is_wall_) neighbor->register_wall_contact_dist_factor(range_factor_);
    else neighbor->register_contact_dist_factor(range_factor_);

    if (comm->me == 0) {
      char msg[512];
      snprintf(msg, sizeof msg,
               "%s (%s): gamma %g N/m, mu %g Pa s, d_min %g m, %s; contact distance "
               "factor %.4f (largest D_rupt/%s = %.4f)\n",
               caller, is_wall_ ? "wall" : "pair", gamma_, mu_, dmin_,
               volume_fixed_ ? "fixed bridge volume"
               : migration_  ? "liquid migration (Shi & McCarthy takes from the films)"
                             : "Shi & McCarthy volume split",
               range_factor_, is_wall_ ? "r_i" : "(r_i + r_j)", need);
      if (screen) fputs(msg, screen);
      if (logfile) fputs(msg, logfile);
    }
  }

  // the per-particle bridge counts: liquidBridgeCount (created with the pair style) and
  // liquidBridgeCountLast, the count of the previous force evaluation, sent to ghost atoms: n
  // of the implicit force. The latter is created here (init, atoms read) so that a restart file
  // restores it: the first step after read_restart then uses the n it would have used without
  // the restart
  void connect_bridge_counts(const char *caller)
  {
    count_ = static_cast<FixPropertyAtom *>(modify->find_fix_property(
        "liquidBridgeCount", "property/atom", "scalar", 0, 0, caller, false));
    if (!is_wall_ && !modify->find_fix_property("liquidBridgeCountLast", "property/atom", "scalar",
                                                0, 0, caller, false)) {
      const char *args[9] = {"liquidBridgeCountLast",
                             "all",
                             "property/atom",
                             "liquidBridgeCountLast",
                             "scalar",
                             "yes",
                             "yes",
                             "no",
                             "0."};
      modify->add_fix(9, const_cast<char **>(args));
    }
    last_ = static_cast<FixPropertyAtom *>(modify->find_fix_property(
        "liquidBridgeCountLast", "property/atom", "scalar", 0, 0, caller, false));
  }

  bigint step_now() const { return is_wall_ ? update->ntimestep : pass_step_; }

  bool stale(const double *h) const { return step_now() - static_cast<bigint>(h[H_STEP]) > 1; }

  void break_bridge(double *h) const
  {
    for (int k = 0; k < H_N; ++k) h[k] = 0.0;
  }

  // the static film's bridge volume (volume rule)
  double static_volume(double radi, double radj, bool wall) const
  {
    if (volume_fixed_) return volume_;
    if (wall) return wetdem::liquid_bridge::shi_mccarthy_wall_volume(radi, content_);
    return wetdem::liquid_bridge::shi_mccarthy_pair_volume(radi, radj, content_);
  }

  void form_bridge(double *h, double V, double radi, double radj, bool wall, int itype, int jtype,
                   double meff)
  {
    break_bridge(h);
    const TypePair &c = coeff_[itype * (ntypes_ + 1) + jtype];
    const double D = wetdem::liquid_bridge::rupture_distance(c.theta, V);
    const double range = (range_factor_ - 1.0) * (wall ? radi : radi + radj);
    if (D > range) {
      char msg[400];
      snprintf(
          msg, sizeof msg,
          "cohesion liquid_bridge: a new bridge has rupture distance %g m beyond the "
          "interaction range %g m set at the start of the run (particle radius %g m smaller than any "
          "present then?); rupture would not be seen",
          D, range, radi);
      error->one(FLERR, msg);
    }
    h[H_STATE] = 1.0;
    h[H_VOLUME] = V;
    h[H_DRUPT] = D;
    h[H_GAP] = -1.0;
    h[H_INVM] = meff > 0.0 ? 1.0 / meff : 0.0;
  }

  template<class Data>
  __attribute__((always_inline)) inline void apply(Data &data, double *h, double radi, double radj,
                                                   double d, double vn, double enx, double eny,
                                                   double enz, ForceData &i_forces,
                                                   ForceData &j_forces)
  {
    const bool wall = data.is_wall;
    // the kernel's sphere 1 is the smaller; r2 = 0: a plane
    const wetdem::liquid_bridge::BridgeRadii radii =
        wetdem::liquid_bridge::bridge_radii(radi, radj, wall);
    const double r1 = radii.r1, r2 = radii.r2;
    const int ti =
        table_index_.empty() ? -1 : table_index_[data.itype * (ntypes_ + 1) + data.jtype];
    double f_static, rho2, inv2R;
    if (ti >= 0 && tables_[ti].r1 == r1 && tables_[ti].r2 == r2) {
      // the per-type-pair table of this pair of radii (built at setup)
      inv2R = table_inv2R_[ti];
      if (d == h[H_GAP]) {
        // same gap as last step (a bridge in contact): same geometry, nothing to look up
        f_static = h[H_FSTATIC];
        rho2 = h[H_RHO2];
      } else {
        wetdem::liquid_bridge::table_lookup(tables_[ti], d, f_static, rho2);
        h[H_FSTATIC] = f_static;
        h[H_RHO2] = rho2;
        h[H_GAP] = d;
      }
    } else {
      const TypePair &c = coeff_[data.itype * (ntypes_ + 1) + data.jtype];
      wetdem::liquid_bridge::BridgeParams p;
      p.r1 = r1;
      p.r2 = r2;
      p.k2 = radii.k2;  // sphere-plane limit k2 = 0
      set_liquid(p, c);
      inv2R = wetdem::liquid_bridge::half_inverse_reduced_radius(p.r1, p.k2);
      if (d == h[H_GAP]) {
        f_static = h[H_FSTATIC];
        rho2 = h[H_RHO2];
      } else {
        wetdem::liquid_bridge::WarmStart w = {h[H_BETA], h[H_SLOPE], -1.0, 0.0};
        const wetdem::liquid_bridge::BridgeState s =
            wetdem::liquid_bridge::solve_bridge(p, d, h[H_VOLUME], h[H_DRUPT], w);
        f_static = s.F_static;
        rho2 = s.geo.y_star;
        h[H_BETA] = w.beta1;
        h[H_SLOPE] = w.slope;
        h[H_FSTATIC] = f_static;
        h[H_RHO2] = rho2;
        h[H_GAP] = d;
      }
    }
    // implicit viscous force: compliance = n dt / m*, n = larger previous bridge count of i and j
    const double *last = last_ ? last_->vector_atom : NULL;
    const double compliance = wetdem::liquid_bridge::implicit_compliance(
        last ? last[data.i] : 1.0, last && !wall ? last[data.j] : 0.0,
        is_wall_ ? update->dt : pass_dt_, h[H_INVM]);
    const double f_viscous =
        wetdem::liquid_bridge::viscous_force_implicit(mu_, dmin_, inv2R, rho2, d, vn, compliance);
    h[H_FVISC] = f_viscous;
    h[H_STEP] = static_cast<double>(step_now());
    if (data.contact_flags) *data.contact_flags |= CONTACT_COHESION_MODEL;

    // attractive positive: the force on i points from i towards j, i.e. along -en
    const double f = (f_static + f_viscous) * (wall ? data.area_ratio : 1.0);
    i_forces.delta_F[0] -= f * enx;
    i_forces.delta_F[1] -= f * eny;
    i_forces.delta_F[2] -= f * enz;
    if (!wall) {
      j_forces.delta_F[0] += f * enx;
      j_forces.delta_F[1] += f * eny;
      j_forces.delta_F[2] += f * enz;
    }
    if (count_ && data.computeflag) {
      double *cnt = count_->vector_atom;
      cnt[data.i] += 1.0;
      if (!wall && (pass_count_all_j_ || data.j < pass_nlocal_)) cnt[data.j] += 1.0;
    }
    if (films_.counting() && data.computeflag)
      films_.count_in_bridges(data.i, data.j, wall, h[H_VOLUME]);
  }

  // Per-type-pair force tables (kernel BridgeTable) for atom types whose particles all have one
  // radius at setup: F_static(d) and rho2(d) then need no solve per contact. A bridge uses the
  // table only if its radii are exactly the table's; others (polydisperse types, particles
  // inserted later with another radius) are solved. Tables that fail the kernel's self-check
  // (kinked F(d), large bridges near theta = 90 deg) are not used.
  void build_tables(const char *caller, bool have_atoms)
  {
    tables_.clear();
    table_inv2R_.clear();
    table_index_.assign((ntypes_ + 1) * (ntypes_ + 1), -1);
    if (off_ || !have_atoms || migration_) return;  // migration: a volume per bridge
    std::vector<double> rmin(ntypes_ + 1, 1e300), rmax(ntypes_ + 1, -1e300), gmin(ntypes_ + 1),
        gmax(ntypes_ + 1);
    for (int k = 0; k < atom->nlocal; ++k) {
      const int t = atom->type[k];
      rmin[t] = std::min(rmin[t], atom->radius[k]);
      rmax[t] = std::max(rmax[t], atom->radius[k]);
    }
    for (int t = 0; t <= ntypes_; ++t) rmax[t] = -rmax[t];
    MPI_Allreduce(rmin.data(), gmin.data(), ntypes_ + 1, MPI_DOUBLE, MPI_MIN, world);
    MPI_Allreduce(rmax.data(), gmax.data(), ntypes_ + 1, MPI_DOUBLE, MPI_MIN, world);
    int n_built = 0, n_rej = 0;
    for (int i = 1; i <= ntypes_; ++i) {
      const bool ui = gmin[i] < 1e299 && gmin[i] == -gmax[i];
      if (!ui) continue;
      for (int j = is_wall_ ? 1 : i; j <= ntypes_; ++j) {
        const bool uj = is_wall_ || (gmin[j] < 1e299 && gmin[j] == -gmax[j]);
        if (!uj) continue;
        const TypePair &c = coeff_[i * (ntypes_ + 1) + j];
        namespace lb = wetdem::liquid_bridge;
        const lb::BridgeRadii radii = lb::bridge_radii(gmin[i], gmin[j], is_wall_);
        lb::BridgeParams p;
        p.r1 = radii.r1;
        p.r2 = radii.r2;
        p.k2 = radii.k2;
        const double V = volume_fixed_ ? volume_
                         : is_wall_    ? lb::shi_mccarthy_wall_volume(gmin[i], content_)
                                       : lb::shi_mccarthy_pair_volume(gmin[i], gmin[j], content_);
        set_liquid(p, c);
        tables_.push_back(wetdem::liquid_bridge::BridgeTable());
        if (!wetdem::liquid_bridge::build_table(
                p, V, wetdem::liquid_bridge::rupture_distance(c.theta, V), tables_.back())) {
          tables_.pop_back();
          ++n_rej;
          continue;
        }
        const int idx = static_cast<int>(tables_.size()) - 1;
        table_inv2R_.push_back(wetdem::liquid_bridge::half_inverse_reduced_radius(
            tables_.back().r1, tables_.back().r2 > 0.0 ? 1.0 / tables_.back().r2 : 0.0));
        table_index_[i * (ntypes_ + 1) + j] = idx;
        if (!is_wall_) table_index_[j * (ntypes_ + 1) + i] = idx;
        ++n_built;
      }
    }
    if (comm->me == 0) {
      char msg[300];
      snprintf(msg, sizeof msg,
               "%s (%s): %d per-type-pair force tables (%d rejected by their self-check); "
               "other pairs are solved every step\n",
               caller, is_wall_ ? "wall" : "pair", n_built, n_rej);
      if (screen) fputs(msg, screen);
      if (logfile) fputs(msg, logfile);
    }
  }

  // The viscous term is a dashpot of at most c = 6 pi mu R*^2 / d_min (at d <= d_min). It is
  // integrated implicitly (stable at any dt); c dt/m* measures how far the force departs from the
  // explicit Eq. (4) (relative n c dt/m*). Reported for the type pairs (and the wall) present.
  void report_viscous_stability(const char *caller, bool have_atoms)
  {
    if (off_ || mu_ == 0.0 || !have_atoms) return;
    std::vector<double> rmin(ntypes_ + 1, 1e300), mmin(ntypes_ + 1, 1e300), rg(ntypes_ + 1),
        mg(ntypes_ + 1);
    for (int k = 0; k < atom->nlocal; ++k) {
      const int t = atom->type[k];
      rmin[t] = std::min(rmin[t], atom->radius[k]);
      mmin[t] = std::min(mmin[t], atom->rmass ? atom->rmass[k] : atom->mass[t]);
    }
    MPI_Allreduce(rmin.data(), rg.data(), ntypes_ + 1, MPI_DOUBLE, MPI_MIN, world);
    MPI_Allreduce(mmin.data(), mg.data(), ntypes_ + 1, MPI_DOUBLE, MPI_MIN, world);
    const double dt = update->dt;
    double worst = 0.0;
    int wi = 0, wj = 0;
    for (int i = 1; i <= ntypes_; ++i) {
      if (rg[i] > 1e299) continue;
      for (int j = i; j <= ntypes_; ++j) {
        if (rg[j] > 1e299) continue;
        namespace geo = wetdem::geometry;
        const double Rstar = is_wall_ ? rg[i] : geo::pair_effective_radius(rg[i], rg[j]);
        const double ms = is_wall_ ? mg[i] : geo::pair_effective_mass(mg[i], mg[j]);
        const double x = wetdem::liquid_bridge::dashpot_number(
            wetdem::liquid_bridge::lubrication_dashpot(mu_, Rstar, dmin_), dt, ms);
        if (x > worst) {
          worst = x;
          wi = i;
          wj = is_wall_ ? 0 : j;
        }
        if (is_wall_) break;
      }
    }
    if (comm->me != 0) return;
    char msg[600];
    snprintf(msg, sizeof msg,
             "%s viscous term: dashpot c = 6 pi mu R*^2/d_min gives c*dt/m* = %.3g "
             "(types %d-%d%s); implicit, stable at any dt\n",
             caller, worst, wi, wj, is_wall_ ? " = wall" : "");
    if (screen) fputs(msg, screen);
    if (logfile) fputs(msg, logfile);
  }

  bool is_wall_;
  bool volume_fixed_;
  int ntypes_;
  int h0_;
  double gamma_, mu_, dmin_, content_, volume_;
  double range_factor_;
  std::vector<TypePair> coeff_;
  std::vector<wetdem::liquid_bridge::BridgeTable> tables_;
  std::vector<int> table_index_;  // (ntypes+1)^2 -> index into tables_, -1: solve
  bigint pass_step_;              // values of the current pair pass (beginPass)
  bool pass_count_all_j_;
  int pass_nlocal_;
  double pass_dt_;
  std::vector<double> table_inv2R_;  // per table: (r1 + r2) / (2 r1 r2) of its radii [1/m]
  FixPropertyAtom *count_;
  FixPropertyAtom *last_;  // liquidBridgeCountLast: counts of the previous evaluation
  int counted_passes_;     // passes counted by this process (0, 1, 2 = 2 or more)
  bool off_;
  bool migration_;  // liquid_migration on
  // with migration: the particle films (detail/liquid_films.h)
  wetdem_liggghts::LiquidFilms films_;
};

}  // namespace ContactModels
}  // namespace LIGGGHTS

#endif
