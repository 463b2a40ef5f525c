// liquid-bridge: standalone evaluator of the toroidal liquid-bridge model (Gao et al. 2011, Eq. 4) using
// the same kernel as the LIGGGHTS cohesion model `liquid_bridge`.
//
//   liquid-bridge --r1 R1 --r2 R2|inf --gap D --theta-deg T --volume V --gamma G
//                 [--mu MU --vn VN --dmin DMIN] [--dt DT --meff M [--bridges N]]
//
// SI units (m, m^3, N/m, Pa s, m/s). Prints one JSON object with beta1, beta2 [rad],
// rho1 [m] (signed meridian radius, >0 concave; null for a straight meridian), rho2 [m]
// (radius of the gorge section), F_static, F_viscous [N, attractive positive; v_n > 0 =
// separating; F_viscous is the explicit Eq. 4 force c v_n], c_viscous (c of Eq. 4 at this gap
// and neck) and c_lubrication (6 pi mu R*^2/d_min, its bound) [kg/s], d_rupture [m], plus
// status; with --dt and --meff also dashpot_number (c_lubrication dt/m*) and F_viscous_implicit,
// the force the LIGGGHTS model applies (c v_n/(1 + n c dt/m*), n = --bridges). Beyond d_rupture
// every force is exactly 0 and the geometry keys are null. Where the toroidal solution is not valid (status pinched: the
// neck closes before d_rupture; volume_too_large: beyond the pendular range) no force is
// printed (forces and geometry null) and the exit status is 3, with the reason on stderr.
// Options are "--name value" or "--name=value", each at most once. Exit status 2: bad options.
#include "kernels/liquid_bridge_toroidal.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

const char *kUsage =
    "usage: liquid-bridge --r1 R1 --r2 R2|inf --gap D --theta-deg T --volume V --gamma G\n"
    "                     [--mu MU] [--vn VN] [--dmin DMIN] [--dt DT --meff M [--bridges N]]\n"
    "Toroidal pendular liquid bridge (Gao et al. 2011, Eq. 4), SI units:\n"
    "  --r1         radius of particle 1 [m], > 0\n"
    "  --r2         radius of particle 2 [m], > 0, or 'inf' for a plane wall\n"
    "  --gap        surface separation d [m], >= 0\n"
    "  --theta-deg  contact angle [deg], 0 <= theta < 90\n"
    "  --volume     bridge liquid volume [m^3], > 0\n"
    "  --gamma      surface tension [N/m], >= 0\n"
    "  --mu         liquid viscosity [Pa s], >= 0 (default 0)\n"
    "  --vn         relative normal velocity [m/s], > 0 separating (default 0)\n"
    "  --dmin       viscous clamp distance d_min [m], > 0 (default 1e-5)\n"
    "  --dt         time step [s], > 0 (with --meff: implicit viscous force of the model)\n"
    "  --meff       effective mass m* of the pair [kg], > 0 (sphere-wall: the sphere's mass)\n"
    "  --bridges    n, the larger bridge count of the two particles, >= 1 (default 1)\n"
    "Options: --name value or --name=value, each at most once.\n"
    "Prints one JSON object: beta1 beta2 rho1 rho2 F_static F_viscous c_viscous c_lubrication\n"
    "[dashpot_number F_viscous_implicit] d_rupture status\n"
    "(forces attractive positive; 0 beyond d_rupture = (1 + theta/2) V^(1/3)).\n"
    "Exit status 3, forces null: no valid toroidal bridge (status pinched or volume_too_large).\n";

int fail(const char *arg, const char *what)
{
  std::fprintf(stderr, "liquid-bridge: error: argument %s: %s\n%s", arg, what, kUsage);
  return 2;
}

bool parse_double(const char *s, double &out)
{
  if (!s || !*s) return false;
  errno = 0;
  char *end = nullptr;
  out = std::strtod(s, &end);
  return errno == 0 && end && *end == '\0' && std::isfinite(out);
}

void print_num(const char *key, double v, bool last = false)
{
  if (std::isfinite(v)) std::printf("\"%s\": %.17g%s", key, v, last ? "" : ", ");
  else std::printf("\"%s\": null%s", key, last ? "" : ", ");
}

// the command line's values (NAN: not given)
struct Options {
  double r1 = NAN, r2 = NAN, gap = NAN, theta_deg = NAN, volume = NAN, gamma = NAN;
  double mu = 0.0, vn = 0.0, dmin = 1e-5, dt = NAN, meff = NAN, nbridges = 1.0;
  bool r2_inf = false;
  // --dt or --meff given: also the implicit viscous force of the LIGGGHTS model
  bool implicit() const { return !std::isnan(dt) || !std::isnan(meff); }
};

// Reads "--name value" / "--name=value" options into o. Returns -1 when the options are read,
// else the exit status: 0 after --help, 2 on a bad option (reported by fail()).
int read_options(int argc, char **argv, Options &o)
{
  const int nopt = 12;
  const char *names[nopt] = {"--r1", "--r2", "--gap",  "--theta-deg", "--volume", "--gamma",
                             "--mu", "--vn", "--dmin", "--dt",        "--meff",   "--bridges"};
  double *targets[nopt] = {&o.r1, &o.r2, &o.gap,  &o.theta_deg, &o.volume, &o.gamma,
                           &o.mu, &o.vn, &o.dmin, &o.dt,        &o.meff,   &o.nbridges};
  bool seen[nopt] = {false};
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    std::string inline_val;
    bool has_inline = false;
    const std::size_t eq = a.find('=');
    if (a.rfind("--", 0) == 0 && eq != std::string::npos) {  // --name=value
      inline_val = a.substr(eq + 1);
      a = a.substr(0, eq);
      has_inline = true;
    }
    int which = -1;
    for (int k = 0; k < nopt; ++k)
      if (a == names[k]) which = k;
    if (which < 0) return fail(argv[i], "unknown argument");
    if (seen[which]) return fail(names[which], "given more than once");
    seen[which] = true;
    if (!has_inline && i + 1 >= argc) return fail(names[which], "missing value");
    const std::string val = has_inline ? inline_val : std::string(argv[++i]);
    if (which == 1 && (val == "inf" || val == "Inf" || val == "infinity")) {
      o.r2_inf = true;
      continue;
    }
    if (!parse_double(val.c_str(), *targets[which]))
      return fail(names[which], "not a finite number");
  }
  return -1;
}

// The values against their allowed ranges (kUsage): 0, or exit status 2 (reported by fail()).
int check_options(const Options &o)
{
  if (!(o.r1 > 0.0)) return fail("--r1", "required, must be > 0");
  if (!o.r2_inf && !(o.r2 > 0.0)) return fail("--r2", "required, must be > 0 or 'inf'");
  if (!(o.gap >= 0.0)) return fail("--gap", "required, must be >= 0");
  if (!(o.theta_deg >= 0.0 && o.theta_deg < 90.0))
    return fail("--theta-deg",
                "required, must satisfy 0 <= theta < 90 (theta >= 90 deg would be a "
                "non-wetting liquid whose bridge repels; not a pendular cohesion model)");
  if (!(o.volume > 0.0)) return fail("--volume", "required, must be > 0");
  if (!(o.gamma >= 0.0)) return fail("--gamma", "required, must be >= 0");
  if (!(o.mu >= 0.0)) return fail("--mu", "must be >= 0");
  if (!(o.dmin > 0.0)) return fail("--dmin", "must be > 0");
  if (o.implicit() && !(o.dt > 0.0)) return fail("--dt", "must be > 0 (needed with --meff)");
  if (o.implicit() && !(o.meff > 0.0)) return fail("--meff", "must be > 0 (needed with --dt)");
  if (!(o.nbridges >= 1.0)) return fail("--bridges", "must be >= 1");
  return 0;
}

const char *status_name(int status)
{
  using namespace wetdem::liquid_bridge;
  if (status == kPinched) return "pinched";
  if (status == kTooLarge) return "volume_too_large";
  if (status == kRuptured) return "ruptured";
  return "converged";
}

// The JSON object of the usage text for the solved bridge s of p at the options' gap.
void print_bridge(const Options &o, const wetdem::liquid_bridge::BridgeParams &p,
                  const wetdem::liquid_bridge::BridgeState &s)
{
  using namespace wetdem::liquid_bridge;
  const bool invalid = s.status == kPinched || s.status == kTooLarge;
  std::printf("{");
  if (s.status == kRuptured || invalid) {
    std::printf("\"beta1\": null, \"beta2\": null, \"rho1\": null, \"rho2\": null, ");
    print_num("F_static", invalid ? NAN : 0.0);
    print_num("F_viscous", invalid ? NAN : 0.0);
    print_num("c_viscous", invalid ? NAN : 0.0);
  } else {
    print_num("beta1", s.geo.beta1);
    print_num("beta2", beta2_of(s.geo));
    print_num("rho1", s.geo.kappa1 != 0.0 ? 1.0 / s.geo.kappa1 : NAN);
    print_num("rho2", s.geo.y_star);
    print_num("F_static", s.F_static);
    print_num("F_viscous", viscous_force(p, s.geo.y_star, o.gap, o.vn));
    print_num("c_viscous",
              viscous_coefficient(p.mu, p.d_min, half_inverse_reduced_radius(o.r1, p.k2),
                                  s.geo.y_star, o.gap));
  }
  print_num("c_lubrication", lubrication_dashpot(o.mu, o.r1 / (1.0 + o.r1 * p.k2), o.dmin));
  if (o.implicit()) {
    const double c_lub = lubrication_dashpot(o.mu, o.r1 / (1.0 + o.r1 * p.k2), o.dmin);
    print_num("dashpot_number", dashpot_number(c_lub, o.dt, o.meff));
    const double g = implicit_compliance(o.nbridges, 0.0, o.dt, 1.0 / o.meff);
    const double fi =
        s.status == kRuptured ? 0.0 : viscous_force_implicit(p, s.geo.y_star, o.gap, o.vn, g);
    print_num("F_viscous_implicit", invalid ? NAN : fi);
  }
  print_num("d_rupture", s.d_rupture);
  std::printf("\"status\": \"%s\"}\n", status_name(s.status));
}

}  // namespace

int main(int argc, char **argv)
{
  using namespace wetdem::liquid_bridge;
  Options o;
  int rc = read_options(argc, argv, o);
  if (rc >= 0) return rc;
  rc = check_options(o);
  if (rc != 0) return rc;

  const double k2 = o.r2_inf ? 0.0 : 1.0 / o.r2;
  const double theta = o.theta_deg * kPi / 180.0;
  const BridgeParams p = make_params(o.r1, k2, theta, o.gamma, o.mu, o.dmin);
  WarmStart warm = {0.0, 0.0, -1.0, 0.0};
  const BridgeState s = solve_bridge(p, o.gap, o.volume, warm);
  print_bridge(o, p, s);
  if (s.status == kPinched || s.status == kTooLarge) {
    std::fprintf(stderr,
                 "liquid-bridge: no valid toroidal bridge for these inputs (status %s: %s); "
                 "no force printed\n",
                 status_name(s.status),
                 s.status == kPinched ? "the neck closes before the rupture distance"
                                      : "the volume is beyond the pendular range of the model");
    return 3;
  }
  return 0;
}
