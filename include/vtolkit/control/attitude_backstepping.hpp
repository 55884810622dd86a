// Roll backstepping (3.24)-(3.25): with zeta1 = theta - k2 and zeta2 = omega - k2',
//   u2 = k2'' - d1 zeta1 - d2 zeta2,
// so that zeta1'' = -d1 zeta1 - d2 zeta1' exactly along solutions.
#pragma once

namespace vtolkit {

template <class S>
struct AttitudeGains {
  S d1 = S(1);  ///< roll-error stiffness [1/s^2]
  S d2 = S(2);  ///< roll-error damping [1/s]
};

template <class S>
struct RollBacksteppingResult {
  S u2, zeta1, zeta2;
};

template <class S>
struct RollBackstepping {
  AttitudeGains<S> gains;
  RollBacksteppingResult<S> compute(S theta, S omega, S k2, S k2_dot, S k2_ddot) const noexcept {
    const S zeta1 = theta - k2;
    const S zeta2 = omega - k2_dot;                                 // (3.24)
    return {k2_ddot - gains.d1 * zeta1 - gains.d2 * zeta2, zeta1, zeta2};  // (3.25)
  }
};

}  // namespace vtolkit
