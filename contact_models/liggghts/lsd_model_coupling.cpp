// Compile-time check of the whitelist (contact_models/contact_models.whitelist): model lsd,
// tangential lsd and rolling_friction lsd are one contact model (detail/lsd_coupling.h), so a
// compiled combination has all three or none of them.
#include "contact_models.h"

namespace {

using namespace LIGGGHTS::ContactModels;

constexpr bool lsd_elements_together(int normal, int tangential, int rolling)
{
  return (normal == LSD) == (tangential == TANGENTIAL_LSD) &&
         (tangential == TANGENTIAL_LSD) == (rolling == ROLLING_LSD);
}

#define GRAN_MODEL(MODEL, TANGENTIAL, COHESION, ROLLING, SURFACE)                               \
  static_assert(lsd_elements_together(MODEL, TANGENTIAL, ROLLING),                              \
                "contact_models.whitelist: model lsd, tangential lsd and rolling_friction lsd " \
                "must be used together: " #MODEL " " #TANGENTIAL " " #ROLLING);
#include "style_contact_model.h"
#undef GRAN_MODEL

}  // namespace
