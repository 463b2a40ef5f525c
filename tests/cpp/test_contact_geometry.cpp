// kernels/contact_geometry.h against the rigid-body mechanics of two solid spheres
// (I = 2/5 m r^2), written out here from Newton's laws for a free pair:
//  - the contact points respond to a tangential force F on i (-F on j) with
//    d(v_t)/dt = F (1/mi + 1/mj + ri^2/Ii + rj^2/Ij): tangential mass (2/7) m*;
//  - a couple M on i, -M on j changes w_i - w_j at M (1/Ii + 1/Ij): couple inertia (2/5) J;
//  - a wall is the limit mj, rj -> infinity.
#include <gtest/gtest.h>

#include <cmath>

#include "kernels/contact_geometry.h"

namespace {

using namespace wetdem::geometry;

const double kMi = 1.0e-5, kRi = 1e-3, kMj = 8.4e-5, kRj = 2e-3;

TEST(ContactGeometry, TangentialMassIsThatOfTheFreeContactPoints)
{
  const double Ii = 0.4 * kMi * kRi * kRi, Ij = 0.4 * kMj * kRj * kRj;
  const double mt = 1.0 / (1.0 / kMi + 1.0 / kMj + kRi * kRi / Ii + kRj * kRj / Ij);
  EXPECT_NEAR(tangential_mass(effective_mass(kMi, kMj)), mt, 1e-12 * mt);
}

TEST(ContactGeometry, CoupleInertiaIsThatOfTheRelativeSpin)
{
  const double Ii = 0.4 * kMi * kRi * kRi, Ij = 0.4 * kMj * kRj * kRj;
  const double Ic = 1.0 / (1.0 / Ii + 1.0 / Ij);
  const ContactGeometry g = sphere_contact(kMi, kRi, kMj, kRj);
  EXPECT_NEAR(kCoupleInertiaFactor * g.J, Ic, 1e-12 * Ic);
  // rolling inertia of Ai et al.: ((Ii + mi ri^2)^-1 + (Ij + mj rj^2)^-1)^-1
  const double Ir = 1.0 / (1.0 / (Ii + kMi * kRi * kRi) + 1.0 / (Ij + kMj * kRj * kRj));
  EXPECT_NEAR(kRollingInertiaFactor * g.J, Ir, 1e-12 * Ir);
}

TEST(ContactGeometry, WallIsTheLimitOfAnInfinitelyLargeHeavySphere)
{
  const ContactGeometry w = sphere_contact(kMi, kRi, 0.0, 0.0);
  const double big = 1e9;
  const ContactGeometry g = sphere_contact(kMi, kRi, big * big * big * kMi, big * kRi);
  EXPECT_DOUBLE_EQ(w.Rstar, kRi);
  EXPECT_DOUBLE_EQ(w.meff, kMi);
  EXPECT_DOUBLE_EQ(w.J, kMi * kRi * kRi);
  EXPECT_NEAR(g.Rstar, w.Rstar, 1e-8 * w.Rstar);
  EXPECT_NEAR(g.meff, w.meff, 1e-8 * w.meff);
  EXPECT_NEAR(g.J, w.J, 1e-8 * w.J);
  EXPECT_NEAR(sqrt_rolling_inertia(kMi, kRi, 0.0, 0.0, true), std::sqrt(w.J),
              1e-15 * std::sqrt(w.J));
}

TEST(ContactGeometry, PairFormsAreTheGeneralOnes)
{
  const ContactGeometry g = sphere_contact(kMi, kRi, kMj, kRj);
  EXPECT_NEAR(g.Rstar, 1.0 / (1.0 / kRi + 1.0 / kRj), 1e-15 * g.Rstar);
  EXPECT_NEAR(g.meff, 1.0 / (1.0 / kMi + 1.0 / kMj), 1e-15 * g.meff);
  EXPECT_DOUBLE_EQ(sqrt_rolling_inertia(kMi, kRi, kMj, kRj, false), std::sqrt(g.J));
}

}  // namespace
