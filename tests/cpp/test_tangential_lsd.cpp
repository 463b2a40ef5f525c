// Tangential element of the lsd model.
//  - the spring keeps its length when the contact plane turns (stock LIGGGHTS projects only);
//  - on sliding |F_t| = mu |F_n| and the spring is reset consistently;
//  - a sphere launched sliding without spin on a plane starts rolling at t = 2 v0 / (7 mu g)
//    with speed 5 v0 / 7 (textbook rigid-body result for a solid sphere, I = 2/5 m R^2).
#include <gtest/gtest.h>
#include <cmath>
#include "lsd_test_sim.h"

namespace {

using wetdem::lsd::dot3;

TEST(TangentialLSD, SpringKeepsItsLengthWhenTheContactPlaneTurns)
{
  double xi[3] = {2e-6, 0.0, 0.0};
  const double len0 = std::sqrt(dot3(xi, xi));
  // turn the normal from +z by 90 degrees about y in 1-degree steps
  for (int k = 1; k <= 90; ++k) {
    const double a = k * M_PI / 180.0;
    const double n[3] = {std::sin(a), 0.0, std::cos(a)};
    wetdem::lsd::rotate_into_plane(xi, n);
    EXPECT_NEAR(dot3(xi, n), 0.0, 1e-20);
  }
  EXPECT_NEAR(std::sqrt(dot3(xi, xi)), len0, 1e-12 * len0);
  // the spring turned with the plane: it now points along -z
  EXPECT_NEAR(xi[2], -len0, 1e-12 * len0);
}

TEST(TangentialLSD, SpringKeepsItsLengthOverManySmallTurns)
{
  // 20000 turns of 5e-5 rad (x = sin^2 ~ 2.5e-9: the series branch of the rescale)
  double xi[3] = {1e-6, 0.0, 0.0};
  const double len0 = 1e-6;
  const int N = 20000;
  const double da = 5e-5;
  for (int k = 1; k <= N; ++k) {
    const double a = k * da;
    const double n[3] = {std::sin(a), 0.0, std::cos(a)};
    wetdem::lsd::rotate_into_plane(xi, n);
  }
  // round-off accumulates ~1e-16 per turn; projection alone would lose N x/2 = 2.5e-5
  EXPECT_NEAR(std::sqrt(dot3(xi, xi)), len0, 1e-10 * len0);
  // direction: perpendicular to the final normal, in the x-z plane
  const double a = N * da;
  EXPECT_NEAR(xi[0], len0 * std::cos(a), 1e-9 * len0);
  EXPECT_NEAR(xi[2], -len0 * std::sin(a), 1e-9 * len0);
}

TEST(TangentialLSD, SlidingForceIsCappedAndTheSpringResetConsistently)
{
  const auto m = wetdem::TangentialLSD::make(2000.0, 0.35, 0.1);
  const double n[3] = {0, 0, 1};
  const double vt[3] = {0.3, -0.4, 0.0};
  double xi[3] = {1e-4, 0.0, 0.0};
  const double Fn = 0.02, gt = 0.01, dt = 1e-6;
  double F[3];
  const bool sliding = m.step(xi, n, vt, Fn, gt, dt, F);
  ASSERT_TRUE(sliding);
  EXPECT_NEAR(std::sqrt(dot3(F, F)), 0.35 * Fn, 1e-15);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(-m.kt * xi[k] - gt * vt[k], F[k], 1e-15);
  // below the cap the element is a plain spring-dashpot
  double xi2[3] = {1e-7, 0.0, 0.0};
  const double vs[3] = {1e-4, 0.0, 0.0};
  ASSERT_FALSE(m.step(xi2, n, vs, Fn, gt, dt, F));
  EXPECT_NEAR(F[0], -m.kt * (1e-7 + 1e-4 * dt) - gt * 1e-4, 1e-15);
}

TEST(TangentialLSD, ContactStampTellsContinuingFromNewContacts)
{
  using wetdem::lsd::contact_continues;
  using wetdem::lsd::contact_stamp;
  EXPECT_FALSE(contact_continues(0.0, 0.0));                    // zeroed history at the setup step
  EXPECT_FALSE(contact_continues(0.0, 1.0));                    // zeroed history at step 1
  EXPECT_TRUE(contact_continues(contact_stamp(10.0), 11.0));    // written at step 10, now 11
  EXPECT_TRUE(contact_continues(contact_stamp(11.0), 11.0));    // written already at step 11
  EXPECT_FALSE(contact_continues(contact_stamp(9.0), 11.0));    // missed step 10
  EXPECT_FALSE(contact_continues(contact_stamp(5.0), 1000.0));  // broke long ago
  EXPECT_FALSE(contact_continues(contact_stamp(1000.0), 5.0));  // after reset_timestep
  EXPECT_TRUE(contact_continues(contact_stamp(0.0), 1.0));      // written at the setup step 0
}

TEST(TangentialLSD, FrictionZeroGivesNoForceAndLeavesTheSpringAlone)
{
  const auto off = wetdem::TangentialLSD::make(1000.0, 0.0, 0.2);
  const double n[3] = {0, 0, 1}, vt[3] = {0.3, -0.4, 0.0};
  double xi[3] = {1e-6, -2e-6, 0.0};
  double F[3] = {1, 1, 1};
  EXPECT_FALSE(off.step(xi, n, vt, 0.02, 0.01, 1e-6, F));
  for (int k = 0; k < 3; ++k) EXPECT_EQ(F[k], 0.0) << k;
  EXPECT_EQ(xi[0], 1e-6);
  EXPECT_EQ(xi[1], -2e-6);
  EXPECT_EQ(xi[2], 0.0);
}

TEST(TangentialLSD, ZeroDampingRatioLeavesThePureSpring)
{
  const double kt = 1000.0, dt = 1e-6;
  const auto m = wetdem::TangentialLSD::make(kt, 0.3, 0.0);
  const double n[3] = {0, 0, 1}, vt[3] = {0.3, -0.4, 0.0};
  double xi[3] = {1e-6, -2e-6, 0.0};
  double F[3];
  // gamma_t of the contact is 0 for any mass; below the cap F = -k_t (xi + v_t dt)
  const double gt = m.gamma(1e-5);
  EXPECT_EQ(gt, 0.0);
  EXPECT_FALSE(m.step(xi, n, vt, 1.0, gt, dt, F));
  EXPECT_NEAR(F[0], -kt * (1e-6 + 0.3 * dt), 1e-15);
  EXPECT_NEAR(F[1], -kt * (-2e-6 - 0.4 * dt), 1e-15);
  EXPECT_EQ(F[2], 0.0);
}

TEST(TangentialLSD, SlidingSphereStartsRollingAtTheAnalyticTimeAndSpeed)
{
  lsdsim::SphereOnWall sim;
  const double kn = 1e5, mu = 0.3, g = 9.81, v0 = 0.1;
  sim.s = lsdsim::Sphere::make(1e-3, 2500.0);
  sim.law.normal = wetdem::NormalLSD::from_restitution(kn, 0.5);
  sim.law.tangential =
      wetdem::TangentialLSD::make(2.0 / 7.0 * kn, mu, wetdem::damping_ratio_from_restitution(0.5));
  const double tc = M_PI * std::sqrt(sim.s.m / kn);
  sim.dt = tc / 50.0;
  sim.settle_position();
  sim.s.v[0] = v0;
  sim.init();

  const double t_roll = 2.0 * v0 / (7.0 * mu * g);
  const double v_roll = 5.0 * v0 / 7.0;
  double t = 0.0, slip_prev = v0, t_cross = -1.0, v_cross = 0.0;
  while (t < 2.0 * t_roll) {
    sim.step();
    t += sim.dt;
    const double c = sim.s.R - 0.5 * sim.last.delta;
    const double slip = sim.s.v[0] - c * sim.s.w[1];  // contact-point velocity along x
    if (t_cross < 0.0 && slip <= 0.0) {
      const double f = slip_prev / (slip_prev - slip);
      t_cross = t - sim.dt + f * sim.dt;
      v_cross = sim.s.v[0];
    }
    slip_prev = slip;
  }
  ASSERT_GT(t_cross, 0.0);
  EXPECT_NEAR(t_cross, t_roll, 0.01 * t_roll);
  EXPECT_NEAR(v_cross, v_roll, 0.01 * v_roll);
  // rolling resistance off: it keeps rolling at 5 v0 / 7
  EXPECT_NEAR(sim.s.v[0], v_roll, 0.01 * v_roll);
}

}  // namespace
