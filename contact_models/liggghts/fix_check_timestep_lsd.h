// fix ID group check/timestep/lsd [keyword value ...]
//
// Time-step check of this pack's contact models (normal/tangential/rolling_friction lsd), for
// particle pairs and particle-wall contacts. At the setup of
// every run it prints one line (unless identical to the last one printed, as in a bed settled
// by many short runs): dt, the critical step of the limiting element, its name and
// types, dt / t_crit, and the largest safe dt. If dt exceeds the allowed fraction of any
// element's critical step it stops with an error naming the element and the largest safe dt
// (keyword `warn yes` turns the error into a warning). Physics: kernels/critical_timestep.h,
// docs/stability.md.
//
// Keywords (defaults in brackets):
//   warn yes|no            warning instead of error [no]
//   unknown_properties error|warn
//                          a fix property/global that no model or fix reads (e.g. a misspelt
//                          optional property, which would leave its default in force) stops the
//                          run, or gives a warning [error]; checked at the setup of every run
//                          where the pack's lsd models are used
//   spring_fraction f      allowed dt / t_crit of the spring-dashpot elements [0.2]
//   travel_fraction f      allowed relative travel between two neighbour-list builds / skin [1.0]
//   vmax v                 particle speed [m/s] assumed at least for the travel term [0]
//   every N                re-check every N steps (new types inserted, travel) [1000]; 0 = setup only
// The liquid bridge's viscous dashpot (cohesion liquid_bridge) has no term: it is integrated
// implicitly, stable at any step (kernels/liquid_bridge_toroidal.h); the model prints its c dt/m*.
// Output: scalar = dt / (largest safe dt) (> 1: limit exceeded); vector = (t_crit of the
// limiting element, largest safe dt, dt / t_crit).
#ifdef FIX_CLASS

// LIGGGHTS turns the style name into a string: no spaces in it
// clang-format off
FixStyle(check/timestep/lsd,FixCheckTimestepLSD)
// clang-format on

#else

#ifndef WETDEM_FIX_CHECK_TIMESTEP_LSD_H
#define WETDEM_FIX_CHECK_TIMESTEP_LSD_H

#include <string>
#include <vector>
#include "fix.h"

namespace wetdem {
struct LsdPairCoefficients;
struct NormalLSD;
namespace geometry {
struct ContactGeometry;
}
}  // namespace wetdem

namespace LAMMPS_NS {

class FixCheckTimestepLSD : public Fix
{
public:
  FixCheckTimestepLSD(class LAMMPS *, int, char **);
  int setmask();
  void init();
  void setup(int);
  void end_of_step();
  double compute_scalar();
  double compute_vector(int);

  // one checked element of one type pair (or particle type - wall type)
  struct Term {
    std::string name;  // e.g. "normal spring-dashpot"
    int itype, jtype;  // atom types; jtype is a wall type if wall
    bool wall;
    double t_crit;    // critical step [s]
    double fraction;  // allowed dt / t_crit
  };

private:
  struct TypeStats {  // per atom type, over the atoms present and the insertion templates
    double count;
    double m_min;         // smallest mass [kg]
    double a_min;         // smallest m r^2 [kg m^2]
    double r_min, r_max;  // radius range [m]
  };

  void gather_type_stats();
  void add_contact_terms(class LAMMPS_NS::Fix *wall_fix, bool is_pair_style);
  void add_lsd_terms(int i, int j, bool wall, const wetdem::LsdPairCoefficients &c,
                     const wetdem::geometry::ContactGeometry &g);
  void add_travel_term();
  void report_unread_properties();
  void evaluate(bool at_setup);
  int find_limits();
  bool print_verdict(const char *line, bool at_setup, bool exceeded);

  bool warnflag_;
  bool warn_unread_;  // unknown_properties warn
  double f_spring_, f_travel_, vmax_user_;
  int ntypes_;
  std::vector<TypeStats> stats_;
  std::vector<Term> terms_;
  int limiting_;           // index into terms_, -1 if none
  double ratio_safe_;      // dt / safe dt of the limiting term
  std::string last_key_;   // verdict of the last evaluation (re-checks print only on change)
  std::string last_line_;  // last line printed (a run's setup repeats it only if it changed)
};

}  // namespace LAMMPS_NS

#endif
#endif
