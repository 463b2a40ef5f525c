// History layout shared by the lsd adapters. The tangential and rolling adapters register the
// offset of their history block with ContactModelBase::add_history_offset under the name of its
// first value, and find each other (and the normal adapter finds the tangential block) with
// get_history_offset. The tangential block is, in registration order (tangential_model_lsd_impl.h):
//   lsd_xi_x, lsd_xi_y, lsd_xi_z, lsd_xi_step, lsd_gammat, lsd_gamman
#ifndef WETDEM_LSD_HISTORY_LAYOUT_H
#define WETDEM_LSD_HISTORY_LAYOUT_H

namespace wetdem_liggghts {

constexpr const char *kTangentialLsdHistory = "lsd_xi_x";
constexpr const char *kRollingLsdHistory = "lsd_roll_x";

// positions inside the tangential block
constexpr int kTangentialStampSlot = 3;    // lsd_xi_step: contact stamp (kernels/lsd_common.h)
constexpr int kTangentialGammaNSlot = 5;   // lsd_gamman: gamma_n of the contact (model lsd)

}  // namespace wetdem_liggghts

#endif
