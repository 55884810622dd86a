// VTOLKIT_ALWAYS_INLINE: for the small stages of the control law that GCC 12 otherwise leaves as
// calls (the inversion, the runtime-selected thrust law): measured ~25% of a closed-loop run.
#pragma once

#if defined(__GNUC__) || defined(__clang__)
#define VTOLKIT_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define VTOLKIT_ALWAYS_INLINE inline
#endif
