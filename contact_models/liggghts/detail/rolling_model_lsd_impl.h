// Thin LIGGGHTS adapter of wetdem::RollingLSD (kernels/rolling_lsd.h): rolling torque about a
// tangential axis and twisting torque about the normal (Gao et al. 2011, Eq. 3).
//   pair_style gran ... rolling_friction lsd ...      fix wall/gran ... rolling_friction lsd ...
// Properties (fix property/global ... peratomtypepair):
//   coefficientRollingFriction         mu_r >= 0, required; cap mu_r R* |F_n|; 0 = rolling off
//   coefficientTwistingFriction        mu_tw >= 0, optional, default mu_r (the paper uses one
//                                      rolling-friction coefficient for both); 0 = twisting off
//   coeffRollingStiffness              c_r > 0, optional, default 2.25: k_r = c_r mu_r^2 R*^2 kn
//                                      (Ai et al. 2011; same meaning as LIGGGHTS' epsd3)
//   coeffTwistingStiffness             c_tw > 0, optional, default 2.25: k_tw = c_tw mu_tw^2 R*^2 kn
//   coefficientRollingViscousDamping   zeta_r >= 0, optional, default zeta_n(e)
//   coefficientTwistingViscousDamping  zeta_tw >= 0, optional, default zeta_n(e)
//   kn                                 [N/m], required (the normal stiffness of model lsd)
// History per contact: theta_r (3, flip sign for the j-i view), theta_tw, the step of the last
// evaluation (a contact absent at the previous step starts relaxed), and R*, sqrt(J), 1/R*^2,
// which are fixed for a contact and computed once when it forms (particle sizes and masses are taken
// constant during a contact).
// When the tangential element is lsd as well (the usual case), the tangential adapter evaluates
// both elements in one pass (one coefficient lookup, one contact-age check on lsd_xi_step, one
// torque update; tangential_model_lsd_impl.h) and this adapter does nothing per contact;
// lsd_roll_step then stays 0.
// A wall does not rotate in these two elements (omega_wall = 0): LIGGGHTS passes the wall's
// translational velocity at the contact point only (it enters F_t through the surface model).
#ifndef WETDEM_ROLLING_MODEL_LSD_IMPL_H
#define WETDEM_ROLLING_MODEL_LSD_IMPL_H

#include <cmath>
#include <vector>
#include "contact_models.h"
#include "rolling_model_base.h"
#include "update.h"
#include "force.h"
#include "kernels/normal_lsd.h"
#include "kernels/rolling_lsd.h"
#include "detail/lsd_properties.h"
#include "detail/rolling_lsd_coefficients.h"

namespace LIGGGHTS {
namespace ContactModels {

template<>
class RollingModel<ROLLING_LSD> : public RollingModelBase
{
public:
  RollingModel(LAMMPS *lmp, IContactHistorySetup *hsetup, class ContactModelBase *c)
    : RollingModelBase(lmp, hsetup, c), ntypes_(0), cmodel_(c), fused_(false)
  {
    history_offset_ = hsetup->add_history_value("lsd_roll_x", "1");
    hsetup->add_history_value("lsd_roll_y", "1");
    hsetup->add_history_value("lsd_roll_z", "1");
    hsetup->add_history_value("lsd_twist", "0");     // (w_i - w_j).n is symmetric in i, j
    hsetup->add_history_value("lsd_roll_step", "0");
    hsetup->add_history_value("lsd_roll_reff", "0");    // R*, fixed for a contact
    hsetup->add_history_value("lsd_roll_sqrtj", "0");   // sqrt(J), fixed for a contact
    hsetup->add_history_value("lsd_roll_invr2", "0");   // 1/R*^2, fixed for a contact
    if (c) c->add_history_offset(wetdem_liggghts::kRollingLsdHistory, history_offset_);
  }

  void registerSettings(Settings &) {}
  inline void postSettings(IContactHistorySetup *, ContactModelBase *) {}

  void connectToProperties(PropertyRegistry &registry)
  {
    ntypes_ = registry.max_type();
    coeff_ = wetdem_liggghts::read_rolling_lsd_coefficients(lmp, registry);
    // all models exist now: with tangential lsd, that adapter evaluates this element
    fused_ = cmodel_ && cmodel_->get_history_offset(wetdem_liggghts::kTangentialLsdHistory) >= 0;
  }

  __attribute__((always_inline)) inline void surfacesIntersect(SurfacesIntersectData &sidata,
                                                             ForceData &i_forces, ForceData &j_forces)
  {
    if (fused_) return;                           // done by tangential lsd in the same pass
    const wetdem::RollingLSD &m = coeff_[sidata.itype * (ntypes_ + 1) + sidata.jtype];
    if (!m.active()) return;                      // mu_r = mu_tw = 0: no cost
    if (sidata.contact_flags)
      *sidata.contact_flags |= CONTACT_ROLLING_MODEL;

    double *const hist = &sidata.contact_history[history_offset_];
    const bool update_history = sidata.computeflag && sidata.shearupdate;
    const double now = static_cast<double>(update->ntimestep);
    double th[3] = {hist[0], hist[1], hist[2]};
    double tw = hist[3];
    double Reff = hist[5], sqrtJ = hist[6], invR2 = hist[7];
    const bool fresh = !wetdem::lsd::contact_continues(hist[4], now);
    if (fresh) {
      // a new contact: relaxed springs; R* and sqrt(J) computed once for its lifetime
      th[0] = th[1] = th[2] = tw = 0.0;
      wetdem_liggghts::rolling_contact_constants(sidata, m.damped(), Reff, sqrtJ, invR2);
    }

    const double *wi = sidata.omega_i;
    double w[3];
    if (sidata.is_wall) {
      w[0] = wi[0]; w[1] = wi[1]; w[2] = wi[2];
    } else {
      const double *wj = sidata.omega_j;
      w[0] = wi[0] - wj[0]; w[1] = wi[1] - wj[1]; w[2] = wi[2] - wj[2];
    }

    double M[3];
    m.step(th, tw, sidata.en, w, Reff, invR2, sqrtJ, sidata.Fn, update->dt, M);

    if (update_history) {
      hist[0] = th[0];
      hist[1] = th[1];
      hist[2] = th[2];
      hist[3] = tw;
      hist[4] = wetdem::lsd::contact_stamp(now);
      if (fresh) {
        hist[5] = Reff;
        hist[6] = sqrtJ;
        hist[7] = invR2;
      }
    }

    for (int d = 0; d < 3; ++d) {
      i_forces.delta_torque[d] += M[d];
      j_forces.delta_torque[d] -= M[d];
    }
  }

  inline void surfacesClose(SurfacesCloseData &scdata, ForceData &, ForceData &)
  {
    if (scdata.contact_flags)
      *scdata.contact_flags &= ~CONTACT_ROLLING_MODEL;
    if (!scdata.contact_history) return;
    double *const hist = &scdata.contact_history[history_offset_];
    hist[0] = hist[1] = hist[2] = hist[3] = 0.0;
  }

  inline void beginPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
  inline void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {}

private:
  int history_offset_;
  int ntypes_;
  ContactModelBase *cmodel_;
  bool fused_;                              // tangential lsd evaluates this element
  std::vector<wetdem::RollingLSD> coeff_;   // (ntypes+1)^2, indexed [itype][jtype]
};

}  // namespace ContactModels
}  // namespace LIGGGHTS

#endif
