// WETDEM_HOT_INLINE: force inlining of the per-contact step functions into the contact loop
// (GCC/Clang); the compiler's size heuristics otherwise keep them out of line (measured: -3 %
// instructions on a dense bed for the adapters, see docs/contact-model-lsd.md "Speed").
#ifndef WETDEM_KERNELS_INLINE_H
#define WETDEM_KERNELS_INLINE_H

#if defined(__GNUC__)
#define WETDEM_HOT_INLINE inline __attribute__((always_inline))
#else
#define WETDEM_HOT_INLINE inline
#endif

#endif
