// Rolling and twisting elements of the lsd model, checked against rigid-body mechanics of a solid
// sphere (I = 2/5 m R^2) on a plane, R* = R, N = m g:
//  - rolling with the torque cap mu_r R N: deceleration (5/7) mu_r g, stop after 7 v0/(5 mu_r g);
//  - spinning about the normal with the cap mu_tw R N: stop after I w0/(mu_tw R N) = 0.4 R w0/(mu_tw g);
//  - on an incline it stays below tan(alpha) = mu_r and rolls above it with (5/7) g (sin a - mu_r cos a);
//  - released off equilibrium under a load below the slip limits, a sphere comes to its static
//    overlap and then does not creep; a small pile does not creep;
//  - mu = 0 gives no torque and leaves the history alone; zero damping leaves the pure spring;
//  - an oblique collision of unequal spinning spheres with all four elements: the energy never
//    rises, and every element stays below its cap at every step.
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include "lsd_test_sim.h"

namespace {

using lsdsim::Sphere;

const double kG = 9.81;
const double kKn = 1e5;  // N/m
const double kE = 0.5;   // normal restitution (sets all default damping ratios)

lsdsim::Law full_law(double mu_s, double mu_r, double mu_tw)
{
  const double z = wetdem::damping_ratio_from_restitution(kE);
  lsdsim::Law law;
  law.normal = wetdem::NormalLSD::from_restitution(kKn, kE);
  law.tangential = wetdem::TangentialLSD::make(2.0 / 7.0 * kKn, mu_s, z);
  law.rolling = wetdem::RollingLSD::make(kKn, mu_r, 2.25, z, mu_tw, 2.25, z);
  return law;
}

lsdsim::SphereOnWall sphere_on_plane(const lsdsim::Law &law)
{
  lsdsim::SphereOnWall sim;
  sim.s = Sphere::make(1e-3, 2500.0);
  sim.law = law;
  sim.dt = M_PI * std::sqrt(sim.s.m / kKn) / 50.0;
  sim.settle_position();
  return sim;
}

// One step of the rolling/twisting kernel for a contact with R* = 1 mm, sqrt(J) = 1e-5, F_n = 1 N,
// rotation rate w (rolling part along x, twisting part along the normal z).
struct TorqueStep {
  double th[3] = {1e-4, -2e-4, 0.0};  // rolling history before the step
  double tw = 3e-4;                   // twisting history before the step
  double M[3] = {1, 1, 1};
};

TorqueStep torque_step(const wetdem::RollingLSD &m)
{
  TorqueStep s;
  const double n[3] = {0, 0, 1}, w[3] = {2.0, 0.0, 5.0};
  const double R = 1e-3;
  m.step(s.th, s.tw, n, w, R, 1.0 / (R * R), 1e-5, 1.0, 1e-6, s.M);
  return s;
}

TEST(RollingLSD, ZeroFrictionGivesNoTorqueAndLeavesTheHistoriesAlone)
{
  const TorqueStep before;
  // both off
  const TorqueStep off = torque_step(wetdem::RollingLSD::make(kKn, 0.0, 2.25, 0.2, 0.0, 2.25, 0.2));
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(off.M[k], 0.0) << k;
    EXPECT_EQ(off.th[k], before.th[k]) << k;
  }
  EXPECT_EQ(off.tw, before.tw);
  // rolling off: no torque across the normal, rolling history untouched
  const TorqueStep twist =
      torque_step(wetdem::RollingLSD::make(kKn, 0.0, 2.25, 0.2, 0.1, 2.25, 0.2));
  EXPECT_EQ(twist.M[0], 0.0);
  EXPECT_EQ(twist.M[1], 0.0);
  EXPECT_NE(twist.M[2], 0.0);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(twist.th[k], before.th[k]) << k;
  // twisting off: no torque along the normal, twisting history untouched
  const TorqueStep roll =
      torque_step(wetdem::RollingLSD::make(kKn, 0.1, 2.25, 0.2, 0.0, 2.25, 0.2));
  EXPECT_EQ(roll.M[2], 0.0);
  EXPECT_NE(roll.M[0], 0.0);
  EXPECT_EQ(roll.tw, before.tw);
}

TEST(RollingLSD, ZeroDampingRatiosLeaveThePureSprings)
{
  const double mu = 0.1, R = 1e-3, dt = 1e-6;
  const TorqueStep before;
  const TorqueStep s = torque_step(wetdem::RollingLSD::make(kKn, mu, 2.25, 0.0, mu, 2.25, 0.0));
  // below the caps mu R* F_n: M = -k (theta + w dt), k = 2.25 mu^2 R*^2 k_n
  const double k = 2.25 * mu * mu * R * R * kKn;
  EXPECT_NEAR(s.M[0], -k * (before.th[0] + 2.0 * dt), 1e-12 * k);
  EXPECT_NEAR(s.M[1], -k * before.th[1], 1e-12 * k);
  EXPECT_NEAR(s.M[2], -k * (before.tw + 5.0 * dt), 1e-12 * k);
}

TEST(RollingLSD, RollingSphereDeceleratesAtTheCapRateAndStops)
{
  const double mu_r = 0.05, v0 = 0.05;
  auto sim = sphere_on_plane(full_law(0.5, mu_r, 0.0));
  sim.s.v[0] = v0;
  sim.s.w[1] = v0 / (sim.s.R - 0.5 * sim.s.m * kG / kKn);  // rolling without slip
  sim.init();
  const double a_expected = 5.0 / 7.0 * mu_r * kG;
  const double t_stop = v0 / a_expected;
  double t = 0.0, v1 = 0.0, v2 = 0.0;
  const double t1 = 0.2 * t_stop, t2 = 0.8 * t_stop;
  bool got1 = false, got2 = false;
  while (t < 1.3 * t_stop) {
    sim.step();
    t += sim.dt;
    if (!got1 && t >= t1) {
      v1 = sim.s.v[0];
      got1 = true;
    }
    if (!got2 && t >= t2) {
      v2 = sim.s.v[0];
      got2 = true;
    }
  }
  const double a_measured = (v1 - v2) / (t2 - t1);
  EXPECT_NEAR(a_measured, a_expected, 0.01 * a_expected);
  // stopped: speed below 0.1 % of v0 after 1.3 t_stop
  EXPECT_LT(std::fabs(sim.s.v[0]), 1e-3 * v0);
}

TEST(RollingLSD, SpinAboutTheNormalStopsAfterTheTwistingCapTime)
{
  const double mu_tw = 0.05, w0 = 10.0;
  auto sim = sphere_on_plane(full_law(0.5, 0.0, mu_tw));
  sim.s.w[2] = w0;
  sim.init();
  const double t_expected = 0.4 * sim.s.R * w0 / (mu_tw * kG);
  double t = 0.0, w_prev = w0, t_cross = -1.0;
  while (t < 1.5 * t_expected && t_cross < 0.0) {
    sim.step();
    t += sim.dt;
    if (sim.s.w[2] <= 0.0) t_cross = t - sim.dt + sim.dt * w_prev / (w_prev - sim.s.w[2]);
    w_prev = sim.s.w[2];
  }
  ASSERT_GT(t_cross, 0.0);
  EXPECT_NEAR(t_cross, t_expected, 0.01 * t_expected);
}

// Sphere on a plane tilted by alpha (gravity tilted instead of the plane).
struct InclineRun {
  double x_early, x_late, v_late, a_measured;
};

InclineRun incline(double alpha, double mu_r)
{
  auto sim = sphere_on_plane(full_law(0.5, mu_r, mu_r));
  sim.g[0] = kG * std::sin(alpha);
  sim.g[2] = -kG * std::cos(alpha);
  sim.settle_position();
  sim.init();
  InclineRun r{0, 0, 0, 0};
  const long n1 = 100000, n2 = 300000;
  double v_a = 0, v_b = 0;
  for (long it = 1; it <= n2; ++it) {
    sim.step();
    if (it == n1) {
      r.x_early = sim.s.x[0];
      v_a = sim.s.v[0];
    }
  }
  r.x_late = sim.s.x[0];
  v_b = sim.s.v[0];
  r.v_late = v_b;
  r.a_measured = (v_b - v_a) / ((n2 - n1) * sim.dt);
  return r;
}

TEST(RollingLSD, InclineBelowTheRollingResistanceAngleHoldsAboveItRolls)
{
  const double mu_r = 0.1;
  const double alpha_c = std::atan(mu_r);
  const InclineRun hold = incline(0.8 * alpha_c, mu_r);
  EXPECT_LT(std::fabs(hold.x_late - hold.x_early), 1e-9);
  EXPECT_LT(std::fabs(hold.v_late), 1e-7);

  const double alpha = 1.25 * alpha_c;
  const InclineRun roll = incline(alpha, mu_r);
  const double a_expected = 5.0 / 7.0 * kG * (std::sin(alpha) - mu_r * std::cos(alpha));
  EXPECT_NEAR(roll.a_measured, a_expected, 0.01 * a_expected);
}

TEST(RollingLSD, SphereReleasedUnderALoadBelowTheSlipLimitsComesToRestAndDoesNotCreep)
{
  // gravity tilted by alpha, tan(alpha) = mu_r / 2: the tangential spring carries m g sin(alpha)
  // and the rolling spring its torque, both below their caps; released touching (delta = 0),
  // off its equilibrium overlap delta_s = m g cos(alpha) / k_n
  const double mu_r = 0.1, alpha = std::atan(0.5 * mu_r);
  auto sim = sphere_on_plane(full_law(0.35, mu_r, mu_r));
  sim.g[0] = kG * std::sin(alpha);
  sim.g[2] = -kG * std::cos(alpha);
  sim.s.x[2] = sim.s.R;
  sim.init();
  const double delta_s = sim.s.m * kG * std::cos(alpha) / kKn;
  for (long it = 0; it < 300000; ++it) sim.step();  // ~400 decay times of the slowest mode
  EXPECT_NEAR(sim.s.x[2], sim.s.R - delta_s, 1e-3 * delta_s);
  const double x0[3] = {sim.s.x[0], sim.s.x[1], sim.s.x[2]};
  for (long it = 0; it < 1000000; ++it) sim.step();
  // a spring that relaxed (e.g. a contact taken as new) would let it creep down the slope at
  // m g sin(alpha) / gamma_t ~ 4e-5 m/s
  for (int k = 0; k < 3; ++k)
    EXPECT_LT(std::fabs(sim.s.x[k] - x0[k]), 1e-3 * delta_s) << "axis " << k;
}

TEST(RollingLSD, SmallPileDoesNotCreep)
{
  // three touching spheres on the plane and one on top of them (a tetrahedron)
  const lsdsim::Law law = full_law(0.5, 0.1, 0.1);
  const double R = 1e-3;
  std::vector<Sphere> s(4, Sphere::make(R, 2500.0));
  const double zb = R - 1.333 * s[0].m * kG / kKn;
  for (int k = 0; k < 3; ++k) {
    const double a = 2.0 * M_PI * k / 3.0;
    const double rc = 2.0 * R / std::sqrt(3.0);
    s[k].x[0] = rc * std::cos(a);
    s[k].x[1] = rc * std::sin(a);
    s[k].x[2] = zb;
  }
  s[3].x[2] = zb + 2.0 * R * std::sqrt(2.0 / 3.0);
  const double g[3] = {0, 0, -kG}, p0[3] = {0, 0, 0}, nz[3] = {0, 0, 1};
  const double dt = M_PI * std::sqrt(s[0].m / kKn) / 50.0;
  std::vector<lsdsim::History> hw(4), hp(6);
  auto forces = [&]() {
    for (auto &b : s) lsdsim::zero_forces(b, g);
    int c = 0;
    for (int i = 0; i < 4; ++i) {
      lsdsim::contact(law, hw[i], s[i], nullptr, dt, p0, nz);
      for (int j = i + 1; j < 4; ++j) lsdsim::contact(law, hp[c++], s[i], &s[j], dt);
    }
  };
  auto step = [&]() {
    for (auto &b : s) {
      lsdsim::half_kick(b, dt);
      lsdsim::drift(b, dt);
    }
    forces();
    for (auto &b : s) lsdsim::half_kick(b, dt);
  };
  forces();
  for (long it = 0; it < 200000; ++it) step();  // settle
  std::vector<Sphere> ref = s;
  for (long it = 0; it < 1000000; ++it) step();
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_LT(std::fabs(s[i].x[k] - ref[i].x[k]), 1e-9) << "sphere " << i << " axis " << k;
  // it is a pile: the top sphere still rests on the others
  EXPECT_GT(s[3].x[2], s[0].x[2] + 1.5 * R);
}

// What the contact code controls in an oblique collision of unequal spinning spheres with all
// four elements (the harness applies forces and torques and conserves momentum by itself): the
// energy (kinetic + the four springs') never rises above its start, ends lower, and every step
// keeps |F_t| <= mu_s |F_n|, |M_r| <= mu_r R* |F_n|, |M_tw| <= mu_tw R* |F_n|, so the
// tangential impulse is at most mu_s times the normal impulse.
TEST(RollingLSD, ObliqueCollisionDissipatesAndKeepsEveryElementBelowItsCap)
{
  const double mu_s = 0.35, mu = 0.05;
  const lsdsim::Law law = full_law(mu_s, mu, mu);
  Sphere a = Sphere::make(1e-3, 2500.0), b = Sphere::make(2e-3, 2500.0);
  a.x[0] = -3.2e-3;
  a.x[1] = 1.1e-3;
  a.x[2] = 0.2e-3;
  a.v[0] = 0.4;
  a.v[1] = -0.05;
  a.w[0] = 30.0;
  a.w[1] = -20.0;
  a.w[2] = 50.0;
  b.v[0] = -0.1;
  b.w[2] = -15.0;
  b.w[1] = 10.0;
  const double g[3] = {0, 0, 0};
  const double dt = M_PI * std::sqrt(a.m / kKn) / 200.0;
  lsdsim::History h;
  lsdsim::ContactResult c;
  auto energy = [&]() {
    double e = 0.0;
    for (const Sphere *s : {&a, &b})
      e += 0.5 * s->m * lsdsim::dot3(s->v, s->v) + 0.5 * s->I * lsdsim::dot3(s->w, s->w);
    if (!c.touching) return e;
    const double R2 = c.Reff * c.Reff;
    return e + 0.5 * kKn * c.delta * c.delta + 0.5 * law.tangential.kt * lsdsim::dot3(h.xi, h.xi) +
           0.5 * law.rolling.kr_R2 * R2 * lsdsim::dot3(h.th, h.th) +
           0.5 * law.rolling.ktw_R2 * R2 * h.tw * h.tw;
  };
  auto forces = [&]() {
    lsdsim::zero_forces(a, g);
    lsdsim::zero_forces(b, g);
    c = lsdsim::contact(law, h, a, &b, dt);
  };
  forces();
  const double E0 = energy();
  double E_max = E0, J_n = 0.0, J_t[3] = {0, 0, 0};
  long touching_steps = 0;
  int slid = 0;
  for (long it = 0; it < 20000; ++it) {
    lsdsim::half_kick(a, dt);
    lsdsim::half_kick(b, dt);
    lsdsim::drift(a, dt);
    lsdsim::drift(b, dt);
    forces();
    lsdsim::half_kick(a, dt);
    lsdsim::half_kick(b, dt);
    E_max = std::max(E_max, energy());
    if (!c.touching) continue;
    ++touching_steps;
    slid |= c.sliding;
    double n[3] = {a.x[0] - b.x[0], a.x[1] - b.x[1], a.x[2] - b.x[2]};
    const double len = std::sqrt(lsdsim::dot3(n, n));
    for (double &x : n) x /= len;
    const double Fn = std::fabs(c.Fn), Mtw = lsdsim::dot3(c.M, n);
    double Mr[3];
    for (int k = 0; k < 3; ++k) Mr[k] = c.M[k] - Mtw * n[k];
    const double tol = 1.0 + 1e-12;
    ASSERT_LE(std::sqrt(lsdsim::dot3(c.Ft, c.Ft)), tol * mu_s * Fn) << "step " << it;
    ASSERT_LE(std::sqrt(lsdsim::dot3(Mr, Mr)), tol * mu * c.Reff * Fn) << "step " << it;
    ASSERT_LE(std::fabs(Mtw), tol * mu * c.Reff * Fn) << "step " << it;
    J_n += Fn * dt;
    for (int k = 0; k < 3; ++k) J_t[k] += c.Ft[k] * dt;
  }
  EXPECT_GT(touching_steps, 100);  // the spheres did collide
  EXPECT_NE(slid, 0);              // and at least one slider was active
  EXPECT_LE(std::sqrt(lsdsim::dot3(J_t, J_t)), mu_s * J_n);
  // velocity Verlet's energy error of the undamped part is O((omega dt)^2) ~ 2.5e-4 of the
  // contact's energy; the dampers and sliders remove far more
  EXPECT_LE(E_max, E0 * (1.0 + 1e-4));
  EXPECT_LT(energy(), 0.99 * E0);
}

}  // namespace
