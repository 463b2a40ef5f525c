// kernels/contact_kinematics.h: wall_velocity against the wall branch of LIGGGHTS' default
// surface model (SurfaceModel<SURFACE_DEFAULT>::surfacesIntersect, written out below in its order:
// the pack's loop over a primitive wall's neighbours must give its bits), and against the
// kinematics of a sphere on a wall at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "kernels/contact_kinematics.h"

namespace {

using wetdem::kinematics::PairVelocity;
using wetdem::kinematics::wall_velocity;

// LIGGGHTS' wall branch: sidata.deltan (in) is fix wall/gran's overlap, r = radi - overlap
PairVelocity liggghts_wall_branch(const double *v_i, const double *v_j, const double *omega_i,
                                  const double en[3], const double d[3], double r, double rinv,
                                  double radi, double overlap)
{
  const double enx = en[0], eny = en[1], enz = en[2];
  const double vr1 = v_i[0] - v_j[0], vr2 = v_i[1] - v_j[1], vr3 = v_i[2] - v_j[2];
  const double vn = vr1 * enx + vr2 * eny + vr3 * enz;
  const double vn1 = vn * enx, vn2 = vn * eny, vn3 = vn * enz;
  const double vt1 = vr1 - vn1, vt2 = vr2 - vn2, vt3 = vr3 - vn3;
  const double deltan = radi - r;  // radsum - r
  const double cr = radi - 0.5 * overlap;
  const double wr1 = cr * omega_i[0] * rinv, wr2 = cr * omega_i[1] * rinv,
               wr3 = cr * omega_i[2] * rinv;
  PairVelocity out;
  out.vn = vn;
  out.deltan = deltan;
  out.cri = cr;
  out.crj = 0.0;
  out.vt[0] = vt1 - (d[2] * wr2 - d[1] * wr3);
  out.vt[1] = vt2 - (d[0] * wr3 - d[2] * wr1);
  out.vt[2] = vt3 - (d[1] * wr1 - d[0] * wr2);
  return out;
}

struct WallCase {
  double v_i[3], v_j[3], omega_i[3], en[3], d[3], r, rinv, radi, overlap;
};

WallCase random_case(std::mt19937_64 &rng)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  WallCase c;
  c.radi = 1e-3 * (1.0 + 0.5 * u(rng));
  c.overlap = 1e-5 * (1.0 + u(rng));
  c.r = c.radi - c.overlap;
  c.rinv = 1.0 / c.r;
  double n[3] = {u(rng), u(rng), u(rng)};
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (int k = 0; k < 3; ++k) {
    c.d[k] = c.r * n[k] / len;
    c.en[k] = c.d[k] * c.rinv;
    c.v_i[k] = u(rng);
    c.v_j[k] = 0.1 * u(rng);
    c.omega_i[k] = 100.0 * u(rng);
  }
  return c;
}

TEST(ContactKinematics, WallVelocityHasTheBitsOfLiggghtsWallBranch)
{
  std::mt19937_64 rng(22);
  for (int t = 0; t < 10000; ++t) {
    const WallCase c = random_case(rng);
    const PairVelocity a =
        wall_velocity(c.v_i, c.v_j, c.omega_i, c.en, c.d, c.r, c.rinv, c.radi, c.overlap);
    const PairVelocity b =
        liggghts_wall_branch(c.v_i, c.v_j, c.omega_i, c.en, c.d, c.r, c.rinv, c.radi, c.overlap);
    EXPECT_EQ(0, std::memcmp(&a, &b, sizeof a)) << "case " << t;
  }
}

TEST(ContactKinematics, SphereRollingOnAWallAtRestHasNoSlip)
{
  std::mt19937_64 rng(7);
  for (int t = 0; t < 100; ++t) {
    WallCase c = random_case(rng);
    const double cri = c.radi - 0.5 * c.overlap;
    const double vn = 0.3;
    // contact point velocity v + omega x (-cri n) = vn n: v = vn n + cri omega x n
    const double *w = c.omega_i, *n = c.en;
    const double wxn[3] = {w[1] * n[2] - w[2] * n[1], w[2] * n[0] - w[0] * n[2],
                           w[0] * n[1] - w[1] * n[0]};
    for (int k = 0; k < 3; ++k) {
      c.v_i[k] = vn * n[k] + cri * wxn[k];
      c.v_j[k] = 0.0;
    }
    const PairVelocity a =
        wall_velocity(c.v_i, c.v_j, c.omega_i, c.en, c.d, c.r, c.rinv, c.radi, c.overlap);
    EXPECT_NEAR(a.vn, vn, 1e-12);
    EXPECT_DOUBLE_EQ(a.cri, cri);
    EXPECT_NEAR(a.deltan, c.overlap, 1e-15);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.vt[k], 0.0, 1e-12);
  }
}

}  // namespace
