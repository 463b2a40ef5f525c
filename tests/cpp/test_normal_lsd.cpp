// Normal element of the lsd model: a head-on collision integrated with velocity Verlet must give
// back the input restitution e and the analytic duration of the damped linear oscillator,
//   t_c = pi / sqrt(k_n/m* - (gamma_n / 2m*)^2),
// for sphere-sphere (2+2 mm, 2+4 mm) and sphere-wall; e = 1 conserves energy with an O(dt^2) error.
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include "lsd_test_sim.h"

namespace {

using lsdsim::Sphere;

struct Collision {
  double e_measured;
  double duration;
  double energy_error;  // max over the collision of |E(t) - E0| / E0, E = kinetic + k delta^2/2
};

// Two spheres of radii R1, R2 (R2 <= 0: a wall) approach head-on at relative speed v0.
Collision collide(double R1, double R2, double kn, double e, double steps_per_contact)
{
  const double rho = 2500.0;
  Sphere a = Sphere::make(R1, rho), b;
  const bool wall = R2 <= 0.0;
  if (!wall) b = Sphere::make(R2, rho);
  const double meff = wall ? a.m : a.m * b.m / (a.m + b.m);
  lsdsim::Law law;
  law.normal = wetdem::NormalLSD::from_restitution(kn, e);
  const double gam = law.normal.gamma(meff);
  const double tc = M_PI / std::sqrt(kn / meff - std::pow(gam / (2 * meff), 2));
  const double dt = tc / steps_per_contact;

  const double v0 = 0.5;
  // start with a small gap, moving along x
  a.x[0] = 0.0;
  a.v[0] = wall ? -v0 : v0;
  if (!wall) {
    b.x[0] = R1 + R2 + 1e-3 * v0 * tc;
    b.v[0] = 0.0;
  } else {
    a.x[0] = R1 + 1e-3 * v0 * tc;
  }
  const double p0[3] = {0, 0, 0}, nx[3] = {1, 0, 0}, g[3] = {0, 0, 0};
  lsdsim::History h;
  auto forces = [&]() {
    lsdsim::zero_forces(a, g);
    if (!wall) lsdsim::zero_forces(b, g);
    return wall ? lsdsim::contact(law, h, a, nullptr, dt, p0, nx)
                : lsdsim::contact(law, h, a, &b, dt);
  };
  auto energy = [&](double delta) {
    double E = 0.5 * a.m * lsdsim::dot3(a.v, a.v);
    if (!wall) E += 0.5 * b.m * lsdsim::dot3(b.v, b.v);
    if (delta > 0.0) E += 0.5 * kn * delta * delta;
    return E;
  };
  const double E0 = energy(0.0);

  lsdsim::ContactResult c = forces();
  bool started = false;
  double t = 0.0, t_start = 0.0, d_prev = c.delta, t_prev = 0.0;
  Collision out{0, 0, 0};
  for (long it = 0; it < 100000000L; ++it) {
    lsdsim::half_kick(a, dt);
    if (!wall) lsdsim::half_kick(b, dt);
    lsdsim::drift(a, dt);
    if (!wall) lsdsim::drift(b, dt);
    t += dt;
    c = forces();
    lsdsim::half_kick(a, dt);
    if (!wall) lsdsim::half_kick(b, dt);
    out.energy_error = std::max(out.energy_error, std::fabs(energy(c.delta) - E0) / E0);
    if (!started && c.delta > 0.0) {
      started = true;
      t_start = t_prev + (t - t_prev) * (0.0 - d_prev) / (c.delta - d_prev);
    }
    if (started && c.delta <= 0.0) {
      const double t_end = t_prev + (t - t_prev) * (0.0 - d_prev) / (c.delta - d_prev);
      out.duration = t_end - t_start;
      // e = separation speed / approach speed (both along x)
      const double vsep = wall ? a.v[0] : (b.v[0] - a.v[0]);
      out.e_measured = vsep / v0;
      return out;
    }
    d_prev = c.delta;
    t_prev = t;
  }
  ADD_FAILURE() << "collision did not end";
  return out;
}

struct Case {
  double R1, R2;
  const char *name;
};

const Case kCases[] = {{1e-3, 1e-3, "2+2 mm"}, {1e-3, 2e-3, "2+4 mm"}, {1e-3, -1.0, "2 mm + wall"}};

TEST(NormalLSD, RestitutionAndDurationMatchTheDampedOscillator)
{
  const double kn = 1e4;  // N/m
  for (const Case &cs : kCases)
    for (double e : {0.3, 0.7, 0.95}) {
      const double rho = 2500.0;
      const double m1 = rho * 4.0 / 3.0 * M_PI * std::pow(cs.R1, 3);
      const double meff = cs.R2 > 0 ? m1 * (rho * 4.0 / 3.0 * M_PI * std::pow(cs.R2, 3)) /
                                          (m1 + rho * 4.0 / 3.0 * M_PI * std::pow(cs.R2, 3))
                                    : m1;
      // independent expectation: damped oscillator with damping ratio from e,
      // ln e = -pi zeta / sqrt(1 - zeta^2)  <=>  zeta = -ln e / sqrt(pi^2 + ln^2 e)
      const double zeta = -std::log(e) / std::sqrt(M_PI * M_PI + std::log(e) * std::log(e));
      const double w0 = std::sqrt(kn / meff);
      const double tc_expected = M_PI / (w0 * std::sqrt(1.0 - zeta * zeta));
      const Collision c = collide(cs.R1, cs.R2, kn, e, 2000.0);
      EXPECT_NEAR(c.e_measured, e, 0.005 * e) << cs.name << " e=" << e;
      EXPECT_NEAR(c.duration, tc_expected, 0.01 * tc_expected) << cs.name << " e=" << e;
    }
}

TEST(NormalLSD, ElasticCollisionConservesEnergyWithSecondOrderError)
{
  for (const Case &cs : kCases) {
    const Collision coarse = collide(cs.R1, cs.R2, 1e4, 1.0, 2000.0);
    const Collision fine = collide(cs.R1, cs.R2, 1e4, 1.0, 4000.0);
    EXPECT_LT(coarse.energy_error, 1e-6) << cs.name;
    EXPECT_LT(fine.energy_error, 1e-6) << cs.name;
    EXPECT_NEAR(coarse.e_measured, 1.0, 1e-6) << cs.name;
    // halving dt divides the error by ~4 (velocity Verlet is second order)
    const double ratio = coarse.energy_error / fine.energy_error;
    EXPECT_GT(ratio, 3.0) << cs.name;
    EXPECT_LT(ratio, 5.0) << cs.name;
  }
}

TEST(NormalLSD, DampingRatioInvertsTheRestitutionRelation)
{
  for (double e : {0.05, 0.3, 0.7, 0.95, 1.0}) {
    const double z = wetdem::damping_ratio_from_restitution(e);
    // e = exp(-pi zeta / sqrt(1 - zeta^2)) for the linear oscillator
    EXPECT_NEAR(std::exp(-M_PI * z / std::sqrt(1.0 - z * z)), e, 1e-12);
  }
}

}  // namespace
