// GoogleTest for the toroidal liquid-bridge kernel (contact_models/kernels/liquid_bridge_toroidal.h).
// Every expectation is derived independently of the kernel: analytic limits (2 pi gamma R cos(theta),
// Reynolds lubrication), the Lian et al. (1993) rupture distance, mirror symmetry of the two spheres,
// and brute-force geometry of the circle arc the kernel returns.
#include "kernels/liquid_bridge_toroidal.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <vector>

namespace lb = wetdem::liquid_bridge;

namespace {

const double kPi = 3.14159265358979323846;
const double kGamma = 0.072;  // N/m (water)
const double kR1 = 1e-3;      // m

double deg(double d) { return d * kPi / 180.0; }

lb::BridgeParams params(double r1, double r2, double theta_deg, double mu = 0.0, double dmin = 1e-5)
{
  const double k2 = std::isinf(r2) ? 0.0 : 1.0 / r2;
  return lb::make_params(r1, k2, deg(theta_deg), kGamma, mu, dmin);
}

lb::BridgeState solve(const lb::BridgeParams &p, double d, double V)
{
  lb::WarmStart w = {0.0, 0.0, -1.0, 0.0};
  return lb::solve_bridge(p, d, V, w);
}

double reduced_R(double r1, double r2)
{
  return std::isinf(r2) ? 2.0 * r1 : 2.0 * r1 * r2 / (r1 + r2);
}

const double kInf = std::numeric_limits<double>::infinity();
const double kRatios[] = {1.0, 2.0, 5.0, 10.0, kInf};

}  // namespace

// V -> 0 at d = 0: F -> 2 pi gamma R cos(theta), R = 2 r1 r2/(r1 + r2) (sphere-plane 4 pi gamma r cos(theta)).
TEST(LiquidBridge, SmallVolumeLimitAtContact)
{
  for (double q : kRatios) {
    for (double th : {0.0, 20.0, 40.0, 60.0, 80.0}) {
      const double r2 = q * kR1;
      const double R = reduced_R(kR1, r2);
      const double f0 = 2.0 * kPi * kGamma * R * std::cos(deg(th));
      double prev_err = 1.0;
      for (double vr : {1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 1e-14}) {
        const lb::BridgeState s = solve(params(kR1, r2, th), 0.0, vr * R * R * R);
        ASSERT_EQ(s.status, lb::kConverged) << q << " " << th << " " << vr;
        const double err = std::fabs(s.F_static / f0 - 1.0);
        EXPECT_LT(err, prev_err) << "no convergence to the limit, ratio " << q << " theta " << th;
        prev_err = err;
      }
      EXPECT_LT(prev_err, 2e-3) << "ratio " << q << " theta " << th;
    }
  }
}

// Mirror symmetry: the bridge between (r1, r2) and between (r2, r1) is the same object, so the
// force is equal and the filling angles swap. Checks the unequal-sphere filling-angle relation.
TEST(LiquidBridge, SwappingTheSpheresSwapsTheFillingAngles)
{
  for (double q : {2.0, 5.0, 10.0}) {
    for (double th : {0.0, 30.0, 60.0}) {
      for (double vr : {1e-4, 1e-2}) {
        const double r2 = q * kR1;
        const double R = reduced_R(kR1, r2);
        const double V = vr * R * R * R;
        const double D = lb::rupture_distance(deg(th), V);
        for (double f : {0.0, 0.3, 0.6}) {
          const lb::BridgeState a = solve(params(kR1, r2, th), f * D, V);
          const lb::BridgeState b = solve(params(r2, kR1, th), f * D, V);
          ASSERT_EQ(a.status, lb::kConverged);
          ASSERT_EQ(b.status, lb::kConverged);
          EXPECT_NEAR(a.geo.beta1, lb::beta2_of(b.geo), 1e-8);
          EXPECT_NEAR(lb::beta2_of(a.geo), b.geo.beta1, 1e-8);
          EXPECT_NEAR(a.F_static / b.F_static, 1.0, 1e-8);
          EXPECT_NEAR(a.geo.kappa1 / b.geo.kappa1, 1.0, 1e-8);
        }
      }
    }
  }
}

// Brute-force geometry: rebuild the circle from P1, the contact-angle direction and rho1, check
// that it passes through sphere 2 at the contact angle theta and that it encloses V
// (independent midpoint-rule volume of revolution minus the spherical caps).
TEST(LiquidBridge, ArcMeetsSphereTwoAtThetaAndEnclosesV)
{
  for (double q : {1.0, 2.0, 5.0}) {
    for (double th : {0.0, 40.0, 70.0}) {
      const double r2 = q * kR1;
      const double R = reduced_R(kR1, r2);
      const double V = 1e-2 * R * R * R;
      const double d = 0.2 * lb::rupture_distance(deg(th), V);
      const lb::BridgeState s = solve(params(kR1, r2, th), d, V);
      ASSERT_EQ(s.status, lb::kConverged);
      const double b1 = s.geo.beta1, b2 = lb::beta2_of(s.geo), rho1 = 1.0 / s.geo.kappa1,
                   t = deg(th);
      const double L = kR1 + r2 + d;
      const double cx = kR1 * std::cos(b1) + rho1 * std::cos(b1 + t);
      const double cy = kR1 * std::sin(b1) + rho1 * std::sin(b1 + t);
      const double p2x = L - r2 * std::cos(b2), p2y = r2 * std::sin(b2);
      EXPECT_NEAR(std::hypot(p2x - cx, p2y - cy), std::fabs(rho1), 1e-9 * kR1);
      // angle between sphere-2 outward normal and the direction P2 -> centre equals theta
      const double nx = -std::cos(b2), ny = std::sin(b2);
      const double ux = (cx - p2x) / rho1, uy = (cy - p2y) / rho1;
      EXPECT_NEAR(std::acos(std::fmin(1.0, std::fmax(-1.0, nx * ux + ny * uy))), t, 1e-6);
      // volume: integrate pi y^2 dx under the arc, subtract the caps
      const int n = 200000;
      const double x1 = kR1 * std::cos(b1);
      double vol = 0.0;
      for (int i = 0; i < n; ++i) {
        const double x = x1 + (p2x - x1) * (i + 0.5) / n;
        const double dx = x - cx;
        const double y = cy - (rho1 > 0 ? 1.0 : -1.0) * std::sqrt(rho1 * rho1 - dx * dx);
        vol += kPi * y * y * (p2x - x1) / n;
      }
      const double h1 = kR1 * (1.0 - std::cos(b1)), h2 = r2 * (1.0 - std::cos(b2));
      vol -= kPi * h1 * h1 * (3.0 * kR1 - h1) / 3.0 + kPi * h2 * h2 * (3.0 * r2 - h2) / 3.0;
      EXPECT_NEAR(vol / V, 1.0, 1e-6) << q << " " << th;
    }
  }
}

// Sphere-plane: for a huge second sphere the result approaches the plane result.
TEST(LiquidBridge, PlaneIsTheLimitOfLargeSpheres)
{
  const double V = 1e-2 * std::pow(2.0 * kR1, 3);
  for (double th : {0.0, 40.0}) {
    const double d = 0.3 * lb::rupture_distance(deg(th), V);
    const lb::BridgeState plane = solve(params(kR1, kInf, th), d, V);
    const lb::BridgeState big = solve(params(kR1, 1e4 * kR1, th), d, V);
    ASSERT_EQ(plane.status, lb::kConverged);
    ASSERT_EQ(big.status, lb::kConverged);
    EXPECT_NEAR(big.F_static / plane.F_static, 1.0, 1e-3);
    EXPECT_EQ(lb::beta2_of(plane.geo), 0.0);
  }
}

// Continuous at d = 0, an overlap (d < 0) is treated as contact, and the static force falls
// monotonically with the gap whenever the Laplace pressure at contact is negative (suction,
// dp/gamma = sin(alpha*)/y* - kappa1 < 0). Bridges with positive pressure at contact (large V with
// large theta) are
// NOT monotonic near contact -- neither is the exact Young-Laplace force; see
// tests/python/test_liquid_bridge_young_laplace.py.
TEST(LiquidBridge, ForceFallsMonotonicallyWithGap)
{
  int checked = 0;
  for (double q : kRatios) {
    for (double th : {0.0, 20.0, 40.0, 60.0, 80.0}) {
      for (double vr : {1e-4, 1e-3, 1e-2, 1e-1}) {
        const double r2 = q * kR1;
        const double R = reduced_R(kR1, r2);
        const double V = vr * R * R * R;
        const lb::BridgeParams p = params(kR1, r2, th);
        const double D = lb::rupture_distance(p.theta, V);
        lb::WarmStart w = {0.0, 0.0, -1.0, 0.0};
        const lb::BridgeState s0 = lb::solve_bridge(p, 0.0, V, w);
        double prev = s0.F_static;
        const double f_eps = solve(p, 1e-12 * kR1, V).F_static;
        EXPECT_NEAR(f_eps / prev, 1.0, 1e-6) << "discontinuous at d = 0";
        EXPECT_EQ(solve(p, -1e-6, V).F_static, prev) << "overlap must equal contact";
        if (!(s0.geo.s_star / s0.geo.y_star - s0.geo.kappa1 < 0.0)) continue;  // see above
        ++checked;
        for (int i = 1; i <= 200; ++i) {
          const lb::BridgeState s = lb::solve_bridge(p, D * i / 200.0 * (1.0 - 1e-12), V, w);
          EXPECT_LE(s.F_static, prev * (1.0 + 1e-12))
              << "ratio " << q << " theta " << th << " V/R3 " << vr << " d/D " << i / 200.0;
          EXPECT_GE(s.F_static, 0.0);
          prev = s.F_static;
        }
      }
    }
  }
  EXPECT_GE(checked, 75);  // of the 100 cases, the suction ones (80 at the time of writing)
}

// Zero past the Lian et al. (1993) rupture distance D = (1 + theta/2) V^(1/3).
TEST(LiquidBridge, ExactlyZeroPastRupture)
{
  for (double th : {0.0, 45.0, 80.0}) {
    const double V = 1e-11;
    const double D = (1.0 + 0.5 * deg(th)) * std::cbrt(V);
    const lb::BridgeParams p = params(kR1, 2e-3, th, 0.1);
    const lb::BridgeState s = solve(p, D * (1.0 + 1e-9), V);
    EXPECT_EQ(s.status, lb::kRuptured);
    EXPECT_EQ(s.F_static, 0.0);
    EXPECT_NEAR(s.d_rupture / D, 1.0, 1e-14);
    EXPECT_GT(solve(p, D * (1.0 - 1e-9), V).F_static, 0.0);
  }
}

// Viscous term: -> 6 pi mu R*^2 v_n / d for rho2^2 >> d R*; attractive (positive) when
// separating; clamped at d_min; off for mu = 0.
TEST(LiquidBridge, ViscousTermLimitsAndClamp)
{
  for (double q : {1.0, 2.0, kInf}) {
    const double r2 = q * kR1;
    const lb::BridgeParams p = params(kR1, r2, 20.0, 0.1, 1e-13);
    const double Rstar = std::isinf(r2) ? kR1 : kR1 * r2 / (kR1 + r2);
    const double rho2 = 0.3 * kR1;
    const double vn = 0.01;
    const double d = 1e-5 * rho2 * rho2 / Rstar;
    const double lub = 6.0 * kPi * 0.1 * Rstar * Rstar * vn / d;
    EXPECT_NEAR(lb::viscous_force(p, rho2, d, vn) / lub, 1.0, 1e-4) << "ratio " << q;
    EXPECT_LT(lb::viscous_force(p, rho2, d, -vn), 0.0);
    const lb::BridgeParams pc = params(kR1, r2, 20.0, 0.1, 1e-5);
    EXPECT_EQ(lb::viscous_force(pc, rho2, 1e-7, vn), lb::viscous_force(pc, rho2, 1e-5, vn));
    EXPECT_EQ(lb::viscous_force(pc, rho2, 0.0, vn), lb::viscous_force(pc, rho2, 1e-5, vn));
    EXPECT_GT(lb::viscous_force(pc, rho2, 1e-5, vn), lb::viscous_force(pc, rho2, 2e-5, vn));
    EXPECT_EQ(lb::viscous_force(params(kR1, r2, 20.0, 0.0), rho2, 1e-5, vn), 0.0);
  }
  // the dashpot limit of the note: c = 6 pi mu R*^2 / d_min
  EXPECT_NEAR(lb::lubrication_dashpot(0.1, 0.5e-3, 1e-5), 6.0 * kPi * 0.1 * 0.25e-6 / 1e-5, 1e-12);
}

// Warm start converges to the same bridge with fewer closed-form evaluations.
TEST(LiquidBridge, WarmStartReproducesColdSolve)
{
  const lb::BridgeParams p = params(kR1, 2e-3, 30.0);
  const double V = 1e-2 * std::pow(reduced_R(kR1, 2e-3), 3);
  const double D = lb::rupture_distance(p.theta, V);
  lb::WarmStart w = {0.0, 0.0, -1.0, 0.0};
  int warm_evals = 0, cold_evals = 0;
  for (int i = 0; i < 100; ++i) {
    const double d = D * 0.8 * i / 100.0;
    const lb::BridgeState a = lb::solve_bridge(p, d, V, w);
    const lb::BridgeState b = solve(p, d, V);
    EXPECT_NEAR(a.F_static / b.F_static, 1.0, 1e-9);
    EXPECT_LE(a.evaluations, lb::kMaxEvaluations);
    warm_evals += a.evaluations;
    cold_evals += b.evaluations;
  }
  EXPECT_LT(warm_evals, cold_evals);
}

// Extreme inputs stay finite: radius ratio 10, theta = 80 deg, tiny and large volumes.
TEST(LiquidBridge, ExtremeInputsStayFinite)
{
  for (double q : {0.1, 1.0, 10.0, kInf}) {
    for (double th : {0.0, 80.0}) {
      for (double vr : {1e-12, 1e-6, 1e-1, 0.3}) {
        const double r2 = q * kR1;
        const double R = reduced_R(kR1, r2);
        const double V = vr * R * R * R;
        const lb::BridgeParams p = params(kR1, r2, th, 10.0, 1e-6);
        const double D = lb::rupture_distance(p.theta, V);
        for (double f : {0.0, 0.5, 0.99}) {
          const lb::BridgeState s = solve(p, f * D, V);
          EXPECT_TRUE(std::isfinite(s.F_static));
          EXPECT_TRUE(std::isfinite(lb::viscous_force(p, s.geo.y_star, f * D, 1.0)));
        }
      }
    }
  }
}

// Shi & McCarthy (2008) split as in stock easo: equal spheres take (1 - sqrt(3)/2)/2 of each film,
// a plane takes half of the sphere's film.
TEST(LiquidBridge, ShiMcCarthyVolumeSplit)
{
  const double vp = 4.0 / 3.0 * kPi * kR1 * kR1 * kR1;
  EXPECT_NEAR(lb::shi_mccarthy_share(kR1, 1.0 / kR1, 0.03),
              0.5 * 0.03 * vp * (1.0 - std::sqrt(0.75)), 1e-20);
  EXPECT_NEAR(lb::shi_mccarthy_share(kR1, 0.0, 0.03), 0.5 * 0.03 * vp, 1e-20);
}

// The per-pair table (setup-time tabulation of F_static(d), rho2(d)) reproduces the direct
// solve within its tolerance over [0, D_rupt] whenever build_table() accepts it, and it is
// accepted for every smooth case (theta <= 40 deg here, the paper's range).
TEST(LiquidBridge, TableMatchesTheSolve)
{
  static lb::BridgeTable table;  // large: keep it off the stack
  int accepted = 0;
  for (double q : {1.0, 2.0, kInf}) {
    for (double th : {0.0, 40.0, 80.0}) {
      for (double vr : {1e-4, 1e-2}) {
        const double r2 = q * kR1;
        const double R = reduced_R(kR1, r2);
        const double V = vr * R * R * R;
        const lb::BridgeParams p = params(kR1, r2, th, 0.1);
        const double D = lb::rupture_distance(p.theta, V);
        const bool ok = lb::build_table(p, V, D, table);
        if (th <= 40.0) {
          EXPECT_TRUE(ok) << q << " " << th << " " << vr;
        }
        if (!ok) continue;
        ++accepted;
        double worst = 0.0, worst_rho = 0.0, fmax = 0.0, rmax = 0.0;
        for (int i = 0; i <= 3000; ++i) {
          const double d = D * i / 3000.0;
          const lb::BridgeState s = solve(p, d, V);
          double f, rho2;
          lb::table_lookup(table, d, f, rho2);
          worst = std::max(worst, std::fabs(f - s.F_static));
          worst_rho = std::max(worst_rho, std::fabs(rho2 - s.geo.y_star));
          fmax = std::max(fmax, std::fabs(s.F_static));
          rmax = std::max(rmax, std::fabs(s.geo.y_star));
        }
        EXPECT_LT(worst, 2.0 * lb::kTableTolerance * fmax) << q << " " << th << " " << vr;
        EXPECT_LT(worst_rho, 2.0 * lb::kTableTolerance * rmax) << q << " " << th << " " << vr;
      }
    }
  }
  EXPECT_GE(accepted, 12);
}
