// kernels/lsd_coefficients.h (the defaults and the mapping properties -> coefficients, shared by
// the adapters and fix check/timestep/lsd) and kernels/lsd_timestep.h (the steps the check
// reports), against closed forms derived here:
//  - default k_t = (2/7) k_n with zeta_t = zeta_n on the tangential mass (2/7) m* is the normal
//    oscillator again: equal critical steps;
//  - a changed default (or the same value given as a property) changes the coefficients the
//    model runs with and the step the check reports in the same way, and the step is that of
//    the oscillator sqrt(k/m), zeta computed by hand;
//  - the rolling spring-dashpot on the couple inertia (2/5) J: omega = sqrt(c_r mu_r^2 R*^2 k_n /
//    (0.4 J)), zeta = zeta_r sqrt(1.4 / 0.4) (its dashpot is scaled with (7/5) J);
//  - mu = 0 switches an element off: no step limit from it.
#include <gtest/gtest.h>

#include <cmath>

#include "kernels/critical_timestep.h"
#include "kernels/lsd_coefficients.h"
#include "kernels/lsd_timestep.h"

namespace {

using wetdem::LsdDefaults;
using wetdem::LsdPairProperties;
using wetdem::geometry::ContactGeometry;

const double kKn = 1e4, kE = 0.3;

LsdPairProperties glass(double mu_s, double mu_r)
{
  LsdPairProperties p;
  p.kn = kKn;
  p.e = kE;
  p.mu_s = mu_s;
  p.mu_r = mu_r;
  return p;
}

ContactGeometry bead_pair()
{
  // 2 mm and 4 mm glass beads
  const double rho = 2500.0, ri = 1e-3, rj = 2e-3;
  const double mi = rho * 4.0 / 3.0 * M_PI * ri * ri * ri,
               mj = rho * 4.0 / 3.0 * M_PI * rj * rj * rj;
  return wetdem::geometry::sphere_contact(mi, ri, mj, rj);
}

double zeta_n() { return -std::log(kE) / std::sqrt(M_PI * M_PI + std::log(kE) * std::log(kE)); }

TEST(LsdCoefficients, DefaultTangentialElementHasTheNormalElementsStep)
{
  const auto s =
      wetdem::lsd_critical_steps(wetdem::lsd_pair_coefficients(glass(0.35, 0.0)), bead_pair());
  EXPECT_NEAR(s.tangential, s.normal, 1e-12 * s.normal);
  const double omega = std::sqrt(kKn / bead_pair().meff);
  EXPECT_NEAR(s.normal, wetdem::timestep::oscillator_critical_step(omega, zeta_n()),
              1e-12 * s.normal);
}

TEST(LsdCoefficients, ChangedDefaultChangesTheModelAndTheCheckedStepAlike)
{
  LsdDefaults d;
  d.kt_over_kn = 0.5;
  const auto c_default = wetdem::lsd_pair_coefficients(glass(0.35, 0.0));
  const auto c_changed = wetdem::lsd_pair_coefficients(glass(0.35, 0.0), d);
  LsdPairProperties given = glass(0.35, 0.0);
  given.kt = {true, 0.5 * kKn};
  const auto c_given = wetdem::lsd_pair_coefficients(given);
  // what runs
  EXPECT_DOUBLE_EQ(c_default.tangential.kt, 2.0 / 7.0 * kKn);
  EXPECT_DOUBLE_EQ(c_changed.tangential.kt, 0.5 * kKn);
  EXPECT_DOUBLE_EQ(c_given.tangential.kt, 0.5 * kKn);
  // what is checked: the oscillator k_t on m_t = (2/7) m*, its damping ratio zeta_n
  const ContactGeometry g = bead_pair();
  const auto s_changed = wetdem::lsd_critical_steps(c_changed, g);
  const auto s_given = wetdem::lsd_critical_steps(c_given, g);
  const double omega = std::sqrt(0.5 * kKn / (2.0 / 7.0 * g.meff));
  const double expected = wetdem::timestep::oscillator_critical_step(omega, zeta_n());
  EXPECT_NEAR(s_changed.tangential, expected, 1e-12 * expected);
  EXPECT_DOUBLE_EQ(s_given.tangential, s_changed.tangential);
  EXPECT_LT(s_changed.tangential, 0.99 * wetdem::lsd_critical_steps(c_default, g).tangential);
}

TEST(LsdCoefficients, RollingAndTwistingStepsFollowTheirStiffnessDefaults)
{
  const double mu_r = 0.05;
  const ContactGeometry g = bead_pair();
  LsdDefaults d;
  d.rolling_stiffness = 9.0;  // 4x the default: the rolling step halves (undamped part)
  const auto s = wetdem::lsd_critical_steps(wetdem::lsd_pair_coefficients(glass(0.35, mu_r)), g);
  const auto s4 =
      wetdem::lsd_critical_steps(wetdem::lsd_pair_coefficients(glass(0.35, mu_r), d), g);
  const double I = 0.4 * g.J;
  const double zeta = zeta_n() * std::sqrt(1.4 / 0.4);
  for (double c : {2.25, 9.0}) {
    const double omega = std::sqrt(c * mu_r * mu_r * g.Rstar * g.Rstar * kKn / I);
    const double expected = wetdem::timestep::oscillator_critical_step(omega, zeta);
    EXPECT_NEAR(c == 2.25 ? s.rolling : s4.rolling, expected, 1e-12 * expected) << "c_r " << c;
  }
  // twisting: mu_tw defaults to mu_r, c_tw to 2.25: the same spring and inertia as rolling, a
  // dashpot scaled with (2/5) J instead of (7/5) J
  const double omega_tw = std::sqrt(2.25 * mu_r * mu_r * g.Rstar * g.Rstar * kKn / I);
  const double expected_tw = wetdem::timestep::oscillator_critical_step(omega_tw, zeta_n());
  EXPECT_NEAR(s.twisting, expected_tw, 1e-12 * expected_tw);
  EXPECT_DOUBLE_EQ(s4.twisting, s.twisting);  // c_r is not c_tw
}

TEST(LsdCoefficients, ZeroFrictionSwitchesTheElementAndItsStepLimitOff)
{
  LsdPairProperties p = glass(0.0, 0.05);
  p.mu_tw = {true, 0.0};
  const auto c = wetdem::lsd_pair_coefficients(p);
  const auto s = wetdem::lsd_critical_steps(c, bead_pair());
  EXPECT_FALSE(c.tangential.active());
  EXPECT_TRUE(c.rolling.rolling());
  EXPECT_FALSE(c.rolling.twisting());
  EXPECT_TRUE(std::isinf(s.tangential));
  EXPECT_TRUE(std::isinf(s.twisting));
  EXPECT_TRUE(std::isfinite(s.rolling));
}

TEST(LsdCoefficients, GivenDampingRatiosReplaceTheRestitutionDefault)
{
  LsdPairProperties p = glass(0.35, 0.05);
  p.zeta_t = {true, 0.0};
  p.zeta_r = {true, 0.0};
  p.zeta_tw = {true, 0.0};
  const auto c = wetdem::lsd_pair_coefficients(p);
  EXPECT_FALSE(c.tangential.damped());
  EXPECT_FALSE(c.rolling.damped());
  // undamped: the Verlet bound 2/omega
  const ContactGeometry g = bead_pair();
  const auto s = wetdem::lsd_critical_steps(c, g);
  EXPECT_NEAR(s.tangential, 2.0 / std::sqrt(2.0 / 7.0 * kKn / (2.0 / 7.0 * g.meff)),
              1e-12 * s.tangential);
}

}  // namespace
