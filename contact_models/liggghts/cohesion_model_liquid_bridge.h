// LIGGGHTS registration of the toroidal liquid-bridge cohesion model (Gao et al. 2011, Eq. 4):
//   pair_style gran model ... cohesion liquid_bridge [volume_fixed on|off]
//   fix wall/gran ... model ... cohesion liquid_bridge
// Only this line is seen where LIGGGHTS collects model identifiers; the implementation is in
// detail/cohesion_model_liquid_bridge_impl.h (physics: kernels/liquid_bridge_toroidal.h).
#ifdef COHESION_MODEL
COHESION_MODEL(COHESION_LIQUID_BRIDGE, liquid_bridge, 20)
#else
#include "detail/cohesion_model_liquid_bridge_impl.h"
#endif
