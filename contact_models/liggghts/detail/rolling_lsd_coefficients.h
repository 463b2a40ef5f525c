// Per-type-pair coefficients of the lsd rolling and twisting elements (kernels/rolling_lsd.h),
// read from fix property/global once at setup. Used by the rolling adapter and, when the
// tangential element is lsd too, by the tangential adapter, which then evaluates both elements in
// one pass (tangential_model_lsd_impl.h). Properties: see rolling_model_lsd_impl.h.
#ifndef WETDEM_ROLLING_LSD_COEFFICIENTS_H
#define WETDEM_ROLLING_LSD_COEFFICIENTS_H

#include <cmath>
#include <vector>
#include "contact_models.h"
#include "force.h"
#include "error.h"
#include "kernels/normal_lsd.h"
#include "kernels/rolling_lsd.h"
#include "detail/lsd_history_layout.h"
#include "detail/lsd_properties.h"

namespace wetdem_liggghts {


inline PairTable optional_pair_property(LAMMPS *lmp, PropertyRegistry &registry, const char *name,
                                        const char *caller, double dflt, RangeKind kind)
{
  if (!has_pair_property(lmp, name, caller)) return constant_table(registry.max_type(), dflt);
  PairTable t = read_pair_property(registry, name, caller);
  check_range(lmp, t, name, caller, kind);
  return t;
}

// Constants of one rolling/twisting contact, computed when it forms and kept in its history:
// Reff = R* [m], sqrtJ = sqrt(J) of the contact's rolling inertia (only when the element is
// damped), invR2 = 1/R*^2. A wall is the j side with infinite radius and mass.
WETDEM_HOT_INLINE void rolling_contact_constants(const LIGGGHTS::ContactModels::SurfacesIntersectData &sidata,
                                                 bool damped,
                                                 double &Reff, double &sqrtJ, double &invR2)
{
  if (sidata.is_wall) {
    Reff = sidata.radi;
    sqrtJ = damped ? std::sqrt(sidata.mi) * sidata.radi : 0.0;
  } else {
    Reff = sidata.radi * sidata.radj / (sidata.radi + sidata.radj);
    const double ai = sidata.mi * sidata.radi * sidata.radi;
    const double aj = sidata.mj * sidata.radj * sidata.radj;
    sqrtJ = damped ? std::sqrt(ai * aj / (ai + aj)) : 0.0;
  }
  invR2 = 1.0 / (Reff * Reff);
}

// Table indexed [itype * (ntypes + 1) + jtype].
inline std::vector<wetdem::RollingLSD> read_rolling_lsd_coefficients(LAMMPS *lmp,
                                                                     PropertyRegistry &registry)
{
  static const char *caller = "rolling_friction lsd";
  const int ntypes = registry.max_type();

  PairTable mu_r = read_pair_property(registry, "coefficientRollingFriction", caller);
  check_range(lmp, mu_r, "coefficientRollingFriction", caller, AtLeastZero);
  PairTable mu_tw = mu_r;
  if (has_pair_property(lmp, "coefficientTwistingFriction", caller)) {
    mu_tw = read_pair_property(registry, "coefficientTwistingFriction", caller);
    check_range(lmp, mu_tw, "coefficientTwistingFriction", caller, AtLeastZero);
  }
  PairTable c_r = optional_pair_property(lmp, registry, "coeffRollingStiffness", caller, 2.25,
                                         GreaterZero);
  PairTable c_tw = optional_pair_property(lmp, registry, "coeffTwistingStiffness", caller, 2.25,
                                          GreaterZero);

  const bool zr_given = has_pair_property(lmp, "coefficientRollingViscousDamping", caller);
  const bool ztw_given = has_pair_property(lmp, "coefficientTwistingViscousDamping", caller);
  PairTable zeta_n = constant_table(ntypes, 0.0);
  if (!zr_given || !ztw_given) {
    zeta_n = read_pair_property(registry, "coefficientRestitution",
                                "rolling_friction lsd (default damping ratio from the restitution)");
    check_range(lmp, zeta_n, "coefficientRestitution", caller, RestitutionRange);
    for (double &x : zeta_n.v) x = wetdem::damping_ratio_from_restitution(x);
  }
  PairTable zeta_r = zeta_n, zeta_tw = zeta_n;
  if (zr_given) {
    zeta_r = read_pair_property(registry, "coefficientRollingViscousDamping", caller);
    check_range(lmp, zeta_r, "coefficientRollingViscousDamping", caller, AtLeastZero);
  }
  if (ztw_given) {
    zeta_tw = read_pair_property(registry, "coefficientTwistingViscousDamping", caller);
    check_range(lmp, zeta_tw, "coefficientTwistingViscousDamping", caller, AtLeastZero);
  }

  PairTable kn = read_pair_property(registry, "kn", "rolling_friction lsd (k_r and k_tw scale with kn)");
  check_range(lmp, kn, "kn", caller, GreaterZero);

  std::vector<wetdem::RollingLSD> coeff((ntypes + 1) * (ntypes + 1), wetdem::RollingLSD());
  for (int i = 1; i <= ntypes; ++i)
    for (int j = 1; j <= ntypes; ++j)
      coeff[i * (ntypes + 1) + j] = wetdem::RollingLSD::make(
          kn(i, j) / lmp->force->nktv2p, mu_r(i, j), c_r(i, j), zeta_r(i, j),
          mu_tw(i, j), c_tw(i, j), zeta_tw(i, j));

  if (lmp->force->cg_active())
    lmp->error->cg(FLERR, caller);
  return coeff;
}

}  // namespace wetdem_liggghts

#endif
