// One contact of the four-element linear spring-dashpot model (Gao et al. 2011, §2.1) on plain
// data: the composition of the elements (kernels/normal_lsd.h, tangential_lsd.h, rolling_lsd.h)
// with the contact's history, in the one order both contact loops use. LIGGGHTS' generic loop
// reaches it through the adapters (detail/normal_model_lsd_impl.h,
// detail/tangential_model_lsd_impl.h); the pack's batched loop (detail/lsd_contact_batch.h)
// calls it lane by lane. Plain C++14, no LIGGGHTS types, no branches the compiler cannot turn
// into selects (so that a loop over contacts vectorises).
//
// History of a contact (the layout of detail/lsd_coupling.h), 6 + 8 values:
//   tangential block: xi (3) spring [m], stamp (lsd_common.h), gamma_t [kg/s], gamma_n [kg/s]
//   rolling block:    theta_r (3) [rad], theta_tw [rad], unused (0), R* [m], sqrt(J)
//                     [sqrt(kg) m], 1/R*^2 [1/m^2]
// gamma_n, gamma_t, R*, sqrt(J) and 1/R*^2 depend on the contact's particles only: they are
// computed when the contact forms (stamp not of the previous or this step) and kept.
#ifndef WETDEM_KERNELS_LSD_CONTACT_H
#define WETDEM_KERNELS_LSD_CONTACT_H

#include "kernels/contact_geometry.h"
#include "kernels/inline.h"
#include "kernels/lsd_common.h"
#include "kernels/normal_lsd.h"
#include "kernels/rolling_lsd.h"
#include "kernels/tangential_lsd.h"

namespace wetdem {
namespace lsd {

// positions inside the tangential block
constexpr int kTangentialStampSlot = 3;
constexpr int kTangentialGammaTSlot = 4;
constexpr int kTangentialGammaNSlot = 5;
constexpr int kTangentialSlots = 6;
// positions inside the rolling block
constexpr int kRollingTwistSlot = 3;
constexpr int kRollingUnusedSlot = 4;
constexpr int kRollingReffSlot = 5;  // then sqrt(J), 1/R*^2
constexpr int kRollingSlots = 8;
// the values of each block that change while the contact lasts come first: xi and the stamp,
// theta_r and theta_tw; the others (gammas, rolling constants) are written when it forms only
constexpr int kTangentialStepSlots = 4;
constexpr int kRollingStepSlots = 4;

// Normal element: F_n [N] (repulsive positive) with the contact's gamma_n, kept from its
// formation (continues) or computed now from m* [kg].
struct NormalStep {
  double Fn;      // [N]
  double gamman;  // [kg/s], to keep in the history
};

WETDEM_HOT_INLINE NormalStep normal_step(const NormalLSD &m, bool continues, double gamman_kept,
                                         double meff, double deltan, double vn)
{
  const double gamman = continues ? gamman_kept : m.gamma(meff);
  return {m.force(deltan, vn, gamman), gamman};
}

// The particles of one contact; a wall is j of infinite radius and mass, not rotating.
struct ContactBodies {
  double radi, radj, mi, mj, meff;  // [m], [kg]; meff = m*
  const double *omega_i, *omega_j;  // [rad/s]; omega_j unread for a wall
  bool wall;
};

// R* [m], sqrt(J) (only when the elements are damped) and 1/R*^2 of a contact
// (kernels/contact_geometry.h).
struct RollingConstants {
  double Reff, sqrtJ, invR2;
};

WETDEM_HOT_INLINE RollingConstants rolling_constants(const ContactBodies &b, bool damped)
{
  RollingConstants c;
  c.Reff = b.wall ? b.radi : geometry::pair_effective_radius(b.radi, b.radj);
  c.sqrtJ = damped ? geometry::sqrt_rolling_inertia(b.mi, b.radi, b.mj, b.radj, b.wall) : 0.0;
  c.invR2 = 1.0 / (c.Reff * c.Reff);
  return c;
}

// Tangential (kT: mu_s > 0), rolling (kRoll: mu_r > 0) and twisting (kTwist: mu_tw > 0)
// elements of one contact in one step. tin/rin: the history blocks as read, tout/rout: as
// written (may be tin/rin: every value is read before it is written). fresh: the contact formed
// at this step (its springs start relaxed and its constants are computed). n: unit normal
// (j -> i), vt: tangential velocity of i's contact point relative to j's [m/s], Fn: normal
// force [N], now: the step (as a double), dt [s]. Out: Ft, force on i [N]; M, couple on i [N m]
// (-M on j). The stamp is written; the blocks' other values only for the elements that are on.
template<bool kT, bool kRoll, bool kTwist>
WETDEM_HOT_INLINE void tangential_rolling_twisting(const TangentialLSD &mt, const RollingLSD &mr,
                                                   const ContactBodies &b, const double *tin,
                                                   const double *rin, double *tout, double *rout,
                                                   bool fresh, const double *n, const double *vt,
                                                   double Fn, double now, double dt, double Ft[3],
                                                   double M[3])
{
  double xi[3] = {tin[0], tin[1], tin[2]};
  double gammat = tin[kTangentialGammaTSlot];
  double theta_r[3] = {rin[0], rin[1], rin[2]};
  double theta_tw = rin[kRollingTwistSlot];
  RollingConstants rc = {rin[kRollingReffSlot], rin[kRollingReffSlot + 1],
                         rin[kRollingReffSlot + 2]};
  tout[kTangentialStampSlot] = contact_stamp(now);
  Ft[0] = Ft[1] = Ft[2] = 0.0;
  if (kT) {
    if (fresh) {
      xi[0] = xi[1] = xi[2] = 0.0;
      gammat = mt.damped() ? mt.gamma(b.meff) : 0.0;
    }
    mt.step_active(xi, n, vt, Fn, gammat, dt, Ft);
    tout[0] = xi[0];
    tout[1] = xi[1];
    tout[2] = xi[2];
    tout[kTangentialGammaTSlot] = gammat;
  }
  M[0] = M[1] = M[2] = 0.0;
  if (kRoll || kTwist) {
    if (fresh) {
      theta_r[0] = theta_r[1] = theta_r[2] = theta_tw = 0.0;
      rc = rolling_constants(b, mr.damped());
    }
    const double *wi = b.omega_i, *wj = b.omega_j;
    const double w[3] = {b.wall ? wi[0] : wi[0] - wj[0], b.wall ? wi[1] : wi[1] - wj[1],
                         b.wall ? wi[2] : wi[2] - wj[2]};
    mr.step_on<kRoll, kTwist>(theta_r, theta_tw, n, w, rc.Reff, rc.invR2, rc.sqrtJ, Fn, dt, M);
    rout[0] = theta_r[0];
    rout[1] = theta_r[1];
    rout[2] = theta_r[2];
    rout[kRollingTwistSlot] = theta_tw;
    rout[kRollingReffSlot] = rc.Reff;
    rout[kRollingReffSlot + 1] = rc.sqrtJ;
    rout[kRollingReffSlot + 2] = rc.invR2;
  }
}

// Torques of a particle pair from the tangential force F_t on i (-F_t on j) and the couple M,
// added to what the contact already holds (Ti, Tj [N m]): the torque of F_t about each centre
// (i's contact point at -cri n, j's at +crj n) and +M on i, -M on j.
WETDEM_HOT_INLINE void add_tangential_torques(const double n[3], const double Ft[3],
                                              const double M[3], double cri, double crj,
                                              double Ti[3], double Tj[3])
{
  double nxF[3];
  cross3(n, Ft, nxF);
  for (int d = 0; d < 3; ++d) {
    Ti[d] = (Ti[d] - cri * nxF[d]) + M[d];
    Tj[d] = (Tj[d] - crj * nxF[d]) - M[d];
  }
}

// Forces and torques of a particle pair from the elements, added to what the contact already
// holds (Fi, Fj: force on i, j [N]; Ti, Tj as above): F_t on i and -F_t on j, and the torques.
WETDEM_HOT_INLINE void add_tangential_pair(const double n[3], const double Ft[3], const double M[3],
                                           double cri, double crj, double Fi[3], double Fj[3],
                                           double Ti[3], double Tj[3])
{
  for (int d = 0; d < 3; ++d) {
    Fi[d] += Ft[d];
    Fj[d] -= Ft[d];
  }
  add_tangential_torques(n, Ft, M, cri, crj, Ti, Tj);
}

}  // namespace lsd
}  // namespace wetdem

#endif
