// GoogleTest for the batched evaluation of lsd contacts (contact_models/kernels/
// lsd_contact_lanes.h), compiled with the flags of the translation unit that runs it in
// LIGGGHTS (CMakeLists.txt), so that the loop over lanes is the vectorised one.
// Independent expectations: each lane equals the same contact evaluated alone (a batch of one
// lane, no vectorisation) bit for bit, whatever its neighbours in the batch; the pair's forces
// obey Newton's third law exactly and conserve angular momentum (the torques balance the moment
// of the pair force, to round-off); the history is written for the lane's contact only.
#include "kernels/lsd_contact_lanes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace lsd = wetdem::lsd;

namespace {

const wetdem::NormalLSD kNormal = wetdem::NormalLSD::from_restitution(2e4, 0.9);
const wetdem::TangentialLSD kTangential = wetdem::TangentialLSD::make(2e4 * 2.0 / 7.0, 0.3, 0.03);
const wetdem::RollingLSD kRolling =
    wetdem::RollingLSD::make(2e4, 5e-3, 2.25, 0.03, 5e-3, 2.25, 0.03);
const double kDt = 2e-6;

// A touching pair drawn at random: radii 1-2 mm, overlap up to 1 % of the radius sum, random
// velocities and spins, springs and stamp (new or continuing contact).
struct Pair {
  double d[3], rsq, radi, radj, mi, mj, vi[3], vj[3], wi[3], wj[3];
  double tin[lsd::kTangentialSlots], rin[lsd::kRollingSlots];
};

Pair draw(std::mt19937_64 &rng, double now)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0), rad(1e-3, 2e-3), ov(0.0, 0.01);
  Pair p;
  p.radi = rad(rng);
  p.radj = rad(rng);
  double n[3] = {u(rng), u(rng), u(rng)};
  const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  const double r = (p.radi + p.radj) * (1.0 - ov(rng));
  for (int c = 0; c < 3; ++c) p.d[c] = r * n[c] / nn;
  p.rsq = p.d[0] * p.d[0] + p.d[1] * p.d[1] + p.d[2] * p.d[2];
  p.mi = 2500.0 * 4.18879 * p.radi * p.radi * p.radi;
  p.mj = 2500.0 * 4.18879 * p.radj * p.radj * p.radj;
  for (int c = 0; c < 3; ++c) {
    p.vi[c] = 0.1 * u(rng);
    p.vj[c] = 0.1 * u(rng);
    p.wi[c] = 50.0 * u(rng);
    p.wj[c] = 50.0 * u(rng);
  }
  const bool continuing = u(rng) > -0.5;
  for (int s = 0; s < lsd::kTangentialSlots; ++s) p.tin[s] = 1e-5 * u(rng);
  for (int s = 0; s < lsd::kRollingSlots; ++s) p.rin[s] = 1e-2 * u(rng);
  p.tin[lsd::kTangentialGammaTSlot] = p.tin[lsd::kTangentialGammaNSlot] = 0.01;
  p.rin[lsd::kRollingReffSlot] = p.radi * p.radj / (p.radi + p.radj);
  p.rin[lsd::kRollingReffSlot + 1] = 1e-6;
  p.rin[lsd::kRollingReffSlot + 2] =
      1.0 / (p.rin[lsd::kRollingReffSlot] * p.rin[lsd::kRollingReffSlot]);
  p.tin[lsd::kTangentialStampSlot] = continuing ? lsd::contact_stamp(now - 1.0) : 0.0;
  return p;
}

template<int W>
void put(lsd::ContactLanes<W> &b, int l, const Pair &p)
{
  for (int c = 0; c < 3; ++c) {
    b.d[c][l] = p.d[c];
    b.vi[c][l] = p.vi[c];
    b.vj[c][l] = p.vj[c];
    b.wi[c][l] = p.wi[c];
    b.wj[c][l] = p.wj[c];
  }
  b.rsq[l] = p.rsq;
  b.radi[l] = p.radi;
  b.radj[l] = p.radj;
  b.mi[l] = p.mi;
  b.mj[l] = p.mj;
  for (int s = 0; s < lsd::kTangentialSlots; ++s) b.tin[s][l] = p.tin[s];
  for (int s = 0; s < lsd::kRollingSlots; ++s) b.rin[s][l] = p.rin[s];
}

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST(LsdContactLanes, EveryLaneEqualsTheContactEvaluatedAloneBitForBit)
{
  std::mt19937_64 rng(2024);
  const double now = 1000.0;
  int mismatches = 0, contacts = 0;
  for (int batch = 0; batch < 500; ++batch) {
    lsd::ContactLanes<8> b;
    b.clear();
    Pair pairs[8];
    for (int l = 0; l < 8; ++l) put(b, l, pairs[l] = draw(rng, now));
    lsd::contact_lanes(kNormal, kTangential, kRolling, now, kDt, b);
    for (int l = 0; l < 8; ++l) {
      lsd::ContactLanes<1> one;
      one.clear();
      put(one, 0, pairs[l]);
      lsd::contact_lanes(kNormal, kTangential, kRolling, now, kDt, one);
      ++contacts;
      bool ok = true;
      for (int c = 0; c < 3; ++c)
        ok = ok && same(b.Fi[c][l], one.Fi[c][0]) && same(b.Fj[c][l], one.Fj[c][0]) &&
             same(b.Ti[c][l], one.Ti[c][0]) && same(b.Tj[c][l], one.Tj[c][0]);
      for (int s = 0; s < lsd::kTangentialSlots; ++s) ok = ok && same(b.tout[s][l], one.tout[s][0]);
      for (int s = 0; s < lsd::kRollingSlots; ++s) ok = ok && same(b.rout[s][l], one.rout[s][0]);
      if (!ok) ++mismatches;
    }
  }
  EXPECT_EQ(mismatches, 0) << "of " << contacts << " contacts";
}

TEST(LsdContactLanes, PairForcesObeyNewtonsThirdLawAndConserveAngularMomentum)
{
  std::mt19937_64 rng(99);
  lsd::ContactLanes<8> b;
  for (int batch = 0; batch < 200; ++batch) {
    b.clear();
    Pair pairs[8];
    for (int l = 0; l < 8; ++l) put(b, l, pairs[l] = draw(rng, 50.0));
    lsd::contact_lanes(kNormal, kTangential, kRolling, 50.0, kDt, b);
    for (int l = 0; l < 8; ++l) {
      const double *d = pairs[l].d;
      const double Fi[3] = {b.Fi[0][l], b.Fi[1][l], b.Fi[2][l]};
      double scale = 0.0, moment[3];
      lsd::cross3(d, Fi, moment);  // x_i x F_i + x_j x F_j with F_j = -F_i
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(b.Fj[c][l], -b.Fi[c][l]);
        scale = std::fmax(scale, std::fabs(moment[c]) + std::fabs(b.Ti[c][l]));
      }
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(b.Ti[c][l] + b.Tj[c][l] + moment[c], 0.0, 1e-12 * scale);
    }
  }
}

TEST(LsdContactLanes, ANewContactStartsFromRelaxedSpringsAndStampsTheStep)
{
  std::mt19937_64 rng(5);
  lsd::ContactLanes<8> b;
  b.clear();
  Pair p = draw(rng, 10.0);
  p.tin[lsd::kTangentialStampSlot] = 0.0;  // never seen
  put(b, 3, p);
  lsd::contact_lanes(kNormal, kTangential, kRolling, 10.0, kDt, b);
  EXPECT_EQ(b.tout[lsd::kTangentialStampSlot][3], lsd::contact_stamp(10.0));
  // relaxed spring + one step of the tangential velocity (or less, when it slides)
  const double xi2 =
      b.tout[0][3] * b.tout[0][3] + b.tout[1][3] * b.tout[1][3] + b.tout[2][3] * b.tout[2][3];
  double dv2 = 0.0, wi2 = 0.0, wj2 = 0.0;
  for (int c = 0; c < 3; ++c) {
    dv2 += (p.vi[c] - p.vj[c]) * (p.vi[c] - p.vj[c]);
    wi2 += p.wi[c] * p.wi[c];
    wj2 += p.wj[c] * p.wj[c];
  }
  // |v_t| <= |v_i - v_j| + r_i |w_i| + r_j |w_j|
  const double vt_bound = std::sqrt(dv2) + p.radi * std::sqrt(wi2) + p.radj * std::sqrt(wj2);
  EXPECT_GT(xi2, 0.0);
  EXPECT_LE(std::sqrt(xi2), vt_bound * kDt * (1.0 + 1e-12));
  const double meff = p.mi * p.mj / (p.mi + p.mj);
  EXPECT_DOUBLE_EQ(b.tout[lsd::kTangentialGammaNSlot][3], kNormal.gamma(meff));
  EXPECT_DOUBLE_EQ(b.rout[lsd::kRollingReffSlot][3], p.radi * p.radj / (p.radi + p.radj));
}

// The pack's loop writes a block's constants (gamma_t, gamma_n, R*, sqrt(J), 1/R*^2) back only
// for a contact the lanes mark fresh; that is exact only if a continuing contact leaves them as
// they were read, and a contact is marked fresh exactly when its stamp is not of the previous
// step.
TEST(LsdContactLanes, OnlyAFreshContactChangesTheConstantsOfItsHistory)
{
  std::mt19937_64 rng(17);
  const double now = 12.0;
  int fresh = 0, continuing = 0;
  for (int batch = 0; batch < 50; ++batch) {
    lsd::ContactLanes<8> b;
    b.clear();
    Pair p[8];
    for (int l = 0; l < 8; ++l) {
      p[l] = draw(rng, now);
      put(b, l, p[l]);
    }
    lsd::contact_lanes(kNormal, kTangential, kRolling, now, kDt, b);
    for (int l = 0; l < 8; ++l) {
      const bool is_new = p[l].tin[lsd::kTangentialStampSlot] != lsd::contact_stamp(now - 1.0);
      EXPECT_EQ(b.fresh[l], is_new ? 1.0 : 0.0);
      (is_new ? fresh : continuing) += 1;
      if (is_new) continue;
      for (int s = lsd::kTangentialStepSlots; s < lsd::kTangentialSlots; ++s)
        EXPECT_EQ(b.tout[s][l], p[l].tin[s]) << "tangential slot " << s;
      for (int s = lsd::kRollingReffSlot; s < lsd::kRollingSlots; ++s)
        EXPECT_EQ(b.rout[s][l], p[l].rin[s]) << "rolling slot " << s;
    }
  }
  EXPECT_GT(fresh, 50);
  EXPECT_GT(continuing, 200);
}
