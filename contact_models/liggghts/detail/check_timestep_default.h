// Hook for the lsd adapters: make fix check/timestep/lsd active by default.
// ensure_check_timestep_lsd(lmp) adds `fix wetdem_check_timestep all check/timestep/lsd` unless
// the input already defines a fix of that style. Call it from a pair-style model's
// connectToProperties (it runs in force->init(), before Modify::init(), where adding a fix is
// safe, as stock easo/capillary/viscous does for its fix liquidtransfer); not from a wall's,
// whose init runs inside Modify::init(). Defined in fix_check_timestep_lsd.cpp.
#ifndef WETDEM_CHECK_TIMESTEP_DEFAULT_H
#define WETDEM_CHECK_TIMESTEP_DEFAULT_H

namespace LAMMPS_NS {
class LAMMPS;
}

namespace wetdem_liggghts {
void ensure_check_timestep_lsd(LAMMPS_NS::LAMMPS *lmp);
}

#endif
