// Hooks for contact loops of a contact model's own (cmake/patches/0007-contact-loop-hooks.patch).
// LIGGGHTS' generic pair loop (PairStyles::Granular<ContactModel>::compute_force, pair_gran_base.h)
// and wall contact (Walls::Granular<ContactModel>::compute_force, fix_wall_gran_base.h) first call
//   wetpack::FastPairLoop<ContactModel>::run(...)      the whole pass over the neighbour list
//   wetpack::FastWallContact<ContactModel>::run(...)   one particle-wall contact
// and FixWallGran::post_force_primitive (through Walls::Granular<ContactModel>::primitive_loop)
//   wetpack::FastWallContact<ContactModel>::run_primitive(...)   the whole pass over a primitive
//                                                                 wall's neighbours
// and do their own work only when it returns false. These primary templates return false: every
// model runs LIGGGHTS' generic code. The pack's lsd models specialise them
// (wetpack_fast_loop_lsd.h, included at the end of contact_models.h).
#ifndef WETPACK_FAST_LOOP_H
#define WETPACK_FAST_LOOP_H

namespace LAMMPS_NS {
class LAMMPS;
class PairGran;
class FixWallGran;
class FixMeshSurface;
class TriMesh;
class PrimitiveWall;
}  // namespace LAMMPS_NS

namespace LIGGGHTS {
namespace ContactModels {
struct SurfacesIntersectData;
}
}  // namespace LIGGGHTS

namespace wetpack {

// What FixWallGran::post_force_primitive hands to a contact model's loop over a primitive wall's
// neighbours (its members of the pass, cmake/patches/0008-primitive-wall-loop-hook.patch)
struct PrimitiveWallPass {
  LAMMPS_NS::PrimitiveWall *wall;
  const int *neighbors;  // the wall's neighbour list, nneighbors local atom indices
  int nneighbors;
  double **x;
  const double *radius;
  const int *mask;
  int groupbit;
  double cutneighmax;                  // neighbor->cutneighmax
  double contact_distance_multiplier;  // the walls' contact distance factor - 1
  double **c_history;                  // per-atom wall history, dnum values each
  int dnum;
  const double *angvel_w, *angvel_o;  // keyword ang_vel (NULL: the wall does not turn)
};

template<typename ContactModel>
struct FastPairLoop {
  static bool run(LAMMPS_NS::LAMMPS *, LAMMPS_NS::PairGran *, ContactModel &, int, int, int)
  {
    return false;
  }
};

template<typename ContactModel>
struct FastWallContact {
  static bool run(LAMMPS_NS::LAMMPS *, LAMMPS_NS::FixWallGran *, ContactModel &,
                  LIGGGHTS::ContactModels::SurfacesIntersectData &, bool, double *,
                  LAMMPS_NS::FixMeshSurface *, int, LAMMPS_NS::TriMesh *, int)
  {
    return false;
  }
  static bool run_primitive(LAMMPS_NS::LAMMPS *, LAMMPS_NS::FixWallGran *, ContactModel &,
                            const PrimitiveWallPass &)
  {
    return false;
  }
};

}  // namespace wetpack

#endif
