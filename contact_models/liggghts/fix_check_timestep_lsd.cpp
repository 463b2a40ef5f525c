// fix check/timestep/lsd: see fix_check_timestep_lsd.h and docs/stability.md.
// The critical steps are those of kernels/critical_timestep.h and kernels/lsd_timestep.h; the
// lsd coefficients are read and built by the same functions as the adapters'
// (detail/lsd_properties.h, kernels/lsd_coefficients.h), so that what is checked is what runs.
#include "fix_check_timestep_lsd.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mpi.h>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_mesh_surface.h"
#include "fix_property_global.h"
#include "fix_template_sphere.h"
#include "fix_wall_gran.h"
#include "force.h"
#include "modify.h"
#include "neighbor.h"
#include "pair_gran.h"
#include "properties.h"
#include "tri_mesh.h"
#include "update.h"

#include "detail/check_timestep_default.h"
#include "detail/lsd_properties.h"
#include "detail/unread_properties.h"
#include "kernels/contact_geometry.h"
#include "kernels/critical_timestep.h"
#include "kernels/lsd_coefficients.h"
#include "kernels/lsd_timestep.h"

using namespace LAMMPS_NS;
using namespace FixConst;
namespace ts = wetdem::timestep;

namespace {

const char *const kStyle = "check/timestep/lsd";

double parse_fraction(Error *error, const char *kw, const char *s)
{
  char *end = NULL;
  const double f = strtod(s, &end);
  if (end == s || *end != '\0' || !(f > 0.0) || f > 1.0) {
    char msg[200];
    snprintf(msg, sizeof msg, "fix %s: %s must be a number in (0, 1], got '%s'", kStyle, kw, s);
    error->all(FLERR, msg);
  }
  return f;
}

double parse_nonnegative(Error *error, const char *kw, const char *s)
{
  char *end = NULL;
  const double v = strtod(s, &end);
  if (end == s || *end != '\0' || !(v >= 0.0)) {
    char msg[200];
    snprintf(msg, sizeof msg, "fix %s: %s must be a number >= 0, got '%s'", kStyle, kw, s);
    error->all(FLERR, msg);
  }
  return v;
}

}  // namespace

/* ---------------------------------------------------------------------- */

FixCheckTimestepLSD::FixCheckTimestepLSD(LAMMPS *lmp, int narg, char **arg)
  : Fix(lmp, narg, arg), warnflag_(false), warn_unread_(false), f_spring_(0.2), f_travel_(1.0),
    vmax_user_(0.0), ntypes_(0), limiting_(-1), ratio_safe_(0.0)
{
  int every = 1000;
  for (int iarg = 3; iarg < narg; iarg += 2) {
    const char *kw = arg[iarg];
    if (iarg + 1 >= narg) {
      char msg[200];
      snprintf(msg, sizeof msg, "fix %s: keyword %s needs a value", kStyle, kw);
      error->all(FLERR, msg);
    }
    const char *val = arg[iarg + 1];
    if (strcmp(kw, "warn") == 0) {
      if (strcmp(val, "yes") == 0) warnflag_ = true;
      else if (strcmp(val, "no") == 0) warnflag_ = false;
      else error->all(FLERR, "fix check/timestep/lsd: warn must be yes or no");
    } else if (strcmp(kw, "unknown_properties") == 0) {
      if (strcmp(val, "warn") == 0) warn_unread_ = true;
      else if (strcmp(val, "error") == 0) warn_unread_ = false;
      else error->all(FLERR, "fix check/timestep/lsd: unknown_properties must be error or warn");
    } else if (strcmp(kw, "spring_fraction") == 0) {
      f_spring_ = parse_fraction(error, kw, val);
    } else if (strcmp(kw, "travel_fraction") == 0) {
      f_travel_ = parse_fraction(error, kw, val);
    } else if (strcmp(kw, "vmax") == 0) {
      vmax_user_ = parse_nonnegative(error, kw, val);
    } else if (strcmp(kw, "every") == 0) {
      const double e = parse_nonnegative(error, kw, val);
      if (e != std::floor(e) || e > 1e9)
        error->all(FLERR, "fix check/timestep/lsd: every must be a whole number of steps >= 0");
      every = static_cast<int>(e);
    } else {
      char msg[300];
      snprintf(
          msg, sizeof msg,
          "fix %s: unknown keyword '%s' (allowed: warn unknown_properties "
          "spring_fraction travel_fraction vmax every; the liquid bridge's viscous dashpot is implicit "
          "and has no step limit)",
          kStyle, kw);
      error->all(FLERR, msg);
    }
  }
  nevery = every;
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extscalar = 0;
  extvector = 0;
}

int FixCheckTimestepLSD::setmask() { return nevery > 0 ? END_OF_STEP : 0; }

void FixCheckTimestepLSD::init()
{
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "fix check/timestep/lsd needs atom_style sphere (per-atom radius and mass)");
}

void FixCheckTimestepLSD::setup(int)
{
  report_unread_properties();
  evaluate(true);
}

void FixCheckTimestepLSD::end_of_step() { evaluate(false); }

double FixCheckTimestepLSD::compute_scalar() { return ratio_safe_; }

double FixCheckTimestepLSD::compute_vector(int n)
{
  if (limiting_ < 0) return 0.0;
  const Term &t = terms_[limiting_];
  if (n == 0) return t.t_crit;
  if (n == 1) return t.fraction * t.t_crit;
  if (n == 2) return update->dt / t.t_crit;
  return 0.0;
}

/* ----------------------------------------------------------------------
   per-type smallest mass, smallest m r^2 and radius range over the atoms of the group that
   exist now (MPI reduction) and the spheres that insertion templates will create
------------------------------------------------------------------------- */

void FixCheckTimestepLSD::gather_type_stats()
{
  ntypes_ = atom->get_properties()->max_type();
  if (atom->ntypes > ntypes_) ntypes_ = atom->ntypes;
  const int n = ntypes_ + 1;
  std::vector<double> cnt(n, 0.0), mmin(n, 1e300), amin(n, 1e300), rmin(n, 1e300), rmax(n, 0.0);
  const int nlocal = atom->nlocal;
  const int *type = atom->type;
  const int *mask = atom->mask;
  const double *rmass = atom->rmass, *radius = atom->radius;
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const int t = type[i];
    if (t < 1 || t > ntypes_) continue;
    const double m = rmass[i], r = radius[i];
    cnt[t] += 1.0;
    mmin[t] = std::min(mmin[t], m);
    amin[t] = std::min(amin[t], m * r * r);
    rmin[t] = std::min(rmin[t], r);
    rmax[t] = std::max(rmax[t], r);
  }
  MPI_Allreduce(MPI_IN_PLACE, cnt.data(), n, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(MPI_IN_PLACE, mmin.data(), n, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(MPI_IN_PLACE, amin.data(), n, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(MPI_IN_PLACE, rmin.data(), n, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(MPI_IN_PLACE, rmax.data(), n, MPI_DOUBLE, MPI_MAX, world);

  // spheres still to be inserted (fix particletemplate/sphere: one type, radius range,
  // mean density = expected mass / expected volume)
  const int ntpl = modify->n_fixes_style_strict("particletemplate/sphere");
  for (int k = 0; k < ntpl; ++k) {
    FixTemplateSphere *ft = static_cast<FixTemplateSphere *>(
        modify->find_fix_style_strict("particletemplate/sphere", k));
    if (!ft || ft->mintype() != ft->maxtype()) continue;
    const int t = ft->mintype();
    if (t < 1 || t > ntypes_ || !(ft->volexpect() > 0.0)) continue;
    const double rho = ft->massexpect() / ft->volexpect();
    const double r0 = ft->min_rad(), r1 = ft->max_rad();
    const double m0 = rho * 4.0 / 3.0 * ts::kPi * r0 * r0 * r0;
    cnt[t] += 1.0;
    mmin[t] = std::min(mmin[t], m0);
    amin[t] = std::min(amin[t], m0 * r0 * r0);
    rmin[t] = std::min(rmin[t], r0);
    rmax[t] = std::max(rmax[t], r1);
  }

  stats_.assign(n, TypeStats());
  for (int t = 1; t <= ntypes_; ++t) {
    stats_[t].count = cnt[t];
    stats_[t].m_min = mmin[t];
    stats_[t].a_min = amin[t];
    stats_[t].r_min = rmin[t];
    stats_[t].r_max = rmax[t];
  }
}

/* ----------------------------------------------------------------------
   terms of one contact-model instance: the pair style (wall_fix == NULL) or one fix wall/gran
------------------------------------------------------------------------- */

namespace {

// The contact-model instance and which of the pack's models it uses.
struct ContactInstance {
  PairGran *pg = NULL;      // the pair style, or
  FixWallGran *fwg = NULL;  // one fix wall/gran
  bool lsd = false;         // model lsd (with tangential lsd and rolling_friction lsd)
};

ContactInstance contact_instance(Force *force, Fix *wall_fix, bool is_pair_style)
{
  ContactInstance c;
  if (is_pair_style) c.pg = static_cast<PairGran *>(force->pair_match("gran", 1));
  else c.fwg = static_cast<FixWallGran *>(wall_fix);
  if (!c.pg && !c.fwg) return c;
  auto match = [&](const char *kind, const char *name) {
    return c.pg ? c.pg->contact_match(kind, name) : c.fwg->contact_match(kind, name);
  };
  // an unknown model name maps to id 0 (= "off") in LIGGGHTS' factory: test "off" first; the
  // three lsd keywords come together (detail/lsd_coupling.h)
  // (cohesion liquid_bridge has no term: its viscous dashpot is integrated implicitly, stable at
  // any step, kernels/liquid_bridge_toroidal.h; the model prints its c dt/m*)
  c.lsd = match("normal", "lsd");
  return c;
}

// (i, j) pairs to check: particle types present x (particle types present | wall types)
std::vector<std::pair<int, int>> pairs_to_check(const ContactInstance &c,
                                                const std::vector<int> &present, int nt)
{
  std::vector<std::pair<int, int>> pairs;
  if (c.pg) {
    for (size_t a = 0; a < present.size(); ++a)
      for (size_t b = a; b < present.size(); ++b)
        pairs.push_back(std::make_pair(present[a], present[b]));
    return pairs;
  }
  std::vector<int> wtypes;
  if (c.fwg->is_mesh_wall()) {
    for (int k = 0; k < c.fwg->n_meshes(); ++k)
      wtypes.push_back(c.fwg->mesh_list()[k]->atomTypeWall());
  } else {
    wtypes.push_back(c.fwg->atom_type_wall());
  }
  std::sort(wtypes.begin(), wtypes.end());
  wtypes.erase(std::unique(wtypes.begin(), wtypes.end()), wtypes.end());
  for (int ti : present)
    for (int tw : wtypes)
      if (tw >= 1 && tw <= nt) pairs.push_back(std::make_pair(ti, tw));
  return pairs;
}

}  // namespace

void FixCheckTimestepLSD::add_contact_terms(Fix *wall_fix, bool is_pair_style)
{
  const ContactInstance c = contact_instance(force, wall_fix, is_pair_style);
  if (!c.lsd) return;

  // the coefficients the adapters run with: the same reader and builders
  PropertyRegistry registry(lmp);
  const int nreg = registry.max_type();
  const std::vector<wetdem::LsdPairCoefficients> coeff =
      wetdem_liggghts::map_pairs<wetdem::LsdPairCoefficients>(
          wetdem_liggghts::read_lsd_properties(lmp, registry, wetdem_liggghts::kLsdAll),
          [](const wetdem::LsdPairProperties &p) { return wetdem::lsd_pair_coefficients(p); });

  std::vector<int> present;
  for (int t = 1; t <= ntypes_; ++t)
    if (stats_[t].count > 0.0) present.push_back(t);
  const bool wall = (c.fwg != NULL);
  for (const auto &pr : pairs_to_check(c, present, ntypes_)) {
    const int i = pr.first, j = pr.second;
    if (i > nreg || j > nreg) continue;  // no properties for these types (the models stop first)
    // worst case of the type pair: lightest, largest (R*), smallest m r^2 (wall: j infinite)
    const TypeStats &si = stats_[i];
    const wetdem::geometry::ContactGeometry g = {
        wetdem::geometry::effective_radius(si.r_max, wall ? 0.0 : stats_[j].r_max),
        wetdem::geometry::effective_mass(si.m_min, wall ? 0.0 : stats_[j].m_min),
        wetdem::geometry::rolling_inertia(si.a_min, wall ? 0.0 : stats_[j].a_min)};
    const wetdem::LsdPairCoefficients &cf = coeff[i * (nreg + 1) + j];
    add_lsd_terms(i, j, wall, cf, g);
  }
}

// the four spring-dashpot elements of one type pair (an element that is off has no term)
void FixCheckTimestepLSD::add_lsd_terms(int i, int j, bool wall,
                                        const wetdem::LsdPairCoefficients &c,
                                        const wetdem::geometry::ContactGeometry &g)
{
  const wetdem::LsdCriticalSteps s = wetdem::lsd_critical_steps(c, g);
  const std::pair<const char *, double> elements[4] = {{"normal spring-dashpot", s.normal},
                                                       {"tangential spring-dashpot", s.tangential},
                                                       {"rolling spring-dashpot", s.rolling},
                                                       {"twisting spring-dashpot", s.twisting}};
  for (const auto &e : elements)
    if (std::isfinite(e.second)) terms_.push_back({e.first, i, j, wall, e.second, f_spring_});
}

/* ----------------------------------------------------------------------
   fix property/global that no model or fix read (detail/unread_properties.h); only where the
   pack's lsd models are used
------------------------------------------------------------------------- */

void FixCheckTimestepLSD::report_unread_properties()
{
  bool lsd = contact_instance(force, NULL, true).lsd;
  const int nwall = modify->n_fixes_style_strict("wall/gran");
  for (int w = 0; w < nwall && !lsd; ++w)
    lsd = contact_instance(force, modify->find_fix_style_strict("wall/gran", w), false).lsd;
  if (!lsd) return;
  const wetdem_liggghts::PropertyNames p = wetdem_liggghts::property_names(modify);
  if (p.unread.empty()) return;

  std::vector<std::string> known = p.read, lsd_names;
  for (const wetdem_liggghts::LsdPropertySpec &spec : wetdem_liggghts::kLsdProperties)
    lsd_names.push_back(spec.name);
  known.insert(known.end(), lsd_names.begin(), lsd_names.end());
  std::string list;
  for (const std::string &name : p.unread) {
    const std::vector<std::string> near = wetdem_liggghts::close_matches(name, known);
    list += (list.empty() ? "" : "; ") + name;
    if (!near.empty()) {
      list += " (did you mean";
      for (size_t k = 0; k < near.size() && k < 3; ++k) list += (k ? ", " : " ") + near[k];
      list += "?)";
    }
  }
  std::string all;
  for (const std::string &n : lsd_names) all += " " + n;
  const std::string msg = std::string("check/timestep/lsd: fix property/global ") + list +
                          ": read by no model or fix of this run, so it has no effect (a misspelt "
                          "optional property leaves its default in force). Properties of the lsd "
                          "models:" +
                          all +
                          ". Remove or rename it, or use 'fix ... "
                          "check/timestep/lsd unknown_properties warn' to run anyway";
  if (warn_unread_) {
    if (comm->me == 0) error->warning(FLERR, msg.c_str());
  } else {
    error->all(FLERR, msg.c_str());
  }
}

/* ----------------------------------------------------------------------
   neighbour-list travel: fastest particle of the group (or vmax), fastest moving mesh node
------------------------------------------------------------------------- */

void FixCheckTimestepLSD::add_travel_term()
{
  double v2max = 0.0;
  const int nlocal = atom->nlocal;
  double **v = atom->v;
  const int *mask = atom->mask;
  for (int i = 0; i < nlocal; ++i)
    if (mask[i] & groupbit)
      v2max = std::max(v2max, v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]);
  double vmesh2 = 0.0;
  const int nwall = modify->n_fixes_style_strict("wall/gran");
  for (int w = 0; w < nwall; ++w) {
    FixWallGran *fwg = static_cast<FixWallGran *>(modify->find_fix_style_strict("wall/gran", w));
    if (!fwg || !fwg->is_mesh_wall()) continue;
    for (int k = 0; k < fwg->n_meshes(); ++k) {
      TriMesh *mesh = fwg->mesh_list()[k]->triMesh();
      if (!mesh->isMoving() || mesh->prop().getElementPropertyIndex("v") == -1) continue;
      MultiVectorContainer<double, 3, 3> *vn =
          mesh->prop().getElementProperty<MultiVectorContainer<double, 3, 3>>("v");
      const int ntri = mesh->sizeLocal();
      for (int t = 0; t < ntri; ++t)
        for (int node = 0; node < 3; ++node) {
          const double *vv = vn->begin()[t][node];
          vmesh2 = std::max(vmesh2, vv[0] * vv[0] + vv[1] * vv[1] + vv[2] * vv[2]);
        }
    }
  }
  double loc[2] = {v2max, vmesh2}, glob[2];
  MPI_Allreduce(loc, glob, 2, MPI_DOUBLE, MPI_MAX, world);
  const double vp = std::max(std::sqrt(glob[0]), vmax_user_);
  const double vm = std::sqrt(glob[1]);
  const double vrel = std::max(2.0 * vp, vp + vm);
  const int nsteps = std::max(1, std::max(neighbor->every, neighbor->delay));
  const double skin = neighbor->skin;
  if (!(vrel > 0.0) || !(skin > 0.0)) return;
  char name[200];
  snprintf(name, sizeof name,
           "neighbour-list travel (skin %.3g m, relative speed %.3g m/s, "
           "%d step(s) between list builds)",
           skin, vrel, nsteps);
  terms_.push_back(
      {name, 0, 0, false, ts::skin_travel_critical_step(skin, vrel, nsteps), f_travel_});
}

/* ---------------------------------------------------------------------- */

// limiting_ = the term with the smallest allowed step; returns the term with the smallest
// critical step (-1: none)
int FixCheckTimestepLSD::find_limits()
{
  int smallest = -1;
  for (size_t k = 0; k < terms_.size(); ++k) {
    if (!std::isfinite(terms_[k].t_crit)) continue;
    // ties (e.g. the default tangential element has exactly the normal one's step) go to the
    // element listed first
    const double tie = 1.0 - 1e-9;
    if (limiting_ < 0 || terms_[k].fraction * terms_[k].t_crit <
                             tie * terms_[limiting_].fraction * terms_[limiting_].t_crit)
      limiting_ = static_cast<int>(k);
    if (smallest < 0 || terms_[k].t_crit < tie * terms_[smallest].t_crit)
      smallest = static_cast<int>(k);
  }
  return smallest;
}

// Print the verdict line at the setup of a run unless it is the same as the last one printed
// (inputs that settle a bed in many short runs), and on a re-check when the verdict or the
// limiting element changed. Returns whether it was printed.
bool FixCheckTimestepLSD::print_verdict(const char *line, bool at_setup, bool exceeded)
{
  const Term &L = terms_[limiting_];
  char keybuf[600];
  snprintf(keybuf, sizeof keybuf, "%s|%d|%d|%d|%d", L.name.substr(0, 40).c_str(), L.itype, L.jtype,
           L.wall ? 1 : 0, exceeded ? 1 : 0);
  const std::string key(keybuf);
  const bool report = at_setup ? last_line_ != line : key != last_key_;
  last_key_ = key;
  if (report) {
    last_line_ = line;
    if (comm->me == 0) {
      if (screen) fprintf(screen, "%s\n", line);
      if (logfile) fprintf(logfile, "%s\n", line);
    }
  }
  return report;
}

void FixCheckTimestepLSD::evaluate(bool at_setup)
{
  terms_.clear();
  limiting_ = -1;
  ratio_safe_ = 0.0;
  gather_type_stats();
  add_contact_terms(NULL, true);
  const int nwall = modify->n_fixes_style_strict("wall/gran");
  for (int w = 0; w < nwall; ++w)
    add_contact_terms(modify->find_fix_style_strict("wall/gran", w), false);
  add_travel_term();
  const int smallest = find_limits();

  const double dt = update->dt;
  char line[1024];
  if (limiting_ < 0) {
    snprintf(line, sizeof line,
             "check/timestep/lsd: dt = %g s; no lsd contact element and no "
             "motion yet: nothing limits the step",
             dt);
    if (at_setup && comm->me == 0) {
      if (screen) fprintf(screen, "%s\n", line);
      if (logfile) fprintf(logfile, "%s\n", line);
    }
    return;
  }

  auto describe = [](const Term &t, char *buf, size_t len) {
    if (t.itype == 0) snprintf(buf, len, "%s", t.name.c_str());
    else if (t.wall)
      snprintf(buf, len, "%s, atom type %d - wall type %d", t.name.c_str(), t.itype, t.jtype);
    else snprintf(buf, len, "%s, atom types %d-%d", t.name.c_str(), t.itype, t.jtype);
  };
  const Term &L = terms_[limiting_];
  const wetdem::timestep::Limit limit{L.t_crit, L.fraction};
  const double safe = limit.safe_dt();
  ratio_safe_ = dt / safe;
  const bool exceeded = limit.violated(dt);
  char what[400];
  describe(L, what, sizeof what);
  int pos =
      snprintf(line, sizeof line,
               "check/timestep/lsd: dt = %g s, critical step %g s (%s), "
               "dt/t_crit = %.3g (allowed %.3g), largest safe dt = %g s: %s",
               dt, L.t_crit, what, dt / L.t_crit, L.fraction, safe, exceeded ? "EXCEEDED" : "ok");
  if (smallest != limiting_ && pos > 0 && pos < static_cast<int>(sizeof line)) {
    char what2[400];
    describe(terms_[smallest], what2, sizeof what2);
    snprintf(line + pos, sizeof line - pos, "; smallest critical step %g s (%s)",
             terms_[smallest].t_crit, what2);
  }

  const bool report = print_verdict(line, at_setup, exceeded);
  if (!exceeded || (warnflag_ && !report)) return;

  char msg[1400];
  snprintf(msg, sizeof msg,
           "check/timestep/lsd: dt = %g s exceeds the limit of the %s: "
           "dt/t_crit = %.3g > %.3g allowed; largest safe dt = %g s (reduce the timestep, "
           "soften the element, or use 'fix ... check/timestep/lsd warn yes' to run anyway)",
           dt, what, dt / L.t_crit, L.fraction, safe);
  if (warnflag_) {
    if (comm->me == 0) error->warning(FLERR, msg);
  } else {
    error->all(FLERR, msg);
  }
}

/* ---------------------------------------------------------------------- */

namespace wetdem_liggghts {

void ensure_check_timestep_lsd(LAMMPS *lmp)
{
  if (lmp->modify->n_fixes_style_strict(kStyle) > 0) return;
  const char *args[3] = {"wetdem_check_timestep", "all", kStyle};
  lmp->modify->add_fix(3, const_cast<char **>(args));
}

}  // namespace wetdem_liggghts
