// Thin LIGGGHTS adapter of wetdem::NormalLSD (kernels/normal_lsd.h).
// Properties (fix property/global):
//   kn                      peratomtypepair  normal stiffness k_n [N/m], > 0
//   coefficientRestitution  peratomtypepair  restitution e, 0.05 < e <= 1
// The dashpot gamma_n = 2 zeta sqrt(m* k_n) is computed when a contact forms and reused while it
// lasts (no sqrt on the force's critical path at every step; particle masses are taken constant
// during a contact, as for gamma_t). With tangential lsd it lives in that adapter's history
// block (value lsd_gamman, after lsd_gammat; "forms" is read from its stamp lsd_xi_step), so the
// history layout of the other models stays as it was; with another tangential model gamma_n is
// computed at every step.
#ifndef WETDEM_NORMAL_MODEL_LSD_IMPL_H
#define WETDEM_NORMAL_MODEL_LSD_IMPL_H

#include <vector>
#include "contact_models.h"
#include "normal_model_base.h"
#include "update.h"
#include "kernels/lsd_common.h"
#include "kernels/normal_lsd.h"
#include "detail/check_timestep_default.h"
#include "detail/lsd_history_layout.h"

namespace LIGGGHTS {
namespace ContactModels {

template<>
class NormalModel<LSD> : public NormalModelBase
{
public:
  NormalModel(LAMMPS *lmp, IContactHistorySetup *hsetup, class ContactModelBase *c)
    : NormalModelBase(lmp, hsetup, c), ntypes_(0), is_wall_(c && c->is_wall()), cmodel_(c),
      gamman_offset_(-1), stamp_offset_(-1) {}

  void registerSettings(Settings &) {}
  inline void postSettings(IContactHistorySetup *, ContactModelBase *) {}

  void connectToProperties(PropertyRegistry &registry)
  {
    // the time-step check is on by default wherever the pack's models are used (docs/stability.md)
    if (!is_wall_) wetdem_liggghts::ensure_check_timestep_lsd(lmp);
    double **kn = NULL, **e = NULL;
    registry.registerProperty("k_n", &MODEL_PARAMS::createKn);
    registry.registerProperty("coeffRest", &MODEL_PARAMS::createCoeffRest);
    registry.connect("k_n", kn, "model lsd");
    registry.connect("coeffRest", e, "model lsd");
    if (force->cg_active())
      error->cg(FLERR, "model lsd");

    // the history block of tangential lsd (constructed after this model), if present
    using namespace wetdem_liggghts;
    const int t = cmodel_ ? cmodel_->get_history_offset(kTangentialLsdHistory) : -1;
    stamp_offset_ = t >= 0 ? t + kTangentialStampSlot : -1;
    gamman_offset_ = t >= 0 ? t + kTangentialGammaNSlot : -1;

    ntypes_ = registry.max_type();
    coeff_.assign((ntypes_ + 1) * (ntypes_ + 1), wetdem::NormalLSD());
    for (int i = 1; i <= ntypes_; ++i)
      for (int j = 1; j <= ntypes_; ++j) {
        const double k = kn[i][j] / force->nktv2p;
        if (!(k > 0.0)) {
          char msg[200];
          snprintf(msg, sizeof msg, "model lsd: kn must be > 0 N/m (fix property/global kn "
                   "peratomtypepair), got %g for types %d %d", kn[i][j], i, j);
          error->all(FLERR, msg);
        }
        coeff_[i * (ntypes_ + 1) + j] = wetdem::NormalLSD::from_restitution(k, e[i][j]);
      }
  }

  inline double stressStrainExponent() { return 1.; }

  __attribute__((always_inline)) inline void surfacesIntersect(SurfacesIntersectData &sidata,
                                                             ForceData &i_forces, ForceData &j_forces)
  {
    if (sidata.contact_flags)
      *sidata.contact_flags |= CONTACT_NORMAL_MODEL;
    const wetdem::NormalLSD &m = coeff_[sidata.itype * (ntypes_ + 1) + sidata.jtype];
    double gamman;
    if (stamp_offset_ >= 0) {
      double *const hist = sidata.contact_history;
      if (wetdem::lsd::contact_continues(hist[stamp_offset_], static_cast<double>(update->ntimestep))) {
        gamman = hist[gamman_offset_];
      } else {
        gamman = m.gamma(sidata.meff);
        if (sidata.computeflag && sidata.shearupdate) hist[gamman_offset_] = gamman;
      }
    } else {
      gamman = m.gamma(sidata.meff);
    }
    const double Fn = m.force(sidata.deltan, sidata.vn, gamman);

    sidata.Fn = Fn;
    sidata.kn = m.kn;
    sidata.gamman = gamman;
    sidata.kt = 0.0;        // set by the tangential model
    sidata.gammat = 0.0;

    const double Fn_ = sidata.is_wall ? Fn * sidata.area_ratio : Fn;
    i_forces.delta_F[0] += Fn_ * sidata.en[0];
    i_forces.delta_F[1] += Fn_ * sidata.en[1];
    i_forces.delta_F[2] += Fn_ * sidata.en[2];
    if (!sidata.is_wall) {
      j_forces.delta_F[0] -= Fn_ * sidata.en[0];
      j_forces.delta_F[1] -= Fn_ * sidata.en[1];
      j_forces.delta_F[2] -= Fn_ * sidata.en[2];
    }
  }

  void surfacesClose(SurfacesCloseData &scdata, ForceData &, ForceData &)
  {
    if (scdata.contact_flags)
      *scdata.contact_flags |= CONTACT_NORMAL_MODEL;
  }

  void beginPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
  void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {}

private:
  int ntypes_;
  bool is_wall_;   // pair style (false) or fix wall/gran (true)
  ContactModelBase *cmodel_;
  int gamman_offset_;   // history: gamma_n of the contact (in tangential lsd's block)
  int stamp_offset_;    // history: contact stamp of tangential lsd; -1 = not present
  std::vector<wetdem::NormalLSD> coeff_;   // (ntypes+1)^2, indexed [itype][jtype]
};

}  // namespace ContactModels
}  // namespace LIGGGHTS

#endif
