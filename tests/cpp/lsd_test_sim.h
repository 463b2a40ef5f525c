// Minimal rigid-sphere DEM used by the lsd unit tests: solid spheres, one contact law (the four
// lsd elements from contact_models/kernels), a flat wall, and the velocity-Verlet scheme that
// LIGGGHTS' nve/sphere uses (half kick, drift, force, half kick; the same for spin).
// The contact kinematics are written out here independently of LIGGGHTS' surface model:
//   n = (x_i - x_j)/|x_i - x_j| (wall: the wall normal), delta = R_i + R_j - |x_i - x_j|,
//   contact point of i at -c_i n with c_i = R_i - delta/2 (same for j at +c_j n),
//   v_t = tangential part of (v_i - v_j) - (c_i w_i + c_j w_j) x n.
#ifndef WETDEM_TESTS_LSD_TEST_SIM_H
#define WETDEM_TESTS_LSD_TEST_SIM_H

#include <cmath>
#include <vector>
#include "kernels/normal_lsd.h"
#include "kernels/tangential_lsd.h"
#include "kernels/rolling_lsd.h"

namespace lsdsim {

using wetdem::lsd::cross3;
using wetdem::lsd::dot3;

struct Sphere {
  double m = 0, R = 0, I = 0;
  double x[3] = {0, 0, 0}, v[3] = {0, 0, 0}, w[3] = {0, 0, 0};
  double f[3] = {0, 0, 0}, t[3] = {0, 0, 0};
  static Sphere make(double R, double rho)
  {
    Sphere s;
    s.R = R;
    s.m = rho * 4.0 / 3.0 * M_PI * R * R * R;
    s.I = 0.4 * s.m * R * R;
    return s;
  }
};

struct Law {
  wetdem::NormalLSD normal;
  wetdem::TangentialLSD tangential;  // mu = 0: off
  wetdem::RollingLSD rolling;        // mu_r = mu_tw = 0: off
};

struct History {
  double xi[3] = {0, 0, 0};
  double th[3] = {0, 0, 0};
  double tw = 0;
  bool touching = false;
};

struct ContactResult {
  bool touching = false;
  double delta = 0, vn = 0, Fn = 0;
  double Ft[3] = {0, 0, 0};
  double M[3] = {0, 0, 0};  // rolling + twisting torque on i
  double Reff = 0;
  int sliding = 0;  // bit 0 tangential, bit 1 rolling, bit 2 twisting
};

// Forces/torques of one contact. b == nullptr: wall through point p with unit normal nw
// (pointing into the half-space of the sphere).
inline ContactResult contact(const Law &law, History &h, Sphere &a, Sphere *b, double dt,
                             const double p[3] = nullptr, const double nw[3] = nullptr)
{
  ContactResult res;
  double n[3], dist;
  if (b) {
    double d[3] = {a.x[0] - b->x[0], a.x[1] - b->x[1], a.x[2] - b->x[2]};
    dist = std::sqrt(dot3(d, d));
    for (int k = 0; k < 3; ++k) n[k] = d[k] / dist;
    res.delta = a.R + b->R - dist;
  } else {
    double d[3] = {a.x[0] - p[0], a.x[1] - p[1], a.x[2] - p[2]};
    dist = dot3(d, nw);
    for (int k = 0; k < 3; ++k) n[k] = nw[k];
    res.delta = a.R - dist;
  }
  if (res.delta <= 0.0) {
    h = History();
    return res;
  }
  res.touching = h.touching = true;
  const double ci = a.R - 0.5 * res.delta;
  const double cj = b ? b->R - 0.5 * res.delta : 0.0;
  double vrel[3], wsum[3], wrel[3];
  for (int k = 0; k < 3; ++k) {
    vrel[k] = a.v[k] - (b ? b->v[k] : 0.0);
    wsum[k] = ci * a.w[k] + (b ? cj * b->w[k] : 0.0);
    wrel[k] = a.w[k] - (b ? b->w[k] : 0.0);
  }
  res.vn = dot3(vrel, n);
  double wxn[3];
  cross3(wsum, n, wxn);
  double vt[3];
  for (int k = 0; k < 3; ++k) vt[k] = vrel[k] - res.vn * n[k] - wxn[k];

  const double meff = b ? a.m * b->m / (a.m + b->m) : a.m;
  res.Fn = law.normal.force(res.delta, res.vn, law.normal.gamma(meff));
  double F[3], T[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) F[k] = res.Fn * n[k];

  if (law.tangential.active()) {
    const double gt = law.tangential.gamma(meff);
    if (law.tangential.step(h.xi, n, vt, res.Fn, gt, dt, res.Ft)) res.sliding |= 1;
    double nxF[3];
    cross3(n, res.Ft, nxF);
    for (int k = 0; k < 3; ++k) {
      F[k] += res.Ft[k];
      T[k] -= ci * nxF[k];
    }
    if (b)
      for (int k = 0; k < 3; ++k) b->t[k] -= cj * nxF[k];
  }
  if (law.rolling.active()) {
    const double Reff = b ? a.R * b->R / (a.R + b->R) : a.R;
    // J = (m_i R_i^2)(m_j R_j^2)/(m_i R_i^2 + m_j R_j^2); a wall: m_i R_i^2
    const double ai = a.m * a.R * a.R, aj = b ? b->m * b->R * b->R : 0.0;
    const double J = b ? ai * aj / (ai + aj) : ai;
    double *M = res.M;
    res.Reff = Reff;
    res.sliding |= law.rolling.step(h.th, h.tw, n, wrel, Reff, 1.0 / (Reff * Reff), std::sqrt(J),
                                    res.Fn, dt, M)
                   << 1;
    for (int k = 0; k < 3; ++k) {
      T[k] += M[k];
      if (b) b->t[k] -= M[k];
    }
  }
  for (int k = 0; k < 3; ++k) {
    a.f[k] += F[k];
    a.t[k] += T[k];
    if (b) b->f[k] -= F[k];
  }
  return res;
}

inline void zero_forces(Sphere &s, const double g[3])
{
  for (int k = 0; k < 3; ++k) {
    s.f[k] = s.m * g[k];
    s.t[k] = 0.0;
  }
}

inline void half_kick(Sphere &s, double dt)
{
  for (int k = 0; k < 3; ++k) {
    s.v[k] += 0.5 * dt * s.f[k] / s.m;
    s.w[k] += 0.5 * dt * s.t[k] / s.I;
  }
}

inline void drift(Sphere &s, double dt)
{
  for (int k = 0; k < 3; ++k) s.x[k] += dt * s.v[k];
}

// One sphere on the wall z = 0 under gravity g: a Verlet integrator with force callback.
struct SphereOnWall {
  Law law;
  History h;
  Sphere s;
  double g[3] = {0, 0, -9.81};
  double dt = 1e-6;
  ContactResult last;
  const double p0[3] = {0, 0, 0};
  const double nz[3] = {0, 0, 1};

  void forces()
  {
    zero_forces(s, g);
    last = contact(law, h, s, nullptr, dt, p0, nz);
  }
  void init() { forces(); }
  void step()
  {
    half_kick(s, dt);
    drift(s, dt);
    forces();
    half_kick(s, dt);
  }
  // place the sphere at its static overlap delta = m |g_z| / k_n, at rest
  void settle_position() { s.x[2] = s.R - s.m * std::fabs(g[2]) / law.normal.kn; }
};

}  // namespace lsdsim

#endif
