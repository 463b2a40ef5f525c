// Thin LIGGGHTS adapter of wetdem::TangentialLSD (kernels/tangential_lsd.h):
//   pair_style gran ... tangential lsd ...      fix wall/gran ... tangential lsd ...
// Properties (fix property/global ... peratomtypepair):
//   coefficientFriction                  mu_s >= 0, required; 0 switches the element off
//   kt                                   k_t [N/m] > 0, optional; default (2/7) kn
//   coefficientTangentialViscousDamping  zeta_t >= 0, optional; default zeta_n from
//                                        coefficientRestitution (same damping ratio as normal)
// History per contact: the spring xi (3 values, flip sign for the j-i view); the step at which
// the contact was last evaluated, so that a contact that broke and re-formed between two
// neighbour-list builds starts from a relaxed spring (LIGGGHTS only zeroes histories at
// re-neighbouring, or in surfacesClose when a contact_distance_factor > 1 is set); and gamma_t,
// which depends on the contact's m* only and is computed once when the contact forms (saves a
// sqrt per contact and step; particle masses are taken constant during a contact); and gamma_n,
// which the normal lsd adapter keeps here in the same way (normal_model_lsd_impl.h).
// With rolling_friction lsd in the same pair style / wall, this adapter evaluates the rolling and
// twisting elements too (rolling_model_lsd_impl.h; same kernels, same history values), in one
// pass: one coefficient lookup, one contact-age check (lsd_xi_step covers both elements) and one
// update of each torque. The per-contact results are those of the two separate adapters.
#ifndef WETDEM_TANGENTIAL_MODEL_LSD_IMPL_H
#define WETDEM_TANGENTIAL_MODEL_LSD_IMPL_H

#include <cmath>
#include <vector>
#include "contact_models.h"
#include "tangential_model_base.h"
#include "update.h"
#include "force.h"
#include "kernels/normal_lsd.h"
#include "kernels/tangential_lsd.h"
#include "kernels/rolling_lsd.h"
#include "detail/lsd_properties.h"
#include "detail/rolling_lsd_coefficients.h"

namespace LIGGGHTS {
namespace ContactModels {

template<>
class TangentialModel<TANGENTIAL_LSD> : public TangentialModelBase
{
public:
  TangentialModel(LAMMPS *lmp, IContactHistorySetup *hsetup, class ContactModelBase *c)
    : TangentialModelBase(lmp, hsetup, c), ntypes_(0), cmodel_(c), roll_offset_(-1)
  {
    history_offset_ = hsetup->add_history_value("lsd_xi_x", "1");
    hsetup->add_history_value("lsd_xi_y", "1");
    hsetup->add_history_value("lsd_xi_z", "1");
    hsetup->add_history_value("lsd_xi_step", "0");
    hsetup->add_history_value("lsd_gammat", "0");
    hsetup->add_history_value("lsd_gamman", "0");   // written and read by model lsd
    // (the order above is the layout of detail/lsd_history_layout.h)
    if (c) c->add_history_offset(wetdem_liggghts::kTangentialLsdHistory, history_offset_);
  }

  void registerSettings(Settings &) {}
  inline void postSettings(IContactHistorySetup *, ContactModelBase *) {}

  void connectToProperties(PropertyRegistry &registry)
  {
    using namespace wetdem_liggghts;
    static const char *caller = "tangential lsd";
    ntypes_ = registry.max_type();

    PairTable mu = read_pair_property(registry, "coefficientFriction", caller);
    check_range(lmp, mu, "coefficientFriction", caller, AtLeastZero);

    PairTable kt;
    if (has_pair_property(lmp, "kt", caller)) {
      kt = read_pair_property(registry, "kt", caller);
      check_range(lmp, kt, "kt", caller, GreaterZero);
    } else {
      // default k_t = 2/7 k_n: equal normal and tangential periods (kernels/tangential_lsd.h)
      kt = read_pair_property(registry, "kn", "tangential lsd (default kt = 2/7 kn)");
      check_range(lmp, kt, "kn", caller, GreaterZero);
      for (double &x : kt.v) x *= 2.0 / 7.0;
    }

    PairTable zeta;
    if (has_pair_property(lmp, "coefficientTangentialViscousDamping", caller)) {
      zeta = read_pair_property(registry, "coefficientTangentialViscousDamping", caller);
      check_range(lmp, zeta, "coefficientTangentialViscousDamping", caller, AtLeastZero);
    } else {
      zeta = read_pair_property(registry, "coefficientRestitution",
                                "tangential lsd (default damping ratio from the restitution)");
      check_range(lmp, zeta, "coefficientRestitution", caller, RestitutionRange);
      for (double &x : zeta.v) x = wetdem::damping_ratio_from_restitution(x);
    }

    coeff_.assign((ntypes_ + 1) * (ntypes_ + 1), wetdem::TangentialLSD());
    for (int i = 1; i <= ntypes_; ++i)
      for (int j = 1; j <= ntypes_; ++j)
        coeff_[i * (ntypes_ + 1) + j] =
            wetdem::TangentialLSD::make(kt(i, j) / force->nktv2p, mu(i, j), zeta(i, j));

    if (force->cg_active())
      error->cg(FLERR, "tangential lsd");

    // rolling_friction lsd (constructed after this model) registered its history: evaluate it here
    roll_offset_ = cmodel_ ? cmodel_->get_history_offset(wetdem_liggghts::kRollingLsdHistory) : -1;
    if (roll_offset_ >= 0)
      roll_coeff_ = wetdem_liggghts::read_rolling_lsd_coefficients(lmp, registry);
  }

  __attribute__((always_inline)) inline void surfacesIntersect(const SurfacesIntersectData &sidata,
                                                             ForceData &i_forces, ForceData &j_forces)
  {
    if (roll_offset_ >= 0) {
      with_rolling(sidata, i_forces, j_forces);
      return;
    }
    const wetdem::TangentialLSD &m = coeff_[sidata.itype * (ntypes_ + 1) + sidata.jtype];
    if (!m.active()) return;                       // mu_s = 0: frictionless, no cost
    if (sidata.contact_flags)
      *sidata.contact_flags |= CONTACT_TANGENTIAL_MODEL;

    double *const hist = &sidata.contact_history[history_offset_];
    const bool update_history = sidata.computeflag && sidata.shearupdate;
    const double now = static_cast<double>(update->ntimestep);
    double xi[3] = {hist[0], hist[1], hist[2]};
    double gammat = hist[4];
    const bool fresh = !wetdem::lsd::contact_continues(hist[3], now);
    if (fresh) {
      xi[0] = xi[1] = xi[2] = 0.0;
      gammat = m.damped() ? m.gamma(sidata.meff) : 0.0;
    }

    const double vt[3] = {sidata.vtr1, sidata.vtr2, sidata.vtr3};
    double Ft[3];
    m.step(xi, sidata.en, vt, sidata.Fn, gammat, update->dt, Ft);

    if (update_history) {
      hist[0] = xi[0];
      hist[1] = xi[1];
      hist[2] = xi[2];
      hist[3] = wetdem::lsd::contact_stamp(now);
      if (fresh) hist[4] = gammat;
    }

    // torque of F_t about each centre: contact point of i at -cri n, of j at +crj n
    double nxF[3];
    wetdem::lsd::cross3(sidata.en, Ft, nxF);
    if (sidata.is_wall) {
      const double a = sidata.area_ratio;
      for (int d = 0; d < 3; ++d) {
        i_forces.delta_F[d] += Ft[d] * a;
        i_forces.delta_torque[d] -= sidata.cri * nxF[d] * a;
      }
    } else {
      for (int d = 0; d < 3; ++d) {
        i_forces.delta_F[d] += Ft[d];
        j_forces.delta_F[d] -= Ft[d];
        i_forces.delta_torque[d] -= sidata.cri * nxF[d];
        j_forces.delta_torque[d] -= sidata.crj * nxF[d];
      }
    }
  }

  inline void surfacesClose(SurfacesCloseData &scdata, ForceData &, ForceData &)
  {
    if (scdata.contact_flags)
      *scdata.contact_flags &= ~CONTACT_TANGENTIAL_MODEL;
    if (!scdata.contact_history) return;
    double *const hist = &scdata.contact_history[history_offset_];
    hist[0] = hist[1] = hist[2] = 0.0;
  }

  inline void beginPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
  inline void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {}

private:
  // Tangential, rolling and twisting elements of one contact in one pass (see the file header).
  // Either element may be off for a type pair (mu_s = 0, or mu_r = mu_tw = 0).
  __attribute__((always_inline)) inline void with_rolling(const SurfacesIntersectData &sidata,
                                                        ForceData &i_forces, ForceData &j_forces)
  {
    const int pair = sidata.itype * (ntypes_ + 1) + sidata.jtype;
    const wetdem::TangentialLSD &mt = coeff_[pair];
    const wetdem::RollingLSD &mr = roll_coeff_[pair];
    const bool roll = mr.rolling(), twist = mr.twisting();
    if (mt.active()) {
      if (roll && twist) one_pass<true, true, true>(sidata, mt, mr, i_forces, j_forces);
      else if (roll) one_pass<true, true, false>(sidata, mt, mr, i_forces, j_forces);
      else if (twist) one_pass<true, false, true>(sidata, mt, mr, i_forces, j_forces);
      else one_pass<true, false, false>(sidata, mt, mr, i_forces, j_forces);
    } else {
      if (roll && twist) one_pass<false, true, true>(sidata, mt, mr, i_forces, j_forces);
      else if (roll) one_pass<false, true, false>(sidata, mt, mr, i_forces, j_forces);
      else if (twist) one_pass<false, false, true>(sidata, mt, mr, i_forces, j_forces);
    }
  }

  // kT: tangential element on (mu_s > 0); kRoll, kTwist: rolling (mu_r > 0), twisting
  // (mu_tw > 0) on. History values are written unconditionally, to the contact's history when
  // LIGGGHTS asks for an update and to a scratch block otherwise (no branches around the stores).
  template<bool kT, bool kRoll, bool kTwist>
  __attribute__((always_inline)) inline void one_pass(const SurfacesIntersectData &sidata,
                                                    const wetdem::TangentialLSD &mt,
                                                    const wetdem::RollingLSD &mr,
                                                    ForceData &i_forces, ForceData &j_forces)
  {
    if (sidata.contact_flags)
      *sidata.contact_flags |= (kT ? CONTACT_TANGENTIAL_MODEL : 0) |
                               (kRoll || kTwist ? CONTACT_ROLLING_MODEL : 0);

    double *const hist = sidata.contact_history;
    const bool update_history = sidata.computeflag && sidata.shearupdate;
    double scratch_t[5], scratch_r[8];
    const double *const ht = hist + history_offset_;
    const double *const hr = hist + roll_offset_;
    double *const ot = update_history ? hist + history_offset_ : scratch_t;
    double *const orr = update_history ? hist + roll_offset_ : scratch_r;
    const double now = static_cast<double>(update->ntimestep);
    const double dt = update->dt;
    const bool fresh = !wetdem::lsd::contact_continues(ht[3], now);   // both elements
    const double *const n = sidata.en;
    const bool wall = sidata.is_wall;
    ot[3] = wetdem::lsd::contact_stamp(now);

    double Ft[3] = {0.0, 0.0, 0.0};
    if (kT) {
      double xi[3] = {ht[0], ht[1], ht[2]};
      double gammat = ht[4];
      if (fresh) {
        xi[0] = xi[1] = xi[2] = 0.0;
        gammat = mt.damped() ? mt.gamma(sidata.meff) : 0.0;
      }
      const double vt[3] = {sidata.vtr1, sidata.vtr2, sidata.vtr3};
      mt.step(xi, n, vt, sidata.Fn, gammat, dt, Ft);
      ot[0] = xi[0];
      ot[1] = xi[1];
      ot[2] = xi[2];
      ot[4] = gammat;
    }

    double M[3] = {0.0, 0.0, 0.0};
    if (kRoll || kTwist) {
      double th[3] = {hr[0], hr[1], hr[2]};
      double tw = hr[3];
      double Reff = hr[5], sqrtJ = hr[6], invR2 = hr[7];
      if (fresh) {
        th[0] = th[1] = th[2] = tw = 0.0;
        wetdem_liggghts::rolling_contact_constants(sidata, mr.damped(), Reff, sqrtJ, invR2);
      }
      const double *wi = sidata.omega_i;
      double w[3];
      if (wall) {
        w[0] = wi[0]; w[1] = wi[1]; w[2] = wi[2];
      } else {
        const double *wj = sidata.omega_j;
        w[0] = wi[0] - wj[0]; w[1] = wi[1] - wj[1]; w[2] = wi[2] - wj[2];
      }
      mr.step_on<kRoll, kTwist>(th, tw, n, w, Reff, invR2, sqrtJ, sidata.Fn, dt, M);
      orr[0] = th[0];
      orr[1] = th[1];
      orr[2] = th[2];
      orr[3] = tw;
      orr[5] = Reff;
      orr[6] = sqrtJ;
      orr[7] = invR2;
    }

    // F_t on i (and -F_t on j); torques: of F_t about each centre (contact point of i at -cri n,
    // of j at +crj n) plus the rolling/twisting couple (+M on i, -M on j), added in the order of
    // the two separate adapters
    double nxF[3];
    wetdem::lsd::cross3(n, Ft, nxF);
    if (wall) {
      const double a = sidata.area_ratio;
      for (int d = 0; d < 3; ++d) {
        i_forces.delta_F[d] += Ft[d] * a;
        i_forces.delta_torque[d] = (i_forces.delta_torque[d] - sidata.cri * nxF[d] * a) + M[d];
        j_forces.delta_torque[d] -= M[d];
      }
    } else {
      for (int d = 0; d < 3; ++d) {
        i_forces.delta_F[d] += Ft[d];
        j_forces.delta_F[d] -= Ft[d];
        i_forces.delta_torque[d] = (i_forces.delta_torque[d] - sidata.cri * nxF[d]) + M[d];
        j_forces.delta_torque[d] = (j_forces.delta_torque[d] - sidata.crj * nxF[d]) - M[d];
      }
    }
  }

  int history_offset_;
  int ntypes_;
  std::vector<wetdem::TangentialLSD> coeff_;   // (ntypes+1)^2, indexed [itype][jtype]
  ContactModelBase *cmodel_;
  int roll_offset_;                            // >= 0: rolling_friction lsd evaluated here
  std::vector<wetdem::RollingLSD> roll_coeff_;   // its coefficients, same indexing
};

}  // namespace ContactModels
}  // namespace LIGGGHTS

#endif
