// Shared pieces of the four-equation linear spring-dashpot-slider model (Gao et al. 2011, §2.1, Fig. 1):
// small 3-vector helpers, the objective update of a spring history in the contact plane, the
// Coulomb-type slider and the contact stamp. (R*, m*, J and the inertia factors of the
// elements: kernels/contact_geometry.h.)
// Plain C++14, no LIGGGHTS types; every function is inline and allocation-free.
#ifndef WETDEM_KERNELS_LSD_COMMON_H
#define WETDEM_KERNELS_LSD_COMMON_H

#include <cmath>
#include "kernels/inline.h"

namespace wetdem {
namespace lsd {

WETDEM_HOT_INLINE double dot3(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

WETDEM_HOT_INLINE double norm2_3(const double a[3]) { return dot3(a, a); }

WETDEM_HOT_INLINE void cross3(const double a[3], const double b[3], double c[3])
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

// Tangential part of v with respect to the unit normal n: v - n (n.v).
WETDEM_HOT_INLINE void tangential_part(const double v[3], const double n[3], double vt[3])
{
  const double s = dot3(v, n);
  vt[0] = v[0] - s * n[0];
  vt[1] = v[1] - s * n[1];
  vt[2] = v[2] - s * n[2];
}

// Rotate a spring history h (a vector that lay in the previous contact plane) into the plane
// normal to the current unit normal n, keeping its length: project, then rescale to the old
// length (Luding 2008, Granular Matter 10:235: the tangential spring is turned into the current
// tangential plane with its length conserved). The stock LIGGGHTS history only projects, so |h|
// shrinks by cos(angle) at every turn of the contact plane.
// The rescale factor is f = (1 - x)^(-1/2), x = (h.n)^2/|h|^2 = sin^2 of the turn. Between two
// steps the plane turns little (x ~ 1e-10 in a dense bed), so for x < 1e-8 the series
// 1 + x/2 is used: its error 3x^2/8 < 4e-17 is below round-off, and it saves the sqrt.
// A history exactly along n is dropped. No shortcut for h.n = 0 (rare in a bed; the formulas
// then leave h unchanged, f = 1, and give 0 for h = 0 through the last branch).
WETDEM_HOT_INLINE void rotate_into_plane(double *__restrict h, const double *__restrict n)
{
  const double s = dot3(h, n);
  const double len2 = norm2_3(h);
  const double s2 = s * s;
  h[0] -= s * n[0];
  h[1] -= s * n[1];
  h[2] -= s * n[2];
  double f;
  if (s2 < 1e-8 * len2) {
    f = 1.0 + 0.5 * (s2 / len2);
  } else if (len2 - s2 > 1e-30 * len2) {
    f = std::sqrt(len2 / (len2 - s2));
  } else {
    f = 0.0;
  }
  h[0] *= f;
  h[1] *= f;
  h[2] *= f;
}

// Spring-dashpot-slider element on a vector quantity lying in the contact plane
// (tangential force or rolling torque):
//   h     <- h + rate dt                         spring history (displacement or angle)
//   out    = -k h - gamma rate                   trial force / torque
//   |out| <= cap; when exceeded, out is scaled to cap along its trial direction and the spring
//   is reset so that -k h - gamma rate = out holds again (Luding 2008, Granular Matter
//   10:235; the element resumes sticking from exactly the force it slid with).
// k > 0, inv_k = 1/k (passed to keep the division out of the step), cap >= 0.
// Returns true while sliding. No sqrt unless sliding. h, rate, out distinct.
WETDEM_HOT_INLINE bool spring_dashpot_slider3(double *__restrict h, const double *__restrict rate,
                                              double k, double inv_k, double gamma, double cap,
                                              double dt, double *__restrict out)
{
  h[0] += rate[0] * dt;
  h[1] += rate[1] * dt;
  h[2] += rate[2] * dt;
  out[0] = -k * h[0] - gamma * rate[0];
  out[1] = -k * h[1] - gamma * rate[1];
  out[2] = -k * h[2] - gamma * rate[2];
  const double o2 = norm2_3(out);
  if (o2 <= cap * cap) return false;
  const double f = cap / std::sqrt(o2);
  for (int d = 0; d < 3; ++d) {
    out[d] *= f;
    h[d] = -(out[d] + gamma * rate[d]) * inv_k;
  }
  return true;
}

// The same element on a scalar (twisting angle about the normal).
WETDEM_HOT_INLINE bool spring_dashpot_slider1(double &h, double rate, double k, double inv_k,
                                              double gamma, double cap, double dt, double &out)
{
  h += rate * dt;
  out = -k * h - gamma * rate;
  if (std::fabs(out) <= cap) return false;
  out = out > 0.0 ? cap : -cap;
  h = -(out + gamma * rate) * inv_k;
  return true;
}

// Contact "stamp" kept in a history value: step + 2 of the last evaluation that wrote the
// history (0 = never written, e.g. a history the host code has just zeroed). A contact continues
// if it was written at the previous step (stamp - now = 1) or already at this step
// (stamp - now = 2: a second evaluation in the same step); otherwise it is new (it broke and
// re-formed, or was never seen: stamp - now <= 0 for a zeroed history at any step >= 0) and its
// springs must start relaxed. Branch-free: |stamp - now - 1.5| <= 0.5.
constexpr double kStampOffset = 2.0;  // stamp written = step + kStampOffset

WETDEM_HOT_INLINE double contact_stamp(double now) { return now + kStampOffset; }

WETDEM_HOT_INLINE bool contact_continues(double stamp, double now)
{
  return std::fabs(stamp - now - 1.5) <= 0.5;
}

}  // namespace lsd
}  // namespace wetdem

#endif
