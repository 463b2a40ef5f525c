// Geometry and inertia of one contact between solid spheres (I = 2/5 m r^2): the effective
// radius R*, the effective mass m*, the rolling inertia J and the inertia factors of the contact
// elements. The one home of these formulas for the contact models (adapters), the time-step
// check (kernels/lsd_timestep.h, fix check/timestep/lsd) and the tests. Plain C++14, SI units.
//
//   R* = ri rj / (ri + rj)            [m]       wall (j of infinite radius): R* = ri
//   m* = mi mj / (mi + mj)            [kg]      wall (j of infinite mass):   m* = mi
//   J  = ai aj / (ai + aj), a = m r^2 [kg m^2]  wall: J = ai
//
// Inertia factors of solid spheres (the masses and inertias the elements act on):
//   tangential: a sticking contact point responds to F_t with
//               m_t = (1/mi + 1/mj + ri^2/Ii + rj^2/Ij)^-1 = (2/7) m*
//   rolling:    I_r = ((Ii + mi ri^2)^-1 + (Ij + mj rj^2)^-1)^-1 = (7/5) J  (Ai et al. 2011,
//               Powder Technol. 206:269, damping of the EPSD rolling model)
//   couple:     a torque couple M on i, -M on j changes w_i - w_j at the rate M (1/Ii + 1/Ij):
//               I_c = (1/Ii + 1/Ij)^-1 = (2/5) J  (twisting; and free rolling, the smallest
//               inertia the rolling spring can meet)
#ifndef WETDEM_KERNELS_CONTACT_GEOMETRY_H
#define WETDEM_KERNELS_CONTACT_GEOMETRY_H

#include <cmath>
#include "kernels/inline.h"

namespace wetdem {
namespace geometry {

constexpr double kTangentialMassFactor = 2.0 / 7.0;  // m_t / m*
constexpr double kRollingInertiaFactor = 7.0 / 5.0;  // I_r / J
constexpr double kCoupleInertiaFactor = 2.0 / 5.0;   // I_c / J (twisting, free rolling)

// Two spheres (the per-contact forms used in the contact loop).
WETDEM_HOT_INLINE double pair_effective_radius(double ri, double rj) { return ri * rj / (ri + rj); }
WETDEM_HOT_INLINE double pair_effective_mass(double mi, double mj) { return mi * mj / (mi + mj); }
// J of two spheres from ai = mi ri^2, aj = mj rj^2.
WETDEM_HOT_INLINE double pair_rolling_inertia(double ai, double aj) { return ai * aj / (ai + aj); }

// sqrt(J) of one contact: pair, or sphere i on a wall (sqrt(mi) ri).
WETDEM_HOT_INLINE double sqrt_rolling_inertia(double mi, double ri, double mj, double rj, bool wall)
{
  if (wall) return std::sqrt(mi) * ri;
  return std::sqrt(pair_rolling_inertia(mi * ri * ri, mj * rj * rj));
}

// Any contact: rj <= 0, mj <= 0, aj <= 0 stand for a wall.
inline double effective_radius(double ri, double rj)
{
  return rj > 0.0 ? pair_effective_radius(ri, rj) : ri;
}

inline double effective_mass(double mi, double mj)
{
  return mj > 0.0 ? pair_effective_mass(mi, mj) : mi;
}

inline double rolling_inertia(double ai, double aj)
{
  return aj > 0.0 ? pair_rolling_inertia(ai, aj) : ai;
}

inline double tangential_mass(double meff) { return kTangentialMassFactor * meff; }

// The geometry of one contact (or the worst case of a type pair, fix check/timestep/lsd).
struct ContactGeometry {
  double Rstar;  // R* [m]
  double meff;   // m* [kg]
  double J;      // J [kg m^2]
};

// Spheres (mi, ri) and (mj, rj); mj = rj = 0: sphere i on a wall.
inline ContactGeometry sphere_contact(double mi, double ri, double mj, double rj)
{
  return {effective_radius(ri, rj), effective_mass(mi, mj),
          rolling_inertia(mi * ri * ri, mj * rj * rj)};
}

}  // namespace geometry
}  // namespace wetdem

#endif
