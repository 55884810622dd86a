// Wind models of the aero plants (docs/wind.md): the wind w(t) the drag sees through the
// air-relative velocity v - w. Header-only, templated on the scalar, no heap.
//   * constant wind: the plant's `wind` member (aero_vtol6.hpp, aero_pvtol.hpp), unchanged;
//   * a discrete "1-cosine" gust in time (docs/wind.md#gust): with tau = (t - t0)/T,
//       ramp  (MIL-F-8785C's discrete gust): w = Vm (1 - cos(pi tau))/2 for 0 <= tau <= 1, Vm after;
//       pulse (the full 1-cosine):            w = Vm (1 - cos(pi tau))/2 for 0 <= tau <= 2, 0 after;
//     T = dm/V is the time the gust takes to build up (dm: the gust length over which it builds up);
//   * Dryden continuous turbulence (docs/wind.md#dryden): the MIL-F-8785C low-altitude spectra
//       Phi_u(W) = sigma_u^2 (2 L_u/pi) / (1 + (L_u W)^2)
//       Phi_v(W) = sigma_v^2 (L_v/pi) (1 + 3 (L_v W)^2) / (1 + (L_v W)^2)^2     (w: the same with L_w)
//     (W: spatial frequency [rad/m]; one-sided, the integral over W >= 0 is sigma^2), frozen and
//     carried past the vehicle at speed V, so the autocorrelations in time are
//       R_u(tau) = sigma_u^2 exp(-x/L_u),  R_v(tau) = sigma_v^2 (1 - x/(2 L_v)) exp(-x/L_v),  x = V |tau|.
//     Low altitude (h <= 1000 ft): L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2,
//     sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4  (h in ft).
//     The shaping filters are discretised EXACTLY at the sample period dt (DrydenFilter): the
//     samples are those of the continuous process at t = k dt, started in its stationary
//     distribution, driven by standard normal numbers the caller draws for sample k (the
//     application keys them by (seed, run, realisation, sample) with Philox, as the sensor noise).
//     The record (dryden_record) is computed once per run into a buffer the run owns, and
//     TurbulenceRecord reads it by linear interpolation: w(t) is a pure function of t, so the
//     right-hand side stays deterministic when the integrator evaluates it out of order.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "vtolkit/math/vec3.hpp"

namespace vtolkit {

/// One foot [m] (the military specification states its scale lengths in feet).
inline constexpr double kFootMetres = 0.3048;

enum class GustShape {
  ramp,   ///< builds up over T and holds Vm (MIL-F-8785C's discrete gust)
  pulse,  ///< builds up over T and falls back to zero over the next T (the full 1-cosine)
};

/// A discrete 1-cosine gust in time, in the inertial frame.
template <class S>
struct OneMinusCosineGust {
  S start{0};                                 ///< t0 [s]
  S rise_time{1};                             ///< T = dm/V [s], > 0
  Vec3<S> amplitude = Vec3<S>::Zero();        ///< Vm times its direction [m/s]
  GustShape shape = GustShape::ramp;

  bool active() const noexcept { return amplitude.x() != S(0) || amplitude.y() != S(0) || amplitude.z() != S(0); }

  /// The shape in [0, 1] at time t.
  S profile(const S& t) const noexcept {
    using std::cos;
    const S tau = (t - start) / rise_time;
    if (!(tau > S(0))) return S(0);
    const S end = shape == GustShape::ramp ? S(1) : S(2);
    if (tau >= end) return shape == GustShape::ramp ? S(1) : S(0);
    return (S(1) - cos(S(3.14159265358979323846) * tau)) / S(2);
  }
  Vec3<S> velocity(const S& t) const noexcept { return amplitude * profile(t); }
};

/// The Dryden intensities and scale lengths (SI: m/s, m).
template <class S>
struct DrydenParams {
  S sigma_u{0}, sigma_v{0}, sigma_w{0};
  S length_u{1}, length_v{1}, length_w{1};
};

/// MIL-F-8785C / MIL-HDBK-1797 low altitude (h <= 1000 ft) from the altitude h [m] and the wind
/// speed at 20 ft, w20 [m/s] (light 15 kt = 7.7 m/s, moderate 30 kt, severe 45 kt).
template <class S>
DrydenParams<S> dryden_low_altitude(const S& altitude, const S& w20) noexcept {
  using std::pow;
  const S h_ft = altitude / S(kFootMetres);
  const S base = S(0.177) + S(0.000823) * h_ft;
  DrydenParams<S> p;
  p.length_w = altitude;
  p.length_u = p.length_v = altitude / pow(base, S(1.2));
  p.sigma_w = S(0.1) * w20;
  p.sigma_u = p.sigma_v = p.sigma_w / pow(base, S(0.4));
  return p;
}

/// The Dryden shaping filters discretised exactly at period dt for speed V: sample k + 1 from
/// sample k and 5 standard normal numbers (u: 1, v: 2, w: 2).
///   u: u' = -(V/L_u) u + white: u_{k+1} = a u_k + sigma_u sqrt(1 - a^2) n,  a = exp(-V dt/L_u).
///   v, w: H(s) = (1 + sqrt(3) T s)/(1 + T s)^2 (T = L/V) in a state z with unit stationary
///     covariance: z_{k+1} = Phi z_k + chol(I - Phi Phi^T) n, Phi = exp(-q) [[1+q, q], [-q, 1-q]],
///     q = V dt / L, and the output sigma (z1 + sqrt(3) z2)/2 (variance sigma^2).
template <class S>
struct DrydenFilter {
  struct Second {   // one second-order channel (v or w)
    S sigma{0};
    S phi[2][2]{};  ///< the transition
    S l11{0}, l21{0}, l22{0};  ///< chol(I - Phi Phi^T)
  };
  struct State {
    S u{0};
    S v[2]{};
    S w[2]{};
  };
  S sigma_u{0}, a_u{0}, b_u{0};
  Second v{}, w{};

  static Second second(const S& sigma, const S& q) noexcept {
    using std::exp;
    using std::sqrt;
    Second c;
    c.sigma = sigma;
    const S e = exp(-q);
    c.phi[0][0] = e * (S(1) + q), c.phi[0][1] = e * q;
    c.phi[1][0] = -e * q, c.phi[1][1] = e * (S(1) - q);
    // I - Phi Phi^T; Q11 = 1 - exp(-x)(1 + x + x^2/2) with x = 2q, the tail of exp's series
    // summed directly for small x (the difference cancels to x^3/6 otherwise)
    const S x = S(2) * q, e2 = e * e;
    S q11;
    if (x < S(0.5)) {
      S term = x * x * x / S(6), sum{0};
      for (int n = 3; n < 40 && term > S(1e-300); ++n) {
        sum += term;
        term *= x / S(n + 1);
      }
      q11 = e2 * sum;
    } else {
      q11 = S(1) - e2 * (S(1) + x + x * x / S(2));
    }
    const S q12 = S(2) * q * q * e2;
    const S q22 = S(1) - e2 * (S(1) - x + x * x / S(2));
    c.l11 = sqrt(q11);
    c.l21 = c.l11 > S(0) ? q12 / c.l11 : S(0);
    const S r = q22 - c.l21 * c.l21;
    c.l22 = r > S(0) ? sqrt(r) : S(0);
    return c;
  }

  DrydenFilter() = default;
  DrydenFilter(const DrydenParams<S>& p, const S& speed, const S& dt) noexcept {
    using std::exp;
    using std::sqrt;
    sigma_u = p.sigma_u;
    const S qu = speed * dt / p.length_u;
    a_u = exp(-qu);
    b_u = sqrt(-std::expm1(S(-2) * qu));  // sqrt(1 - a^2)
    v = second(p.sigma_v, speed * dt / p.length_v);
    w = second(p.sigma_w, speed * dt / p.length_w);
  }

  /// A state drawn from the stationary distribution (n: 5 standard normals).
  State initial(const S* n) const noexcept { return {n[0], {n[1], n[2]}, {n[3], n[4]}}; }
  /// The next sample's state (n: 5 standard normals, independent of the state).
  State next(const State& s, const S* n) const noexcept {
    State r;
    r.u = a_u * s.u + b_u * n[0];
    step(v, s.v, n + 1, r.v);
    step(w, s.w, n + 3, r.w);
    return r;
  }
  /// (u, v, w) [m/s] of a state.
  void output(const State& s, S* out) const noexcept {
    const S half_root3 = S(0.86602540378443864676);
    out[0] = sigma_u * s.u;
    out[1] = v.sigma * (s.v[0] / S(2) + half_root3 * s.v[1]);
    out[2] = w.sigma * (s.w[0] / S(2) + half_root3 * s.w[1]);
  }

 private:
  static void step(const Second& c, const S* z, const S* n, S* out) noexcept {
    out[0] = c.phi[0][0] * z[0] + c.phi[0][1] * z[1] + c.l11 * n[0];
    out[1] = c.phi[1][0] * z[0] + c.phi[1][1] * z[1] + c.l21 * n[0] + c.l22 * n[1];
  }
};

/// Fill out[3 k .. 3 k + 2] = (u, v, w) of samples k = 0 .. count - 1. `normals(k, n)` writes the
/// 5 standard normal numbers of sample k (a function of k and the caller's key only).
template <class S, class Normals>
void dryden_record(const DrydenFilter<S>& f, Normals&& normals, S* out, std::size_t count) noexcept {
  if (count == 0) return;
  S n[5];
  normals(std::uint64_t(0), n);
  typename DrydenFilter<S>::State s = f.initial(n);
  f.output(s, out);
  for (std::size_t k = 1; k < count; ++k) {
    normals(std::uint64_t(k), n);
    s = f.next(s, n);
    f.output(s, out + 3 * k);
  }
}

/// A turbulence record read as a function of time: samples (u, v, w) at t = k period, linearly
/// interpolated between samples and held outside [0, (count - 1) period]; u along `along`, v along
/// `lateral`, w along `up` (inertial unit vectors). Not owning: the run owns the buffer.
template <class S>
struct TurbulenceRecord {
  const S* samples = nullptr;  ///< 3 count numbers
  std::size_t count = 0;
  S period = S(0.01);
  Vec3<S> along = unit_x<S>(), lateral = unit_y<S>(), up = unit_z<S>();

  bool active() const noexcept { return samples != nullptr && count > 0; }

  /// (u, v, w) at time t [m/s] (the record's axes).
  void components(const S& t, S* out) const noexcept {
    using std::floor;
    const S pos = t / period;
    if (!(pos > S(0))) {
      for (int i = 0; i < 3; ++i) out[i] = samples[i];
      return;
    }
    const S last = S(count - 1);
    if (!(pos < last)) {
      for (int i = 0; i < 3; ++i) out[i] = samples[3 * (count - 1) + std::size_t(i)];
      return;
    }
    const S base = floor(pos);
    const std::size_t k = std::size_t(base);
    const S f = pos - base;
    for (int i = 0; i < 3; ++i) {
      const S a = samples[3 * k + std::size_t(i)], b = samples[3 * (k + 1) + std::size_t(i)];
      out[i] = a + f * (b - a);
    }
  }
  Vec3<S> velocity(const S& t) const noexcept {
    S c[3];
    components(t, c);
    return Vec3<S>(along * c[0] + lateral * c[1] + up * c[2]);
  }
};

/// The time-varying part of the wind the plant feels: a gust and turbulence (either may be off);
/// the constant part is the plant's own `wind`.
template <class S>
struct WindField {
  OneMinusCosineGust<S> gust{};
  TurbulenceRecord<S> turbulence{};

  bool active() const noexcept { return gust.active() || turbulence.active(); }
  /// w(t) - the constant wind [m/s], inertial frame.
  Vec3<S> velocity(const S& t) const noexcept {
    Vec3<S> w = Vec3<S>::Zero();
    if (gust.active()) w += gust.velocity(t);
    if (turbulence.active()) w += turbulence.velocity(t);
    return w;
  }
};

}  // namespace vtolkit
