// The one home of the lsd model's defaults and of the mapping from the properties of one type
// pair (fix property/global ... peratomtypepair, SI units) to the coefficients of its four
// elements (kernels/normal_lsd.h, tangential_lsd.h, rolling_lsd.h), in the manner of LAMMPS'
// GRANULAR sub-models (coeffs_to_local: coefficients mapped once). Used by the LIGGGHTS
// adapters and by fix check/timestep/lsd alike, so that what is checked is what runs.
// Plain C++14, no LIGGGHTS types.
//
// Element       property (optional ones marked *)              default of an optional property
// normal        kn = k_n [N/m] > 0, coefficientRestitution e in (0, 1]
// tangential    coefficientFriction mu_s >= 0 (0 = off)
//               kt* = k_t [N/m] > 0                            kt_over_kn k_n, kt_over_kn = 2/7
//               coefficientTangentialViscousDamping* zeta_t    zeta_n(e)
// rolling       coefficientRollingFriction mu_r >= 0 (0 = off)
//               coeffRollingStiffness* c_r > 0                 2.25 (Ai et al. 2011)
//               coefficientRollingViscousDamping* zeta_r       zeta_n(e)
// twisting      coefficientTwistingFriction* mu_tw >= 0        mu_r (0 = off)
//               coeffTwistingStiffness* c_tw > 0               2.25
//               coefficientTwistingViscousDamping* zeta_tw     zeta_n(e)
// with zeta_n(e) = -ln e / sqrt(pi^2 + ln^2 e) (normal_lsd.h). Why these defaults:
// docs/contact-model-lsd.md and the headers of the element kernels.
#ifndef WETDEM_KERNELS_LSD_COEFFICIENTS_H
#define WETDEM_KERNELS_LSD_COEFFICIENTS_H

#include "kernels/contact_geometry.h"
#include "kernels/normal_lsd.h"
#include "kernels/rolling_lsd.h"
#include "kernels/tangential_lsd.h"

namespace wetdem {

// An optional property of one type pair: the user's value, or not given (then the default).
struct OptionalValue {
  bool given = false;
  double value = 0.0;
  double or_else(double dflt) const { return given ? value : dflt; }
};

// The numbers among the defaults (the rules "zeta = zeta_n(e)" and "mu_tw = mu_r" are part of
// the builders below). Production uses LsdDefaults{}; a test may change one to see who follows.
struct LsdDefaults {
  // k_t / k_n: equal normal and tangential periods of a sticking contact, because its tangential
  // mass is m_t = (2/7) m* (contact_geometry.h; Schaefer, Dippel & Wolf 1996; Luding 2008)
  double kt_over_kn = geometry::kTangentialMassFactor;
  double rolling_stiffness = 2.25;   // c_r in k_r = c_r mu_r^2 R*^2 k_n (Ai et al. 2011)
  double twisting_stiffness = 2.25;  // c_tw in k_tw = c_tw mu_tw^2 R*^2 k_n (this pack's choice)
};

// The properties of one type pair, as given (k_n, k_t already in N/m).
struct LsdPairProperties {
  double kn = 0.0;
  double e = 1.0;
  double mu_s = 0.0;
  OptionalValue kt, zeta_t;
  double mu_r = 0.0;
  OptionalValue mu_tw, c_r, c_tw, zeta_r, zeta_tw;
};

// Coefficients of the four elements of one type pair.
struct LsdPairCoefficients {
  NormalLSD normal;
  TangentialLSD tangential;  // mu_s = 0: off
  RollingLSD rolling;        // rolling (mu_r) and twisting (mu_tw) elements; 0 = off
};

inline NormalLSD normal_coefficients(const LsdPairProperties &p)
{
  return NormalLSD::from_restitution(p.kn, p.e);
}

inline TangentialLSD tangential_coefficients(const LsdPairProperties &p,
                                             const LsdDefaults &d = LsdDefaults())
{
  const double kt = p.kt.given ? p.kt.value : d.kt_over_kn * p.kn;
  const double zeta_t = p.zeta_t.given ? p.zeta_t.value : damping_ratio_from_restitution(p.e);
  return TangentialLSD::make(kt, p.mu_s, zeta_t);
}

// The rolling and the twisting element (one kernel struct, two elements).
inline RollingLSD rolling_twisting_coefficients(const LsdPairProperties &p,
                                                const LsdDefaults &d = LsdDefaults())
{
  const bool zeta_default = !p.zeta_r.given || !p.zeta_tw.given;
  const double zeta_n = zeta_default ? damping_ratio_from_restitution(p.e) : 0.0;
  // rolling
  const double c_r = p.c_r.or_else(d.rolling_stiffness);
  const double zeta_r = p.zeta_r.or_else(zeta_n);
  // twisting
  const double mu_tw = p.mu_tw.or_else(p.mu_r);
  const double c_tw = p.c_tw.or_else(d.twisting_stiffness);
  const double zeta_tw = p.zeta_tw.or_else(zeta_n);
  return RollingLSD::make(p.kn, p.mu_r, c_r, zeta_r, mu_tw, c_tw, zeta_tw);
}

inline LsdPairCoefficients lsd_pair_coefficients(const LsdPairProperties &p,
                                                 const LsdDefaults &d = LsdDefaults())
{
  return {normal_coefficients(p), tangential_coefficients(p, d),
          rolling_twisting_coefficients(p, d)};
}

}  // namespace wetdem

#endif
