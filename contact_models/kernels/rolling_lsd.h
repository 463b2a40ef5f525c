// Rolling and twisting elements of the four-equation linear spring-dashpot model
// (Gao et al. 2011, §2.1, elements 3 and 4; the paper's Eq. 3: T_r = T_r,t (rolling) + T_r,n (twisting)).
//
// w = omega_i - omega_j [rad/s] (a wall has omega = 0), n unit normal (j -> i),
// w_t = w - n (n.w) rolling rate, w_n = n.w twisting rate, R* = ri rj/(ri + rj) (wall: ri).
//
//   rolling:   theta_r <- R(theta_r) + w_t dt        [rad], turned with the contact plane
//              M_r = -k_r theta_r - gamma_r w_t       [N m], |M_r| <= mu_r R* |F_n|
//   twisting:  theta_tw <- theta_tw + w_n dt         [rad], a scalar about n
//              M_tw = (-k_tw theta_tw - gamma_tw w_n) n,   |M_tw| <= mu_tw R* |F_n|
//   torque on i: M_r + M_tw; on j: -(M_r + M_tw) (a pure couple: momentum is untouched).
// On mobilisation the spring is reset so that spring + dashpot equal the cap (lsd_common.h).
//
// Convention of the friction coefficients: dimensionless, torque cap = mu R* |F_n| (the EPSD
// convention of Ai, Chen, Rotter & Ooi 2011, Powder Technol. 206:269, and of LIGGGHTS' epsd
// models). The paper's mu_r = 5e-4 is read this way, for both rolling and twisting.
//
// Defaults (docs/contact-model-lsd.md):
//   k_r  = c_r  mu_r^2  R*^2 k_n, c_r = 2.25   (Ai et al. 2011, EPSD rolling stiffness)
//   k_tw = c_tw mu_tw^2 R*^2 k_n, c_tw = 2.25  (the same rule about the normal axis; this pack's
//          choice, so that rolling and twisting springs mobilise at the same angle)
//   gamma_r  = 2 zeta_r  sqrt(k_r  I_r),  I_r  = (7/5) J   (Ai et al. 2011, critical-damping form)
//   gamma_tw = 2 zeta_tw sqrt(k_tw I_tw), I_tw = (2/5) J
//   with J = (mi ri^2)(mj rj^2)/(mi ri^2 + mj rj^2) (lsd_common.h) and zeta_r = zeta_tw = zeta_n.
// Because both k and I scale simply, gamma = A R* sqrt(J) with a per-pair constant A: the two
// dashpots share one sqrt per contact, and none is taken when both are off.
#ifndef WETDEM_KERNELS_ROLLING_LSD_H
#define WETDEM_KERNELS_ROLLING_LSD_H

#include <cmath>
#include "kernels/contact_geometry.h"
#include "kernels/lsd_common.h"

namespace wetdem {

// Coefficients of one type pair, mapped once at setup.
struct RollingLSD {
  double mu_r = 0.0;        // rolling friction [-]; 0 switches rolling off
  double kr_R2 = 0.0;       // k_r / R*^2 = c_r mu_r^2 k_n [N/m]
  double inv_kr_R2 = 0.0;   // R*^2 / k_r [m/N]
  double gr_RsqrtJ = 0.0;   // gamma_r / (R* sqrt(J)) [sqrt(N/m)]
  double mu_tw = 0.0;       // twisting friction [-]; 0 switches twisting off
  double ktw_R2 = 0.0;      // k_tw / R*^2 [N/m]
  double inv_ktw_R2 = 0.0;  // R*^2 / k_tw [m/N]
  double gtw_RsqrtJ = 0.0;  // gamma_tw / (R* sqrt(J)) [sqrt(N/m)]

  // kn [N/m] > 0; mu_r, mu_tw >= 0; c_r, c_tw > 0; zeta_r, zeta_tw >= 0.
  static RollingLSD make(double kn, double mu_r, double c_r, double zeta_r, double mu_tw,
                         double c_tw, double zeta_tw)
  {
    RollingLSD c;
    c.mu_r = mu_r;
    c.kr_R2 = c_r * mu_r * mu_r * kn;
    c.inv_kr_R2 = mu_r > 0.0 ? 1.0 / c.kr_R2 : 0.0;
    c.gr_RsqrtJ = 2.0 * zeta_r * std::sqrt(c.kr_R2 * geometry::kRollingInertiaFactor);
    c.mu_tw = mu_tw;
    c.ktw_R2 = c_tw * mu_tw * mu_tw * kn;
    c.inv_ktw_R2 = mu_tw > 0.0 ? 1.0 / c.ktw_R2 : 0.0;
    c.gtw_RsqrtJ = 2.0 * zeta_tw * std::sqrt(c.ktw_R2 * geometry::kCoupleInertiaFactor);
    return c;
  }

  bool rolling() const { return mu_r > 0.0; }
  bool twisting() const { return mu_tw > 0.0; }
  bool active() const { return mu_r > 0.0 || mu_tw > 0.0; }
  bool damped() const { return gr_RsqrtJ > 0.0 || gtw_RsqrtJ > 0.0; }

  // One step. theta_r[3], theta_tw: histories (updated in place); w: omega_i - omega_j;
  // Reff = R*, invR2 = 1/R*^2 and sqrtJ = sqrt(J) (only read when damped()) are constants of
  // the contact; Fn: normal force [N].
  // M: torque on i [N m] (overwritten). Returns a bit mask: 1 rolling slides, 2 twisting slides.
  // The arrays must not overlap (__restrict: lets the compiler keep them in registers).
  WETDEM_HOT_INLINE int step(double *__restrict theta_r, double &__restrict theta_tw,
                             const double *__restrict n, const double *__restrict w, double Reff,
                             double invR2, double sqrtJ, double Fn, double dt,
                             double *__restrict M) const
  {
    if (mu_r > 0.0) {
      if (mu_tw > 0.0)
        return step_on<true, true>(theta_r, theta_tw, n, w, Reff, invR2, sqrtJ, Fn, dt, M);
      return step_on<true, false>(theta_r, theta_tw, n, w, Reff, invR2, sqrtJ, Fn, dt, M);
    }
    if (mu_tw > 0.0)
      return step_on<false, true>(theta_r, theta_tw, n, w, Reff, invR2, sqrtJ, Fn, dt, M);
    M[0] = M[1] = M[2] = 0.0;
    return 0;
  }

  // step() with the elements that are on known at compile time (kRoll: mu_r > 0, kTwist:
  // mu_tw > 0): straight-line code, no tests of the coefficients.
  template<bool kRoll, bool kTwist>
  WETDEM_HOT_INLINE int step_on(double *__restrict theta_r, double &__restrict theta_tw,
                                const double *__restrict n, const double *__restrict w, double Reff,
                                double invR2, double sqrtJ, double Fn, double dt,
                                double *__restrict M) const
  {
    int sliding = 0;
    const double capF = Reff * std::fabs(Fn);
    const double wn = lsd::dot3(w, n);
    double Mr[3] = {0.0, 0.0, 0.0};
    if (kRoll) {
      const double wt[3] = {w[0] - wn * n[0], w[1] - wn * n[1], w[2] - wn * n[2]};
      lsd::rotate_into_plane(theta_r, n);
      const double gr = gr_RsqrtJ * Reff * sqrtJ;
      if (lsd::spring_dashpot_slider3(theta_r, wt, kr_R2 * Reff * Reff, inv_kr_R2 * invR2, gr,
                                      mu_r * capF, dt, Mr))
        sliding |= 1;
    }
    if (kTwist) {
      double mtw;
      const double gtw = gtw_RsqrtJ * Reff * sqrtJ;
      if (lsd::spring_dashpot_slider1(theta_tw, wn, ktw_R2 * Reff * Reff, inv_ktw_R2 * invR2, gtw,
                                      mu_tw * capF, dt, mtw))
        sliding |= 2;
      M[0] = Mr[0] + mtw * n[0];
      M[1] = Mr[1] + mtw * n[1];
      M[2] = Mr[2] + mtw * n[2];
    } else {
      M[0] = Mr[0];
      M[1] = Mr[1];
      M[2] = Mr[2];
    }
    return sliding;
  }
};

}  // namespace wetdem

#endif
