// W touching particle pairs of the four-element model side by side ("lanes"): the data of each
// pair in structure-of-arrays form and one loop over the lanes that evaluates, for every lane,
// exactly the scalar composition of kernels/lsd_contact.h (kinematics, normal, tangential,
// rolling and twisting elements, forces and torques of the pair). Written so that the compiler
// vectorises the loop over lanes (no calls, no branches it cannot turn into selects); every lane
// performs the same IEEE operations in the same order as the scalar code, so the results are
// bit for bit those of LIGGGHTS' generic loop (tests/cpp/test_lsd_contact_lanes.cpp).
// The translation unit that instantiates it is compiled with -O3 -fno-math-errno
// -fno-trapping-math (CMakeLists.txt), which let GCC vectorise it and change no result.
// All elements on (mu_s, mu_r, mu_tw > 0) and one set of coefficients for every lane.
// Units and history layout: kernels/lsd_contact.h.
#ifndef WETDEM_KERNELS_LSD_CONTACT_LANES_H
#define WETDEM_KERNELS_LSD_CONTACT_LANES_H

#include <cmath>
#include "kernels/contact_kinematics.h"
#include "kernels/lsd_contact.h"

namespace wetdem {
namespace lsd {

template<int W>
struct ContactLanes {
  static constexpr int kWidth = W;
  // in: x_i - x_j [m], |x_i - x_j|^2 [m^2], radii [m], masses [kg], velocities [m/s], angular
  // velocities [rad/s], the two history blocks as read
  double d[3][W], rsq[W], radi[W], radj[W], mi[W], mj[W];
  double vi[3][W], vj[3][W], wi[3][W], wj[3][W];
  double tin[kTangentialSlots][W], rin[kRollingSlots][W];
  // out: the history blocks as written (the rolling block's unused slot is not read or
  // written), whether the contact formed at this step (1.0; else 0.0: the blocks' constants are
  // the values read), force and torque on i and on j [N], [N m]
  double tout[kTangentialSlots][W], rout[kRollingSlots][W], fresh[W];
  double Fi[3][W], Fj[3][W], Ti[3][W], Tj[3][W];

  // finite values in every lane, so that lanes left unused by a partial batch compute harmless
  // numbers
  void clear()
  {
    for (int l = 0; l < W; ++l) {
      for (int c = 0; c < 3; ++c) d[c][l] = vi[c][l] = vj[c][l] = wi[c][l] = wj[c][l] = 0.0;
      d[0][l] = rsq[l] = radi[l] = radj[l] = mi[l] = mj[l] = 1.0;
      for (int k = 0; k < kTangentialSlots; ++k) tin[k][l] = 0.0;
      for (int k = 0; k < kRollingSlots; ++k) rin[k][l] = 0.0;
    }
  }
};

// Every lane of b: the step `now` (as a double), time step dt [s].
template<int W>
WETDEM_HOT_INLINE void contact_lanes(const NormalLSD &normal, const TangentialLSD &tangential,
                                     const RollingLSD &rolling, double now, double dt,
                                     ContactLanes<W> &__restrict b)
{
  // local copies: a coefficient read in one lane only (a new contact's gamma) is then a plain
  // value, which the vectoriser may read in every lane
  const NormalLSD mn = normal;
  const TangentialLSD mt = tangential;
  const RollingLSD mr = rolling;
  for (int l = 0; l < W; ++l) {
    const double d[3] = {b.d[0][l], b.d[1][l], b.d[2][l]};
    const double r = std::sqrt(b.rsq[l]);
    const double rinv = 1.0 / r;
    const double en[3] = {d[0] * rinv, d[1] * rinv, d[2] * rinv};
    const double radi = b.radi[l], radj = b.radj[l], mi = b.mi[l], mj = b.mj[l];
    const double meff = mi * mj / (mi + mj);
    const double vi[3] = {b.vi[0][l], b.vi[1][l], b.vi[2][l]};
    const double vj[3] = {b.vj[0][l], b.vj[1][l], b.vj[2][l]};
    const double wi[3] = {b.wi[0][l], b.wi[1][l], b.wi[2][l]};
    const double wj[3] = {b.wj[0][l], b.wj[1][l], b.wj[2][l]};
    const kinematics::PairVelocity k =
        kinematics::pair_velocity(vi, vj, wi, wj, en, d, r, rinv, radi, radj, radi + radj);
    double tin[kTangentialSlots], rin[kRollingSlots], tout[kTangentialSlots], rout[kRollingSlots];
    for (int s = 0; s < kTangentialSlots; ++s) tin[s] = b.tin[s][l];
    for (int s = 0; s < kRollingSlots; ++s) rin[s] = rout[s] = b.rin[s][l];
    const bool continues = contact_continues(tin[kTangentialStampSlot], now);
    b.fresh[l] = continues ? 0.0 : 1.0;
    const NormalStep ns =
        normal_step(mn, continues, tin[kTangentialGammaNSlot], meff, k.deltan, k.vn);
    tout[kTangentialGammaNSlot] = ns.gamman;
    const ContactBodies bodies = {radi, radj, mi, mj, meff, wi, wj, false};
    double Ft[3], M[3];
    tangential_rolling_twisting<true, true, true>(mt, mr, bodies, tin, rin, tout, rout, !continues,
                                                  en, k.vt, ns.Fn, now, dt, Ft, M);
    // the pair's force and torque: normal element first, then the others (adapters' order)
    double Fi[3], Fj[3], Ti[3] = {0.0, 0.0, 0.0}, Tj[3] = {0.0, 0.0, 0.0};
    for (int c = 0; c < 3; ++c) {
      Fi[c] = 0.0 + ns.Fn * en[c];
      Fj[c] = 0.0 - ns.Fn * en[c];
    }
    add_tangential_pair(en, Ft, M, k.cri, k.crj, Fi, Fj, Ti, Tj);
    for (int s = 0; s < kTangentialSlots; ++s) b.tout[s][l] = tout[s];
    for (int s = 0; s < kRollingSlots; ++s) b.rout[s][l] = rout[s];
    for (int c = 0; c < 3; ++c) {
      b.Fi[c][l] = Fi[c];
      b.Fj[c][l] = Fj[c];
      b.Ti[c][l] = Ti[c];
      b.Tj[c][l] = Tj[c];
    }
  }
}

}  // namespace lsd
}  // namespace wetdem

#endif
