// Critical (largest stable) time steps of the pack's contact elements for LIGGGHTS' explicit
// integrator, as pure functions. Used by fix check/timestep/lsd (contact_models/liggghts/) and
// derived in docs/stability.md. Plain C++14, no LIGGGHTS types. SI units: s, kg, kg m^2, N/m,
// N m/rad, kg/s, N m s/rad, m, m/s, Pa s.
//
// The integrator. LIGGGHTS' fix nve/sphere is velocity Verlet: v += (h/2) F/m; x += h v;
// forces; v += (h/2) F/m. The force of a step is evaluated with the half-step velocity, so a
// contact element  m x'' = -k x - c x'  is advanced, in u_n = v_{n-1/2}, by
//     x_{n+1} = x_n + h u_{n+1},      u_{n+1} = u_n - (h/m) (k x_n + c u_n)
// (the rotational elements are the same map: the spring angle is integrated with the
// half-step angular velocity, theta += h w). Its amplification matrix has
//     trace = 2 - a^2 - b,  det = 1 - b,    a = h sqrt(k/m),  b = h c / m,
// and by the Jury (Schur-Cohn) conditions both eigenvalues lie strictly inside the unit
// circle iff  b > 0  and  a^2 + 2 b < 4,  i.e.
//     k h^2 + 2 c h < 4 m.                                                              (*)
// Without damping (b = 0) the eigenvalues stay on the unit circle for a < 2 (neutrally
// stable, energy bounded) and diverge for a > 2.  Solving (*) for h gives the critical step
//     h_crit = 4 m / (c + sqrt(c^2 + 4 k m))
//            = (2/omega_0) (sqrt(1 + zeta^2) - zeta),   omega_0 = sqrt(k/m), zeta = c/(2 sqrt(k m))
// which reduces to 2/omega_0 for an undamped spring and to 2 m / c for a pure explicit dashpot
// (c h / m < 2). The liquid bridge's viscous dashpot is not limited by (*): the adapter integrates
// it implicitly (kernels/liquid_bridge_toroidal.h, "Time integration"), stable at any step; in
// parallel with a spring it only requires k h^2/m + 2 c_n h/m <= 2, which the spring's own
// allowed fraction (0.2 of h_crit) keeps.
// The "pi/omega" criterion of DEM practice is NOT a stability bound: pi/omega_d
// (omega_d = omega_0 sqrt(1 - zeta^2)) is the contact duration, which must be resolved by many
// steps for accuracy; h_crit/t_contact = 2/pi (sqrt(1+zeta^2) - zeta) sqrt(1 - zeta^2) <= 0.64.
#ifndef WETDEM_KERNELS_CRITICAL_TIMESTEP_H
#define WETDEM_KERNELS_CRITICAL_TIMESTEP_H

#include <cmath>
#include <limits>
#include "kernels/contact_geometry.h"

namespace wetdem {
namespace timestep {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Critical step of the element m x'' = -k x - c x' under velocity Verlet, condition (*).
// k >= 0 [N/m or N m/rad], c >= 0 [kg/s or N m s/rad], m > 0 [kg or kg m^2].
// Returns +infinity when k = c = 0 (no element) and 0 when m <= 0.
inline double spring_dashpot_critical_step(double k, double c, double m)
{
  if (!(m > 0.0)) return 0.0;
  if (k <= 0.0 && c <= 0.0) return kInfinity;
  const double kk = k > 0.0 ? k : 0.0;
  const double cc = c > 0.0 ? c : 0.0;
  return 4.0 * m / (cc + std::sqrt(cc * cc + 4.0 * kk * m));
}

// The same written in the oscillator's natural frequency omega0 [rad/s] and damping ratio zeta:
// h_crit = (2/omega0)(sqrt(1 + zeta^2) - zeta), evaluated as 2/(omega0 (sqrt(1+zeta^2) + zeta)).
inline double oscillator_critical_step(double omega0, double zeta)
{
  if (!(omega0 > 0.0)) return kInfinity;
  return 2.0 / (omega0 * (std::sqrt(1.0 + zeta * zeta) + zeta));
}

// Pure dashpot c on an effective mass m: h_crit = 2 m / c [s].
inline double dashpot_critical_step(double c, double m)
{
  return spring_dashpot_critical_step(0.0, c, m);
}

// Contact duration of the linear spring-dashpot (half period of the damped oscillation),
// t_c = pi / (omega0 sqrt(1 - zeta^2)) [s]; +infinity for zeta >= 1 (no rebound).
inline double contact_duration(double k, double c, double m)
{
  if (!(k > 0.0) || !(m > 0.0)) return kInfinity;
  const double omega0 = std::sqrt(k / m);
  const double zeta = c / (2.0 * std::sqrt(k * m));
  if (zeta >= 1.0) return kInfinity;
  return kPi / (omega0 * std::sqrt(1.0 - zeta * zeta));
}

// R*, m* and the inertias of the elements: kernels/contact_geometry.h (rj, mj <= 0: a wall).
using geometry::effective_mass;
using geometry::effective_radius;
using geometry::tangential_mass;

// Neighbour-list travel: with a skin s [m] and the list rebuilt when needed, checked every
// `check_every` steps, two surfaces approaching at v_rel [m/s] must not close more than the
// skin between two checks: v_rel h check_every < s  ->  h_crit = s / (v_rel check_every).
inline double skin_travel_critical_step(double skin, double v_rel, int check_every)
{
  if (!(v_rel > 0.0)) return kInfinity;
  const int n = check_every > 1 ? check_every : 1;
  return skin / (v_rel * n);
}

// Relative round-off allowed at the limit: a dt computed by another route to be exactly the
// allowed fraction (a case's steps_per_tc, a study's setting) lands within a few ulps of
// safe_dt() on either side; 1e-9 of the limit is no physical excess.
constexpr double kLimitRoundoff = 1e-9;

// One checked element: its critical step and the fraction of it that is allowed.
struct Limit {
  double t_crit;    // critical step [s]
  double fraction;  // allowed dt / t_crit (0 < fraction <= 1)
  double safe_dt() const { return fraction * t_crit; }
  double ratio(double dt) const { return t_crit > 0.0 ? dt / t_crit : kInfinity; }
  bool violated(double dt) const { return dt > safe_dt() * (1.0 + kLimitRoundoff); }
};

}  // namespace timestep
}  // namespace wetdem

#endif
