/* float -> int64 truncation (the run-time ABI's __aeabi_f2lz) without double precision.
 *
 * vtolkit's wrap_to_pi (include/vtolkit/math/angle.hpp) rounds through a `long long` cast. On a
 * Cortex-M4F, libgcc implements that cast as __aeabi_f2lz -> __aeabi_f2ulz, which converts to double
 * and calls the soft-float helpers __aeabi_f2d, __aeabi_dmul, __aeabi_dsub, __aeabi_d2uiz: ~100x the
 * cost of the float arithmetic around it, and a double-precision call on the float path
 * (docs/firmware.md). This definition takes precedence over libgcc's: one VCVT for |f| < 2^31 (every
 * angle wrap), exact bit arithmetic beyond, saturating like VCVT; NaN gives 0. */
#include <stdint.h>
#include <string.h>

/* The run-time ABI helpers use the base procedure call standard (argument in r0), also under
 * -mfloat-abi=hard. */
__attribute__((pcs("aapcs"))) int64_t __aeabi_f2lz(float f);
int64_t __aeabi_f2lz(float f) {
  if (f > -2147483648.0f && f < 2147483648.0f) return (int32_t)f; /* vcvt.s32.f32 truncates */
  if (f != f) return 0;
  uint32_t u;
  memcpy(&u, &f, sizeof u);
  const int negative = (u >> 31) != 0;
  const int exponent = (int)((u >> 23) & 0xffu) - 127; /* >= 31 here */
  if (exponent >= 63) return negative ? INT64_MIN : INT64_MAX;
  const uint64_t magnitude = (uint64_t)((u & 0x7fffffu) | 0x800000u) << (exponent - 23);
  return negative ? -(int64_t)magnitude : (int64_t)magnitude;
}
