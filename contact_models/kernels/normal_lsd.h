// Normal element of the four-equation linear spring-dashpot model (Gao et al. 2011, §2.1, element 1).
//
//   F_n = k_n * delta - gamma_n * v_n                       [N], positive = repulsive
//   gamma_n = 2 zeta sqrt(m* k_n),  zeta = -ln(e) / sqrt(pi^2 + ln^2 e)
//
// delta [m] overlap (> 0 in contact), v_n [m/s] relative normal velocity (negative while the
// surfaces approach), k_n [N/m], m* [kg] effective mass, e restitution coefficient in (0, 1].
// zeta is the damping ratio of the linear oscillator m* x'' + gamma x' + k x = 0 whose
// restitution, measured between the instants where delta = 0, is exactly e
// (e = exp(-pi zeta / sqrt(1 - zeta^2)); e.g. Schwager & Poeschel 2007, Granular Matter 9:465).
// The dashpot is therefore not clipped: near the end of a contact F_n may be slightly tensile,
// which is what makes the restitution exactly e.
#ifndef WETDEM_KERNELS_NORMAL_LSD_H
#define WETDEM_KERNELS_NORMAL_LSD_H

#include <cmath>

namespace wetdem {

// Damping ratio zeta of the linear oscillator with restitution e (0 < e <= 1).
inline double damping_ratio_from_restitution(double e)
{
  const double l = std::log(e);
  return -l / std::sqrt(M_PI * M_PI + l * l);
}

// Coefficients of one type pair, mapped once at setup.
struct NormalLSD {
  double kn = 0.0;        // spring stiffness [N/m]
  double two_zeta = 0.0;  // 2 zeta [-]; gamma_n = two_zeta * sqrt(m* kn)

  static NormalLSD from_restitution(double kn, double e)
  {
    NormalLSD m;
    m.kn = kn;
    m.two_zeta = 2.0 * damping_ratio_from_restitution(e);
    return m;
  }

  // Damping coefficient gamma_n [kg/s] for a contact of effective mass meff [kg].
  double gamma(double meff) const { return two_zeta * std::sqrt(meff * kn); }

  // Normal force magnitude along the contact normal [N].
  double force(double delta, double vn, double gamma_n) const { return kn * delta - gamma_n * vn; }
};

}  // namespace wetdem

#endif
