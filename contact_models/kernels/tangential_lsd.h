// Tangential element of the four-equation linear spring-dashpot model (Gao et al. 2011, §2.1, element 2):
//
//   xi  <- R(xi) + v_t dt                 spring displacement [m], R = turn into the current
//                                         contact plane keeping |xi| (lsd_common.h)
//   F_t  = -k_t xi - gamma_t v_t          [N], force on i; v_t [m/s] tangential relative
//                                         velocity of the contact points (i relative to j)
//   |F_t| <= mu_s |F_n|                   Coulomb slider; on sliding F_t is scaled to the cap
//                                         and xi reset so that -k_t xi - gamma_t v_t = F_t.
//
// Defaults (docs/contact-model-lsd.md):
//   k_t = (2/7) k_n: the tangential oscillation of a sticking contact between solid spheres has
//       effective mass m_t = (2/7) m*, so k_t/m_t = k_n/m* and both periods are equal
//       (Schaefer, Dippel & Wolf 1996, J. Phys. I France 6:5; Luding 2008, Granular Matter 10:235).
//   gamma_t = 2 zeta_t sqrt(k_t m_t), zeta_t = zeta_n of the normal element, i.e. the same damping
//       ratio (and the same per-period decay) as the normal oscillator.
#ifndef WETDEM_KERNELS_TANGENTIAL_LSD_H
#define WETDEM_KERNELS_TANGENTIAL_LSD_H

#include <cmath>
#include "kernels/contact_geometry.h"
#include "kernels/lsd_common.h"

namespace wetdem {

// Coefficients of one type pair, mapped once at setup.
struct TangentialLSD {
  double kt = 0.0;               // spring stiffness k_t [N/m]
  double inv_kt = 0.0;           // 1 / k_t [m/N]
  double mu = 0.0;               // sliding friction mu_s [-]; 0 switches the element off
  double gamma_per_sqrtm = 0.0;  // gamma_t = gamma_per_sqrtm * sqrt(m*)  [sqrt(kg)/s]

  // kt [N/m] > 0, mu >= 0, zeta_t >= 0 (damping ratio of the sticking tangential oscillator).
  static TangentialLSD make(double kt, double mu, double zeta_t)
  {
    TangentialLSD c;
    c.kt = kt;
    c.inv_kt = 1.0 / kt;
    c.mu = mu;
    c.gamma_per_sqrtm = 2.0 * zeta_t * std::sqrt(kt * geometry::kTangentialMassFactor);
    return c;
  }

  bool active() const { return mu > 0.0; }
  bool damped() const { return gamma_per_sqrtm > 0.0; }

  // Damping coefficient gamma_t [kg/s] for a contact of effective mass meff [kg].
  double gamma(double meff) const { return gamma_per_sqrtm * std::sqrt(meff); }

  // One step. xi: history (updated in place), n: unit normal (j -> i), vt: tangential relative
  // velocity (in the contact plane), Fn: normal force [N] whose magnitude sets the cap.
  // F: tangential force on i [N]. Returns true while sliding. The arrays must not overlap.
  // An element that is off (mu_s = 0) gives F = 0 and leaves xi as it is.
  WETDEM_HOT_INLINE bool step(double *__restrict xi, const double *__restrict n,
                              const double *__restrict vt, double Fn, double gamma_t, double dt,
                              double *__restrict F) const
  {
    if (!active()) {
      F[0] = F[1] = F[2] = 0.0;
      return false;
    }
    return step_active(xi, n, vt, Fn, gamma_t, dt, F);
  }

  // step() of an element known to be on (the adapter's pass, which tests mu_s once).
  WETDEM_HOT_INLINE bool step_active(double *__restrict xi, const double *__restrict n,
                                     const double *__restrict vt, double Fn, double gamma_t,
                                     double dt, double *__restrict F) const
  {
    lsd::rotate_into_plane(xi, n);
    return lsd::spring_dashpot_slider3(xi, vt, kt, inv_kt, gamma_t, mu * std::fabs(Fn), dt, F);
  }
};

}  // namespace wetdem

#endif
