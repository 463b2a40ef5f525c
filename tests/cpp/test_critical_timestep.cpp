// Tests of kernels/critical_timestep.h against independent evidence:
//  - a brute-force velocity-Verlet integration written here the way LIGGGHTS' fix nve/sphere
//    does it (half kick, drift, force with the half-step velocity, half kick): just below the
//    predicted critical step the motion stays bounded, just above it grows without bound;
//  - closed-form limits (2/omega for a spring, 2m/c for a dashpot);
//  - the paper's parameters (mu = 0.1 Pa s, d_min = 10 um, dt = 2e-4 s, 2 mm and 4 mm glass
//    beads), for which c dt/m* ~ 1.8 follows by hand (docs/stability.md);
//  - the liquid-bridge kernel's viscous force, whose slope in v_n must never exceed the
//    dashpot coefficient that the check uses;
//  - the rigid-body inertia of two solid spheres for the tangential and couple inertias.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "kernels/critical_timestep.h"
#include "kernels/liquid_bridge_toroidal.h"
#include "kernels/normal_lsd.h"

using namespace wetdem::timestep;

namespace {

// Largest amplitude |x| + h|v| over n steps of m x'' = -k x - c x', relative to the initial
// one, velocity Verlet as in fix nve/sphere; starts from x = 1, v = 1/h (so that a pure
// dashpot, k = 0, has something to damp).
double verlet_growth(double k, double c, double m, double h, int n)
{
  double x = 1.0, v = 1.0 / h;
  double f = -k * x - c * v;
  const double a0 = std::fabs(x) + std::fabs(v) * h;
  double peak = 1.0;
  for (int s = 0; s < n; ++s) {
    v += 0.5 * h * f / m;  // initial_integrate: half kick
    x += h * v;            // drift
    f = -k * x - c * v;    // pair force: dashpot sees the half-step velocity
    v += 0.5 * h * f / m;  // final_integrate: half kick
    const double a = (std::fabs(x) + std::fabs(v) * h) / a0;
    if (a > peak) peak = a;
    if (!(peak < 1e30)) break;
  }
  return peak;
}

struct Case {
  double k, c, m;
};

std::vector<Case> oscillator_cases()
{
  std::vector<Case> cs;
  const double m = 5.2e-6;  // 2 mm glass bead pair, m* [kg]
  const double k = 2000.0;  // [N/m]
  for (double zeta : {0.0, 0.016, 0.1, 0.5, 1.0, 3.0, 20.0})
    cs.push_back({k, 2.0 * zeta * std::sqrt(k * m), m});
  cs.push_back({0.0, 0.047, m});   // pure dashpot (the paper's bridge term)
  cs.push_back({1e6, 0.0, 1e-9});  // very stiff, very light
  return cs;
}

}  // namespace

TEST(CriticalTimestep, VerletStaysBoundedJustBelowTheLimit)
{
  for (const Case &cs : oscillator_cases()) {
    const double hc = spring_dashpot_critical_step(cs.k, cs.c, cs.m);
    ASSERT_TRUE(std::isfinite(hc));
    const double g = verlet_growth(cs.k, cs.c, cs.m, 0.98 * hc, 20000);
    EXPECT_LT(g, 30.0) << "k=" << cs.k << " c=" << cs.c << " m=" << cs.m;
  }
}

TEST(CriticalTimestep, VerletDivergesJustAboveTheLimit)
{
  for (const Case &cs : oscillator_cases()) {
    const double hc = spring_dashpot_critical_step(cs.k, cs.c, cs.m);
    const double g = verlet_growth(cs.k, cs.c, cs.m, 1.02 * hc, 20000);
    EXPECT_GT(g, 1e6) << "k=" << cs.k << " c=" << cs.c << " m=" << cs.m;
  }
}

TEST(CriticalTimestep, ClosedFormLimits)
{
  const double m = 3.0e-5, k = 1.0e4, c = 0.02;
  // undamped spring: 2/omega
  EXPECT_NEAR(spring_dashpot_critical_step(k, 0.0, m), 2.0 / std::sqrt(k / m), 1e-15);
  // pure dashpot: 2 m / c
  EXPECT_NEAR(dashpot_critical_step(c, m), 2.0 * m / c, 1e-15);
  // oscillator form (2/omega0)(sqrt(1+zeta^2) - zeta) is the same number
  const double w0 = std::sqrt(k / m), zeta = c / (2.0 * std::sqrt(k * m));
  EXPECT_NEAR(oscillator_critical_step(w0, zeta), 2.0 / w0 * (std::sqrt(1.0 + zeta * zeta) - zeta),
              1e-15);
  EXPECT_NEAR(spring_dashpot_critical_step(k, c, m), oscillator_critical_step(w0, zeta), 1e-15);
  // no element: no limit; damping always lowers the limit
  EXPECT_TRUE(std::isinf(spring_dashpot_critical_step(0.0, 0.0, m)));
  EXPECT_LT(spring_dashpot_critical_step(k, c, m), spring_dashpot_critical_step(k, 0.0, m));
}

TEST(CriticalTimestep, ContactDurationIsNotTheStabilityBound)
{
  // undamped: t_c = pi/omega, h_crit = 2/omega -> ratio 2/pi
  const double m = 1e-5, k = 1e3;
  EXPECT_NEAR(spring_dashpot_critical_step(k, 0.0, m) / contact_duration(k, 0.0, m), 2.0 / kPi,
              1e-12);
  // restitution 0.1: zeta = 0.591 (normal_lsd.h), the bound falls to 0.31 t_c
  const double c = wetdem::NormalLSD::from_restitution(k, 0.1).gamma(m);
  const double r = spring_dashpot_critical_step(k, c, m) / contact_duration(k, c, m);
  const double zeta = -std::log(0.1) / std::sqrt(kPi * kPi + std::log(0.1) * std::log(0.1));
  EXPECT_NEAR(r, 2.0 / kPi * (std::sqrt(1.0 + zeta * zeta) - zeta) * std::sqrt(1.0 - zeta * zeta),
              1e-12);
  EXPECT_TRUE(std::isinf(contact_duration(k, 2.5 * std::sqrt(k * m), m)));  // overdamped
}

TEST(CriticalTimestep, SeedViscousBridgeSitsAt1p8OfTheLimit2)
{
  // the paper: glass 2500 kg/m^3, d = 2 and 4 mm, mu = 0.1 Pa s, d_min = 10 um, dt = 2e-4 s
  const double rho = 2500.0, mu = 0.1, dmin = 1e-5, dt = 2e-4;
  const double r1 = 1e-3, r2 = 2e-3;
  const double m1 = rho * 4.0 / 3.0 * kPi * r1 * r1 * r1;
  const double m2 = rho * 4.0 / 3.0 * kPi * r2 * r2 * r2;
  const double c11 = wetdem::liquid_bridge::lubrication_dashpot(mu, effective_radius(r1, r1), dmin);
  const double c12 = wetdem::liquid_bridge::lubrication_dashpot(mu, effective_radius(r1, r2), dmin);
  const double c1w =
      wetdem::liquid_bridge::lubrication_dashpot(mu, effective_radius(r1, 0.0), dmin);
  EXPECT_NEAR(c11 * dt / effective_mass(m1, m1), 1.8, 0.01);
  EXPECT_NEAR(c12 * dt / effective_mass(m1, m2), 1.8, 0.01);
  // sphere-wall: R* = r, m* = m -> twice the pair value, above the explicit limit 2
  EXPECT_NEAR(c1w * dt / effective_mass(m1, 0.0), 3.6, 0.02);
  EXPECT_GT(dt, dashpot_critical_step(c1w, m1));
  EXPECT_LT(dt, dashpot_critical_step(c11, effective_mass(m1, m1)));
}

TEST(CriticalTimestep, BridgeDashpotBoundsTheKernelsViscousForce)
{
  // The check's c = 6 pi mu R*^2/d_min must be the supremum of F_v/v_n of the paper's term
  // (kernels/liquid_bridge_toroidal.h) over neck radii rho2 and gaps d.
  const double r1 = 1e-3, r2 = 2e-3, mu = 0.1, dmin = 1e-5;
  const auto p = wetdem::liquid_bridge::make_params(r1, 1.0 / r2, 0.0, 0.02, mu, dmin);
  const double c = wetdem::liquid_bridge::lubrication_dashpot(mu, effective_radius(r1, r2), dmin);
  double best = 0.0;
  for (double rho2 : {1e-5, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 1e-1})
    for (double d : {0.0, 1e-6, 1e-5, 2e-5, 1e-4}) {
      const double slope = wetdem::liquid_bridge::viscous_force(p, rho2, d, 1.0);
      EXPECT_LE(slope, c * (1.0 + 1e-12)) << "rho2=" << rho2 << " d=" << d;
      if (slope > best) best = slope;
    }
  EXPECT_GT(best, 0.99 * c);  // reached for a wide neck at d <= d_min
}

TEST(CriticalTimestep, SkinTravel)
{
  // 1 m/s relative approach, 0.1 mm skin, list checked every step: 1e-4 s
  EXPECT_NEAR(skin_travel_critical_step(1e-4, 1.0, 1), 1e-4, 1e-18);
  EXPECT_NEAR(skin_travel_critical_step(1e-4, 1.0, 10), 1e-5, 1e-18);
  EXPECT_TRUE(std::isinf(skin_travel_critical_step(1e-4, 0.0, 1)));
}

TEST(CriticalTimestep, LimitFraction)
{
  const Limit l{1e-4, 0.2};
  EXPECT_NEAR(l.safe_dt(), 2e-5, 1e-20);
  EXPECT_FALSE(l.violated(2e-5));
  EXPECT_TRUE(l.violated(2.1e-5));
  EXPECT_NEAR(l.ratio(5e-5), 0.5, 1e-15);
}

TEST(CriticalTimestep, LimitIgnoresRoundOffButNotAnExcess)
{
  // dt set to exactly 0.2 t_crit by another formula: a few ulps above safe_dt() pass,
  // one part in a million above does not
  const Limit l{4.11007e-4, 0.2};
  const double at = l.safe_dt();
  EXPECT_FALSE(l.violated(std::nextafter(std::nextafter(at, 1.0), 1.0)));
  EXPECT_FALSE(l.violated(at * (1.0 + 1e-12)));
  EXPECT_TRUE(l.violated(at * (1.0 + 1e-6)));
}
