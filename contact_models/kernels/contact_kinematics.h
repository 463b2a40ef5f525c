// Kinematics of one contact between two spheres: the relative velocity of the two surfaces at
// the contact point, split into its normal and tangential parts. Plain C++14, SI units.
//
//   d   = x_i - x_j, r = |d|, n = d / r           unit normal j -> i
//   delta = r_i + r_j - r                          overlap [m] (> 0 in contact)
//   c_i = r_i - delta/2,  c_j = r_j - delta/2      lever arms: centre -> contact point [m]
//   v_r = v_i - v_j,  v_n = v_r . n                relative normal velocity [m/s] (< 0 approaching)
//   v_t = v_r - v_n n + n x (c_i omega_i + c_j omega_j)
//                                                  tangential velocity of i's contact point
//                                                  relative to j's [m/s]
// The terms are evaluated in the order of LIGGGHTS' default surface model
// (SurfaceModel<SURFACE_DEFAULT>::surfacesIntersect: w = (c_i omega_i + c_j omega_j)/r,
// v_t = v_r - v_n n - (w x d)), so that the pack's contact loop and LIGGGHTS' generic one give the
// same floating-point result.
#ifndef WETDEM_KERNELS_CONTACT_KINEMATICS_H
#define WETDEM_KERNELS_CONTACT_KINEMATICS_H

#include "kernels/inline.h"

namespace wetdem {
namespace kinematics {

struct PairVelocity {
  double vn;      // v_n [m/s]
  double deltan;  // overlap delta [m]
  double cri;     // c_i [m]
  double crj;     // c_j [m]
  double vt[3];   // v_t [m/s]
};

// The relative translational velocity v_i - v_j split along the unit normal en: returns v_n,
// and its tangential part in vt1..vt3 (both contact kinematics below start with it).
WETDEM_HOT_INLINE double translational(const double *v_i, const double *v_j, const double en[3],
                                       double &vt1, double &vt2, double &vt3)
{
  const double vr1 = v_i[0] - v_j[0];
  const double vr2 = v_i[1] - v_j[1];
  const double vr3 = v_i[2] - v_j[2];
  const double vn = vr1 * en[0] + vr2 * en[1] + vr3 * en[2];
  vt1 = vr1 - vn * en[0];
  vt2 = vr2 - vn * en[1];
  vt3 = vr3 - vn * en[2];
  return vn;
}

// en: unit normal n; d: x_i - x_j; r = |d|, rinv = 1/r; radsum = r_i + r_j.
WETDEM_HOT_INLINE PairVelocity pair_velocity(const double *v_i, const double *v_j,
                                             const double *omega_i, const double *omega_j,
                                             const double en[3], const double d[3], double r,
                                             double rinv, double radi, double radj, double radsum)
{
  PairVelocity out;
  double vt1, vt2, vt3;
  const double vn = translational(v_i, v_j, en, vt1, vt2, vt3);
  const double deltan = radsum - r;
  const double cri = radi - 0.5 * deltan;
  const double crj = radj - 0.5 * deltan;
  const double wr1 = (cri * omega_i[0] + crj * omega_j[0]) * rinv;
  const double wr2 = (cri * omega_i[1] + crj * omega_j[1]) * rinv;
  const double wr3 = (cri * omega_i[2] + crj * omega_j[2]) * rinv;
  out.vn = vn;
  out.deltan = deltan;
  out.cri = cri;
  out.crj = crj;
  out.vt[0] = vt1 - (d[2] * wr2 - d[1] * wr3);
  out.vt[1] = vt2 - (d[0] * wr3 - d[2] * wr1);
  out.vt[2] = vt3 - (d[1] * wr1 - d[0] * wr2);
  return out;
}

// A sphere on a wall, in the order of the wall branch of LIGGGHTS' default surface model: v_j is
// the wall's velocity at the contact, d = x_i - (contact point) = r n, r = r_i - overlap, and the
// lever arm c_i = r_i - overlap/2 is taken from the overlap passed in (fix wall/gran's), while
// out.deltan = r_i - r is recomputed, as LIGGGHTS has it: w = (c_i omega_i)/r; out.crj = 0.
WETDEM_HOT_INLINE PairVelocity wall_velocity(const double *v_i, const double *v_j,
                                             const double *omega_i, const double en[3],
                                             const double d[3], double r, double rinv, double radi,
                                             double overlap)
{
  PairVelocity out;
  double vt1, vt2, vt3;
  const double vn = translational(v_i, v_j, en, vt1, vt2, vt3);
  const double cri = radi - 0.5 * overlap;
  const double wr1 = cri * omega_i[0] * rinv;
  const double wr2 = cri * omega_i[1] * rinv;
  const double wr3 = cri * omega_i[2] * rinv;
  out.vn = vn;
  out.deltan = radi - r;
  out.cri = cri;
  out.crj = 0.0;
  out.vt[0] = vt1 - (d[2] * wr2 - d[1] * wr3);
  out.vt[1] = vt2 - (d[0] * wr3 - d[2] * wr1);
  out.vt[2] = vt3 - (d[1] * wr1 - d[0] * wr2);
  return out;
}

}  // namespace kinematics
}  // namespace wetdem

#endif
