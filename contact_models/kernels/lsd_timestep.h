// Critical steps of the four lsd elements of one contact (or of the worst case of a type pair),
// from the coefficients the model runs with (kernels/lsd_coefficients.h) and the contact's
// geometry (kernels/contact_geometry.h), with the bound of kernels/critical_timestep.h:
//   normal      k_n,                     gamma_n = 2 zeta_n sqrt(m* k_n),   mass m*
//   tangential  k_t,                     gamma_t(m*),                       mass m_t = (2/7) m*
//   rolling     k_r = c_r mu_r^2 R*^2 k_n,  gamma_r = A_r R* sqrt(J),       inertia (2/5) J
//   twisting    k_tw,                    gamma_tw = A_tw R* sqrt(J),        inertia (2/5) J
// Rolling and twisting use the inertia of freely spinning spheres, (2/5) J, the smallest one the
// springs can meet (a sticking tangential spring raises the rolling one to (7/5) J), so their
// bound is conservative (docs/stability.md). An element that is off has an infinite step.
// Used by fix check/timestep/lsd; plain C++14, SI units.
#ifndef WETDEM_KERNELS_LSD_TIMESTEP_H
#define WETDEM_KERNELS_LSD_TIMESTEP_H

#include <cmath>
#include "kernels/contact_geometry.h"
#include "kernels/critical_timestep.h"
#include "kernels/lsd_coefficients.h"

namespace wetdem {

struct LsdCriticalSteps {
  double normal, tangential, rolling, twisting;  // [s]; +infinity: element off
};

inline LsdCriticalSteps lsd_critical_steps(const LsdPairCoefficients &c,
                                           const geometry::ContactGeometry &g)
{
  using timestep::spring_dashpot_critical_step;
  const double inf = timestep::kInfinity;
  const double m = g.meff, R = g.Rstar, sqrtJ = std::sqrt(g.J);
  const double I = geometry::kCoupleInertiaFactor * g.J;
  const RollingLSD &r = c.rolling;
  LsdCriticalSteps s;
  s.normal = spring_dashpot_critical_step(c.normal.kn, c.normal.gamma(m), m);
  s.tangential = c.tangential.active()
                     ? spring_dashpot_critical_step(c.tangential.kt, c.tangential.gamma(m),
                                                    geometry::tangential_mass(m))
                     : inf;
  s.rolling =
      r.rolling() ? spring_dashpot_critical_step(r.kr_R2 * R * R, r.gr_RsqrtJ * R * sqrtJ, I) : inf;
  s.twisting = r.twisting()
                   ? spring_dashpot_critical_step(r.ktw_R2 * R * R, r.gtw_RsqrtJ * R * sqrtJ, I)
                   : inf;
  return s;
}

}  // namespace wetdem

#endif
