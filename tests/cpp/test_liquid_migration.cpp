// GoogleTest for the liquid migration rules (contact_models/kernels/liquid_migration.h) on
// scenes computed by hand: two and three particles forming, sharing, rupturing and re-forming
// bridges. Expected volumes follow from the closed form phi = (1 - sqrt(3)/2)/2 of equal spheres
// and the split rules; the budget (films + bridges) is checked after every event, and the static
// film's Shi & McCarthy volume (kernels/liquid_bridge_volume.h) is recovered from full films.
#include "kernels/liquid_migration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "kernels/liquid_bridge_volume.h"

namespace lm = wetdem::liquid_migration;

namespace {

const double kR = 1e-3;                                               // m
const double kF0 = 0.01 * 4.0 / 3.0 * 3.14159265358979323846 * 1e-9;  // 1 % of a 1 mm sphere
const double kPhiEq = 0.5 * (1.0 - std::sqrt(3.0) / 2.0);             // equal spheres
const double kHuge = 1.0;                                             // no pendular cap [m^3]

lm::FilmSide side(double film, double phi, double demand) { return {film, phi, demand}; }

}  // namespace

TEST(FilmFraction, EqualSpheresAndAPlaneHaveTheirClosedForms)
{
  EXPECT_NEAR(lm::film_fraction(kR, 1.0 / kR), kPhiEq, 1e-16);
  EXPECT_DOUBLE_EQ(lm::film_fraction(kR, 0.0), 0.5);
}

TEST(FilmFraction, FullFilmsGiveTheStaticShiMcCarthyVolume)
{
  for (double rj : {1e-3, 2e-3, 5e-4}) {
    const double c = 0.03;
    const double vi = c * 4.0 / 3.0 * M_PI * kR * kR * kR, vj = c * 4.0 / 3.0 * M_PI * rj * rj * rj;
    const lm::Formation f = lm::form(side(vi, lm::film_fraction(kR, 1.0 / rj), 1.0 * 0.1),
                                     side(vj, lm::film_fraction(rj, 1.0 / kR), 0.1), kHuge);
    const double s = wetdem::liquid_bridge::shi_mccarthy_pair_volume(kR, rj, c);
    EXPECT_NEAR(f.volume, s, 1e-15 * s);
  }
}

// T1: two equal spheres with films F0 form a bridge and break it: each gives phi F0, each gets
// half back.
TEST(LiquidMigration, TwoEqualSpheresGiveAndGetBackTheSame)
{
  const lm::Formation f = lm::form(side(kF0, kPhiEq, kPhiEq), side(kF0, kPhiEq, kPhiEq), kHuge);
  EXPECT_NEAR(f.volume, 2.0 * kPhiEq * kF0, 1e-15 * kF0);
  EXPECT_NEAR(kF0 - f.take_a, 0.9330127018922193 * kF0, 1e-15 * kF0);
  const lm::Rupture r = lm::rupture(f.volume, kR, kR, 3.0);
  EXPECT_NEAR(kF0 - f.take_a + r.give_a, kF0, 1e-15 * kF0);
  EXPECT_NEAR(kF0 - f.take_b + r.give_b, kF0, 1e-15 * kF0);
}

// T2, T3: a wet and a dry sphere; each contact halves the films' difference by (1 - phi).
TEST(LiquidMigration, RepeatedContactsEvenOutTwoFilms)
{
  double a = kF0, b = 0.0;
  for (int n = 1; n <= 3; ++n) {
    const lm::Formation f = lm::form(side(a, kPhiEq, kPhiEq), side(b, kPhiEq, kPhiEq), kHuge);
    a -= f.take_a;
    b -= f.take_b;
    EXPECT_NEAR(a + b + f.volume, kF0, 1e-15 * kF0);  // the budget while bridged
    const lm::Rupture r = lm::rupture(f.volume, kR, kR, 3.0);
    a += r.give_a;
    b += r.give_b;
    EXPECT_NEAR(a + b, kF0, 1e-15 * kF0);
    EXPECT_NEAR(a - b, kF0 * std::pow(1.0 - kPhiEq, n), 1e-14 * kF0);
  }
}

// T4: a pendular cap V_max = phi F0 with films F0 and F0/2 scales both takes by 2/3.
TEST(LiquidMigration, ThePendularCapScalesBothTakesAndKeepsTheRestInTheFilms)
{
  const double vmax = kPhiEq * kF0;
  const lm::Formation f =
      lm::form(side(kF0, kPhiEq, kPhiEq), side(0.5 * kF0, kPhiEq, kPhiEq), vmax);
  EXPECT_DOUBLE_EQ(f.volume, vmax);
  EXPECT_NEAR(f.take_a, 2.0 / 3.0 * kPhiEq * kF0, 1e-15 * kF0);
  EXPECT_NEAR(f.take_b, 1.0 / 3.0 * kPhiEq * kF0, 1e-15 * kF0);
}

// T5: r = 1 and 2 mm, equal films F: phi_A = 0.127322, phi_B = 0.0285955; the r^3 split returns
// 1/9 and 8/9 of the bridge.
TEST(LiquidMigration, UnequalSpheresSplitByVolumeOrInHalves)
{
  const double ra = 1e-3, rb = 2e-3, F = kF0;
  const double pa = lm::film_fraction(ra, 1.0 / rb), pb = lm::film_fraction(rb, 1.0 / ra);
  EXPECT_NEAR(pa, 0.5 * (1.0 - std::sqrt(1.0 - 4.0 / 9.0)), 1e-16);
  EXPECT_NEAR(pb, 0.5 * (1.0 - std::sqrt(1.0 - 1.0 / 9.0)), 1e-16);
  const lm::Formation f = lm::form(side(F, pa, pa), side(F, pb, pb), kHuge);
  const lm::Rupture cubic = lm::rupture(f.volume, ra, rb, 3.0);
  EXPECT_NEAR(cubic.give_a, f.volume / 9.0, 1e-15 * F);
  EXPECT_NEAR(F - f.take_a + cubic.give_a, 0.890002 * F, 1e-6 * F);
  const lm::Rupture halves = lm::rupture(f.volume, ra, rb, 0.0);
  EXPECT_NEAR(halves.give_a, 0.5 * f.volume, 1e-16 * F);
  EXPECT_NEAR(F - f.take_a + halves.give_a, 0.950637 * F, 1e-6 * F);
}

// T7, T8: a wet sphere B forms bridges with two dry ones at once. With fractions adding to less
// than 1 each takes phi F (B keeps (1 - 2 phi) F = sqrt(3)/2 F); with fractions of 0.6 each
// (overlapping cones) each takes its share of the demand and B keeps nothing, never less.
TEST(LiquidMigration, BridgesFormedAtOnceNeverTakeMoreThanTheFilm)
{
  const double F = kF0;
  {
    const double demand = 2.0 * kPhiEq;
    const lm::Formation ab = lm::form(side(0.0, kPhiEq, kPhiEq), side(F, kPhiEq, demand), kHuge);
    const lm::Formation bc = lm::form(side(F, kPhiEq, demand), side(0.0, kPhiEq, kPhiEq), kHuge);
    EXPECT_NEAR(F - ab.take_b - bc.take_a, std::sqrt(3.0) / 2.0 * F, 1e-15 * F);
  }
  {
    const double phi = 0.6, demand = 1.2;
    const lm::Formation ab = lm::form(side(0.0, phi, phi), side(F, phi, demand), kHuge);
    const lm::Formation bc = lm::form(side(F, phi, demand), side(0.0, phi, phi), kHuge);
    const double left = F - ab.take_b - bc.take_a;
    EXPECT_GE(left, 0.0);
    EXPECT_LT(left, 1e-11 * F);
    EXPECT_NEAR(ab.volume, 0.5 * F, 1e-11 * F);
  }
}

// T9: a wall (a plane, phi = 1/2) takes half the film and gives the whole bridge back.
TEST(LiquidMigration, AWallGivesEverythingBack)
{
  const double phi = lm::film_fraction(kR, 0.0);
  const lm::Formation f = lm::form(side(kF0, phi, phi), side(0.0, 0.0, 0.0), kHuge);
  EXPECT_NEAR(f.volume, 0.5 * kF0, 1e-16 * kF0);
  const lm::Rupture r = lm::rupture(f.volume, kR, 0.0, 3.0);
  EXPECT_EQ(r.give_a, f.volume);
  EXPECT_EQ(r.give_b, 0.0);
}

// A mesh wall's bridge history dropped without a rupture (the ledger holds more than the
// bridges seen): the surplus goes back to the film. Copied to a neighbour triangle (seen >
// ledger): the film pays the copy as far as it holds, never below zero. Film + ledger is the
// same before and after in every case.
TEST(WallLedger, SettlingMovesLiquidBetweenFilmAndLedgerOnly)
{
  const double V = 0.5 * kF0;
  const lm::WallLedger dropped = lm::settle_wall_ledger(kF0 - V, V, 0.0);
  EXPECT_EQ(dropped.film, kF0);
  EXPECT_EQ(dropped.ledger, 0.0);
  const lm::WallLedger paid = lm::settle_wall_ledger(kF0 - V, V, 2.0 * V);  // film holds V
  EXPECT_EQ(paid.film, 0.0);
  EXPECT_EQ(paid.ledger, 2.0 * V);
  const lm::WallLedger short_of = lm::settle_wall_ledger(0.25 * V, V, 2.0 * V);
  EXPECT_EQ(short_of.film, 0.0);
  EXPECT_EQ(short_of.ledger, 1.25 * V);
  const lm::WallLedger same = lm::settle_wall_ledger(0.3 * V, V, V);
  EXPECT_EQ(same.film, 0.3 * V);
  EXPECT_EQ(same.ledger, V);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, kF0);
  for (int k = 0; k < 10000; ++k) {
    const double film = u(rng), ledger = u(rng), seen = 2.0 * u(rng);
    const lm::WallLedger w = lm::settle_wall_ledger(film, ledger, seen);
    EXPECT_GE(w.film, 0.0);
    EXPECT_NEAR(w.film + w.ledger, film + ledger, 1e-15 * kF0);
    EXPECT_LE(std::abs(w.ledger - seen), std::abs(ledger - seen) + 1e-15 * kF0);
  }
}

// A ruptured wall bridge gives back its volume, at most the ledger: a copied history whose
// bridge the film could not pay ruptures twice without making liquid.
TEST(WallLedger, ARupturedWallBridgeGivesBackAtMostTheLedger)
{
  const double V = 0.5 * kF0;
  EXPECT_EQ(lm::wall_return(V, 2.0 * V), V);
  EXPECT_EQ(lm::wall_return(V, 0.25 * V), 0.25 * V);
  EXPECT_EQ(lm::wall_return(V, 0.0), 0.0);
  EXPECT_EQ(lm::wall_return(V, -1e-30), 0.0);
  // the particle lent V once (ledger V); its history was copied and both copies rupture
  double film = kF0 - V, ledger = V;
  for (int copy = 0; copy < 2; ++copy) {
    const double back = lm::wall_return(V, ledger);
    film += back;
    ledger -= back;
  }
  EXPECT_EQ(film, kF0);
  EXPECT_EQ(ledger, 0.0);
}
