// Liquid migration between particle films and liquid bridges: how much a bridge takes from the
// two films when it forms and how its liquid goes back when it ruptures. Plain C++14, SI units
// (volumes m^3, radii m). Every transfer is a pair of opposite increments, so the total liquid
// (all films + all bridges) is conserved to round-off, and no film can go negative.
//
// Formation (at contact). Particle a gives the part of its film that "sees" b, the fraction
//   phi_ab = 1/2 (1 - sqrt(1 - r_b^2/(r_a + r_b)^2))      (plane b: r_b -> infinity, phi = 1/2)
// of the Shi & McCarthy (2008) split (kernels/liquid_bridge_volume.h: with films c V_p the bridge
// is exactly the static model's volume). When several bridges of one particle form at the same
// step and their fractions add up to more than 1 (tangent cones of neighbours overlap), each
// takes its fraction of the sum instead:
//   t_a = V_f,a phi_ab / max(1, Phi_a),   Phi_a = sum of phi_a. over the bridges a forms now,
// so a film gives at most what it holds. The bridge holds V = t_a + t_b, at most the pendular
// limit V_max: beyond it both takes are scaled by V_max / V (the rest stays in the films).
// Rupture (at the rupture distance). The bridge's liquid goes back to the two particles in
// proportion to r^p (p = 3: to their volumes, as stock LIGGGHTS' easo/capillary/viscous returns
// it; p = 0: halves, as MercuryDPM's LiquidMigrationWillet after Mani, Kadau & Herrmann,
// Granular Matter, doi:10.1007/s10035-012-0387-3); a wall keeps nothing and gives the whole
// bridge back to its particle.
// Walls' ledger. What a particle's film gives to its wall bridges is kept in its ledger L; a
// wall bridge that ruptures gives back its volume, but never more than L (wall_return). Mesh
// walls keep a bridge in the contact history of one triangle, and LIGGGHTS may drop that history
// without a rupture (the particle passes to a triangle that is not coplanar) or copy it to a
// coplanar neighbour triangle while the old one lives. Once per step L is settled against S, the
// liquid of the wall bridges evaluated in the last step (settle_wall_ledger): a surplus L - S > 0
// (a dropped bridge) goes back to the film; a shortfall (a copied bridge) is paid from the film
// as far as it holds. Film + L is unchanged by both, so a copy never makes liquid.
#ifndef WETDEM_KERNELS_LIQUID_MIGRATION_H
#define WETDEM_KERNELS_LIQUID_MIGRATION_H

#include <cmath>

namespace wetdem {
namespace liquid_migration {

// phi_ab of particle a (radius ra) against b of curvature kb = 1/r_b [1/m] (0: a plane).
inline double film_fraction(double ra, double kb)
{
  const double q = 1.0 / (1.0 + ra * kb);  // r_b / (r_a + r_b)
  return 0.5 * (1.0 - std::sqrt(1.0 - q * q));
}

// What a particle contributes to the bridges it forms at this step: its film and the sum of
// the fractions of all of them (demand = Phi_a).
struct FilmSide {
  double film;    // V_f [m^3] at the start of the step
  double phi;     // phi_ab of this bridge
  double demand;  // Phi_a, the sum of phi over the bridges the particle forms at this step
};

struct Formation {
  double take_a, take_b;  // [m^3] from each film
  double volume;          // the bridge, take_a + take_b [m^3]
};

// The take of one side: its share phi of the film, of the sum when the demand exceeds 1. The
// demand is enlarged by 1e-12 relative, so that the takes of all the particle's bridges add up
// to at most its film after rounding.
inline double film_take(const FilmSide &s)
{
  const double d = s.demand * (1.0 + 1e-12);
  return s.film * s.phi / (d > 1.0 ? d : 1.0);
}

// A bridge between a and b forms; v_max: the pendular limit [m^3] (> 0).
inline Formation form(const FilmSide &a, const FilmSide &b, double v_max)
{
  Formation f;
  f.take_a = film_take(a);
  f.take_b = film_take(b);
  const double total = f.take_a + f.take_b;
  if (total > v_max) {
    f.take_a *= v_max / total;
    f.take_b = v_max - f.take_a;  // the two takes add up to exactly v_max
  }
  f.volume = f.take_a + f.take_b;
  return f;
}

struct Rupture {
  double give_a, give_b;  // [m^3] back to each film, give_a + give_b = the bridge's volume
};

// A bridge of volume v ruptures; ra, rb: the radii (rb = 0: b is a wall, which keeps nothing);
// exponent p >= 0 of the split.
inline Rupture rupture(double volume, double ra, double rb, double exponent)
{
  if (rb <= 0.0) return {volume, 0.0};
  const double wa = std::pow(ra, exponent), wb = std::pow(rb, exponent);
  Rupture r;
  r.give_a = volume * (wa / (wa + wb));
  r.give_b = volume - r.give_a;
  return r;
}

// A particle's film and ledger [m^3].
struct WallLedger {
  double film, ledger;
};

// The ledger settled against the liquid seen in the particle's wall bridges [m^3] (see above).
inline WallLedger settle_wall_ledger(double film, double ledger, double seen)
{
  const double surplus = ledger - seen;
  const double pay = surplus >= 0.0 ? surplus : -(film < -surplus ? film : -surplus);
  return {film + pay, ledger - pay};
}

// What a ruptured wall bridge of volume v gives back to its particle's film: v, at most the
// particle's ledger [m^3].
inline double wall_return(double volume, double ledger)
{
  const double v = volume < ledger ? volume : ledger;
  return v > 0.0 ? v : 0.0;
}

}  // namespace liquid_migration
}  // namespace wetdem

#endif
