// The outer-loop inversion of Chapter 6 with the normal aerodynamic drag (docs/chapter6.md): the
// thrust T >= 0 and unit thrust axis r3 with
//   T r3 + A(v, r3) = m F,   F = a_d + g Ez,                                  docs/chapter6.md (6.1)
// v the air-relative velocity the caller supplies (docs/chapter6.md section 2 says which), A the
// smoothed normal drag of normal_drag.hpp (2.49)-(2.57), and the rates r3', r3'', T', T'' the attitude
// stage feeds forward. Everything is per unit mass here: k = T/m, F in m/s^2.
//
// Structure (docs/chapter6.md section 3): A = -c(v, r3) w with w = v - (v.r3) r3 and c >= 0 the
// drag gain (drag_gain below), so A is normal to r3 and lies in span(v, r3). Hence
//   k = F.r3   and   r3 || F + (c/m) v,                                       (6.2), (6.3)
// r3 lies in the plane of F and v, and one angle beta (from F/|F| towards the normal part of v)
// remains:  g(beta) = (F - A/m) . t(beta) = 0,  t = dr3/dbeta.                (6.4)
//
//   (a) approximate_aero_inversion: k fixed-point passes of (6.3) from r3 = F/|F|; each pass is the
//       closed-form inverse of the drag model linear in the normal velocity, A = -c w with c frozen
//       (6.5). Rates from the same frozen-c model (6.6). Error bound (proven for the first-order
//       model with Re from the speed): first_order_pass_bound, (6.7)-(6.9).
//   (b) solve_aero_thrust_axis: safeguarded Newton on g(beta) inside a sign-change bracket,
//       warm-started, with an iteration cap and a status (6.10)-(6.12); never NaN.
//   (c) aero_inversion_rates: k', r3', k'', r3'' by the implicit function theorem from the analytic
//       Jacobian and Hessian of normal_drag_jet (6.13)-(6.15).
// With the model disabled every entry point returns invert_thrust_direction's result bit for bit.
// Header-only, templated on the scalar (double, float), no heap, no exceptions.
#pragma once

#include <cmath>
#include <limits>

#include "vtolkit/aero/normal_drag.hpp"
#include "vtolkit/control/thrust_direction_inversion.hpp"
#include "vtolkit/math/vec3.hpp"

namespace vtolkit {

/// The controller's copy of the drag model: the fields of aero::AeroVtol6 the inversion needs.
template <class S, class Coefficient>
struct AeroInversionModel {
  bool enabled = false;                ///< false: the drag-free inversion, exactly
  S mass{1};                           ///< m [kg]
  aero::NormalDragParams<S> drag{};    ///< air, geometry, smoothing (normal_drag.hpp)
  Coefficient coefficient{};           ///< CN(Re, sin alpha) with normal<T>() and normal_jet()
};

/// The drag gain c(v, r3) >= 0 [kg/s] with A = -c w, w = v - (v.r3) r3: the same operations, in the
/// same order, as aero::normal_drag, so normal_drag(p, m, v, r3) == -drag_gain(...) * w bit for bit.
/// docs/chapter6.md (6.2).
template <class S, class Model, class T>
T drag_gain(const aero::NormalDragParams<S>& p, const Model& model, const Vec3<T>& v, const Vec3<T>& r3) noexcept {
  using std::sqrt;
  const T eps2 = T(p.smoothing_speed * p.smoothing_speed);
  const T speed2 = v.dot(v) + eps2;
  const T speed = sqrt(speed2);
  const T axial = v.dot(r3);
  const T s = axial / speed;                                   // (2.56)
  const Vec3<T> w = v - axial * r3;
  const T n = sqrt(w.dot(w) + eps2);
  const T re = T(p.reynolds_per_speed()) * (p.reynolds == aero::ReynoldsVelocity::speed ? speed : n);  // (2.57)
  const T cn = model.normal(re, s);
  const T pd = T(p.pressure_factor()) * speed2;                // (2.52)
  return cn * pd / n;                                          // |A| / n (2.49)-(2.51)
}

enum class AeroInversionStatus {
  converged,      ///< |g| <= residual tolerance (or the drag-free / exact-symmetry case)
  iteration_cap,  ///< the cap was reached first: the fallback (one pass of (a)) is returned
  no_bracket,     ///< no sign change of g on the search interval (no root with T > 0 is known):
                  ///< drag beyond the thrust against the air; fallback returned
  singular,       ///< |F| below the tolerance (the drag-free singularity) or a non-finite input
};

inline const char* to_string(AeroInversionStatus s) noexcept {
  switch (s) {
    case AeroInversionStatus::converged: return "converged";
    case AeroInversionStatus::iteration_cap: return "iteration_cap";
    case AeroInversionStatus::no_bracket: return "no_bracket";
    case AeroInversionStatus::singular: return "singular";
  }
  return "?";
}

/// The result of an aero-aware inversion. direction.k1 = T/m [m/s^2] (not |F| as drag-free with
/// aero on), direction.k1_dot = T'/m; r3d, r3d', r3d'' as the attitude stage wants them.
template <class S>
struct AeroThrustInversion {
  DesiredThrustDirection<S> direction{};
  S k1_ddot{0};        ///< T''/m (numerical inverse with rates only)
  S angle{0};          ///< beta: angle of r3d from F/|F| towards the normal part of v [rad]
  S residual{0};       ///< |k r3 + A(v, r3)/m - F| [m/s^2] at the returned r3d, k (the full model)
  int iterations{0};   ///< Newton iterations (numerical) or fixed-point passes (approximate)
  int drag_evaluations{0};  ///< calls of the drag model (value or jet)
  AeroInversionStatus status{AeroInversionStatus::converged};
  bool rates_singular{false};  ///< the implicit-function Jacobian (6.13) was singular
  bool ok() const noexcept { return status == AeroInversionStatus::converged; }
};

/// The time derivatives the rates need: F', F'' (from the virtual control) and v', v'' of the
/// air-relative velocity the model is evaluated at (docs/chapter6.md section 2).
template <class S>
struct AeroInversionRatesInput {
  Vec3<S> F_dot = Vec3<S>::Zero(), F_ddot = Vec3<S>::Zero();
  Vec3<S> v_dot = Vec3<S>::Zero(), v_ddot = Vec3<S>::Zero();
};

namespace detail {

template <class S>
S inversion_tolerance_abs(S gravity) noexcept {
  return gravity * default_inversion_tolerance<S>();
}

/// |k r3 + A(v, r3)/m - F| with A from aero::normal_drag (the plant's formula).
template <class S, class C>
S full_model_residual(const AeroInversionModel<S, C>& m, const Vec3<S>& F, const Vec3<S>& v, const Vec3<S>& r3,
                      S k) noexcept {
  using std::sqrt;
  const Vec3<S> A = m.enabled ? aero::normal_drag(m.drag, m.coefficient, v, r3) : Vec3<S>::Zero();
  const Vec3<S> res = r3 * k + A / m.mass - F;
  return sqrt(res.squaredNorm());
}

template <class S>
bool finite3(const Vec3<S>& a) noexcept {
  using std::isfinite;
  return isfinite(a.x()) && isfinite(a.y()) && isfinite(a.z());
}

/// An orthonormal pair (t, b) normal to the unit vector r.
template <class S>
void tangent_basis(const Vec3<S>& r, Vec3<S>& t, Vec3<S>& b) noexcept {
  using std::abs;
  using std::sqrt;
  // the inertial axis least aligned with r
  Vec3<S> e = Vec3<S>::UnitX();
  if (abs(r.y()) < abs(r.x()) && abs(r.y()) <= abs(r.z())) e = Vec3<S>::UnitY();
  else if (abs(r.z()) < abs(r.x()) && abs(r.z()) < abs(r.y())) e = Vec3<S>::UnitZ();
  t = e - r * r.dot(e);
  t /= sqrt(t.squaredNorm());
  b = cross(r, t);
}

}  // namespace detail

/// (a) The approximate inverse: `passes` >= 1 fixed-point passes of (6.3),
///   r_0 = F/|F|,   c_j = drag_gain(v, r_{j-1}),   r_j = (F + (c_j/m) v) / |F + (c_j/m) v|,
/// each the closed-form inverse of the drag linear in the normal velocity with c frozen (6.5).
/// k = F.r3d (the thrust per unit mass that minimises the residual for this r3d, (6.2)). The rates are
/// those of the frozen-c model (6.6): r3d', r3d'' = invert_thrust_direction(G, G', G'') with
/// G = F + (c_k/m) v, G' = F' + (c_k/m) v', G'' = F'' + (c_k/m) v''; k' = F'.r3d + F.r3d'.
/// Error bound against the full model: first_order_pass_bound (6.7)-(6.9). docs/chapter6.md section 4.
template <class S, class C>
AeroThrustInversion<S> approximate_aero_inversion(const AeroInversionModel<S, C>& model, const Vec3<S>& F,
                                                  const Vec3<S>& v, const AeroInversionRatesInput<S>& d,
                                                  int passes = 2, S gravity = S(9.81)) noexcept {
  using std::atan2;
  using std::sqrt;
  AeroThrustInversion<S> out;
  const S tol = detail::inversion_tolerance_abs(gravity);
  if (!model.enabled) {
    out.direction = invert_thrust_direction(F, d.F_dot, d.F_ddot, tol);
    out.status = out.direction.singular ? AeroInversionStatus::singular : AeroInversionStatus::converged;
    out.residual = out.direction.singular ? S(0) : detail::full_model_residual(model, F, v, out.direction.r3d, out.direction.k1);
    return out;
  }
  const S nF = sqrt(F.squaredNorm());
  if (!(nF > tol) || !detail::finite3(v)) {
    out.status = AeroInversionStatus::singular;
    out.direction.singular = true;
    return out;
  }
  Vec3<S> r = F / nF;  // r_0 (6.5)
  S c{0};
  Vec3<S> G = F;
  if (passes < 1) passes = 1;
  for (int j = 0; j < passes; ++j) {
    c = drag_gain(model.drag, model.coefficient, v, r) / model.mass;  // per unit mass
    G = F + c * v;                                                    // (6.5)
    const S nG = sqrt(G.squaredNorm());
    if (!(nG > tol)) {
      out.status = AeroInversionStatus::singular;
      out.direction.singular = true;
      out.drag_evaluations = j + 1;
      return out;
    }
    r = G / nG;
  }
  out.iterations = passes;
  out.drag_evaluations = passes;
  const Vec3<S> G_dot = d.F_dot + c * d.v_dot, G_ddot = d.F_ddot + c * d.v_ddot;  // (6.6)
  out.direction = invert_thrust_direction(G, G_dot, G_ddot, tol);
  out.direction.k1 = F.dot(out.direction.r3d);                                      // (6.2)
  out.direction.k1_dot = d.F_dot.dot(out.direction.r3d) + F.dot(out.direction.r3d_dot);
  const Vec3<S> f = F / nF;
  out.angle = atan2(sqrt(cross(f, out.direction.r3d).squaredNorm()), f.dot(out.direction.r3d));
  out.residual = detail::full_model_residual(model, F, v, out.direction.r3d, out.direction.k1);
  out.status = AeroInversionStatus::converged;
  return out;
}

/// The a-priori angle bound of (6.7)-(6.9) for the first-order model CN = CN0(Re)(1 - s^2) with Re
/// from the speed (its drag gain is c = q CN0(Re(V)) n, n the smoothed normal airspeed):
///   delta = q CN0(Re(V)) V^2 / (m |F|),   V^2 = |v|^2 + eps^2,
///   L = delta if v.F >= 0, else delta / (1 - delta)^2 (needs delta < 1),
///   |angle(r_j, r3*)| <= L^(j-1) * L * |beta_1| / (1 - L)   for L < 1, beta_1 the angle after pass 1.
/// Returns the bound on the angle error after `passes` passes, or a negative value when L >= 1
/// (no bound: the contraction argument does not apply) or the model is not of that kind.
template <class S>
S first_order_pass_bound(const AeroInversionModel<S, aero::FirstOrderAeroModel<S>>& model, const Vec3<S>& F,
                         const Vec3<S>& v, S beta_1, int passes) noexcept {
  using std::abs;
  using std::pow;
  using std::sqrt;
  if (!model.enabled) return S(0);
  if (model.drag.reynolds != aero::ReynoldsVelocity::speed) return S(-1);
  const S eps = model.drag.smoothing_speed;
  const S V2 = v.squaredNorm() + eps * eps;
  const S re = model.drag.reynolds_per_speed() * sqrt(V2);
  const S K = model.coefficient.cross_flow(re);
  const S delta = model.drag.pressure_factor() * K * V2 / (model.mass * sqrt(F.squaredNorm()));  // (6.7)
  S L = delta;
  if (v.dot(F) < S(0)) {
    if (!(delta < S(1))) return S(-1);
    L = delta / ((S(1) - delta) * (S(1) - delta));  // (6.8)
  }
  if (!(L < S(1))) return S(-1);
  return pow(L, S(passes)) * abs(beta_1) / (S(1) - L);  // (6.9)
}

/// Settings of the numerical inverse (b).
template <class S>
struct AeroNewtonSettings {
  int max_iterations = 30;
  /// |g| [m/s^2] at which the root is accepted, relative to max(|F|, 1): 64 unit roundoffs.
  S residual_tolerance = S(64) * std::numeric_limits<S>::epsilon();
  S gravity = S(9.81);  ///< for the |F| singularity tolerance (as the drag-free inversion)
};

/// (b) The numerical inverse without rates: the root of g(beta) (6.4) by Newton's method, g' (6.11),
/// safeguarded by bisection inside a sign-change bracket (6.10), warm-started from `warm` (projected
/// onto the plane of F and v; pass F/|F| or the current thrust axis when there is no previous
/// solution). On failure (status != converged) the fallback is one pass of (a), finite.
/// docs/chapter6.md section 5.
template <class S, class C>
AeroThrustInversion<S> solve_aero_thrust_axis(const AeroInversionModel<S, C>& model, const Vec3<S>& F,
                                              const Vec3<S>& v, const Vec3<S>& warm,
                                              const AeroNewtonSettings<S>& settings = {}) noexcept {
  using std::abs;
  using std::atan2;
  using std::cos;
  using std::isfinite;
  using std::min;
  using std::sin;
  using std::sqrt;
  AeroThrustInversion<S> out;
  const S tol = detail::inversion_tolerance_abs(settings.gravity);
  const AeroInversionRatesInput<S> no_rates{};
  if (!model.enabled) return approximate_aero_inversion(model, F, v, no_rates, 1, settings.gravity);
  const S nF = sqrt(F.squaredNorm());
  if (!(nF > tol) || !detail::finite3(v)) {
    out.status = AeroInversionStatus::singular;
    out.direction.singular = true;
    return out;
  }
  const S m = model.mass;
  const Vec3<S> f = F / nF;
  const S vf = v.dot(f);
  const Vec3<S> vp = v - f * vf;
  const S vn = sqrt(vp.squaredNorm());
  const S g_tol = settings.residual_tolerance * (nF > S(1) ? nF : S(1));
  auto fallback = [&](AeroInversionStatus status, int iterations, int evaluations) {
    AeroThrustInversion<S> a = approximate_aero_inversion(model, F, v, no_rates, 1, settings.gravity);
    if (a.status == AeroInversionStatus::converged) a.status = status;
    a.iterations = iterations;
    a.drag_evaluations = evaluations + a.drag_evaluations;
    return a;
  };
  // v parallel to F (to rounding): by symmetry beta = 0 is the root (w = 0 there, A = 0)  (6.4)
  const S v_scale = sqrt(v.squaredNorm()) + model.drag.smoothing_speed;
  if (!(vn > S(16) * std::numeric_limits<S>::epsilon() * v_scale)) {
    out.direction.r3d = f;
    out.direction.k1 = nF;
    out.angle = S(0);
    out.residual = detail::full_model_residual(model, F, v, f, nF);
    out.status = AeroInversionStatus::converged;
    out.drag_evaluations = 1;
    return out;
  }
  const Vec3<S> nh = vp / vn;
  const S beta_v = atan2(vn, vf);  // angle of v in the plane, (0, pi)
  const S half_pi = S(1.5707963267948966);
  int evaluations = 0;
  S A_t = 0;  // the last A.t / m, for the thrust
  auto eval = [&](S beta, S& g, S& dg) {
    const S cb = cos(beta), sb = sin(beta);
    const Vec3<S> r3 = f * cb + nh * sb;
    const Vec3<S> t = nh * cb - f * sb;
    const aero::NormalDragJet<S> j = aero::normal_drag_jet(model.drag, model.coefficient, v, r3, aero::JetOrder::first);
    ++evaluations;
    A_t = j.force.dot(t) / m;
    g = F.dot(t) - A_t;                                  // (6.4)
    dg = -(F.dot(r3) + t.dot(j.d_r3 * t) / m);           // (6.11)
  };
  // (6.10) the bracket [lo, hi] with g(lo) > 0 > g(hi)
  constexpr int kScan = 64;
  S lo = S(0), hi = S(0), glo, ghi, d_unused;
  {  // g(0) from the drag gain alone (no Jacobian): A(v, f) = -c (v - (v.f) f) = -c vn nh   (6.10)
    const S c0 = drag_gain(model.drag, model.coefficient, v, f);
    ++evaluations;
    glo = F.dot(nh) + c0 * vn / m;
  }
  if (!isfinite(glo)) return fallback(AeroInversionStatus::no_bracket, 0, evaluations);
  if (abs(glo) <= g_tol) {
    hi = lo;
    ghi = glo;
  } else if (glo > S(0)) {
    hi = min(beta_v, half_pi);
    if (beta_v <= half_pi) ghi = -nF * sin(beta_v);  // r3 = v/|v|: w = 0, so A = 0 exactly  (6.10)
    else eval(hi, ghi, d_unused);
    if (!(ghi < S(0)) && abs(ghi) <= g_tol) {
      lo = hi;
      glo = ghi;
    } else if (!(ghi < S(0))) {
      // only against the air (beta_v > pi/2): g may return to positive after a pair of roots.
      // Scan for the first sign change (the root of smallest tilt) on kScan points.
      bool found = false;
      for (int i = 1; i < kScan && !found; ++i) {
        const S b = half_pi * S(i) / S(kScan);
        S gb;
        eval(b, gb, d_unused);
        if (gb < S(0)) {
          hi = b;
          ghi = gb;
          found = true;
        } else {
          lo = b;
          glo = gb;
        }
      }
      if (!found) return fallback(AeroInversionStatus::no_bracket, 0, evaluations);
    }
  } else {  // g(0) < 0: only if CN < 0 somewhere (a fitted network); search beta < 0
    hi = S(0);
    ghi = glo;
    lo = -half_pi;
    eval(lo, glo, d_unused);
    if (!(glo > S(0))) {
      if (abs(glo) > g_tol) return fallback(AeroInversionStatus::no_bracket, 0, evaluations);
      hi = lo;
      ghi = glo;
    }
  }
  // start: the warm start projected onto the plane, else the secant of the bracket
  S beta;
  if (lo == hi) {
    beta = lo;
  } else {
    const S wf = warm.dot(f), wn = warm.dot(nh);
    beta = (wf * wf + wn * wn > S(0)) ? atan2(wn, wf) : S(0);
    if (!(beta > lo && beta < hi)) beta = lo - glo * (hi - lo) / (ghi - glo);
    if (!(beta > lo && beta < hi)) beta = S(0.5) * (lo + hi);
  }
  S g = S(0), dg = S(0);
  int it = 0;
  bool converged = false;
  if (lo == hi) {
    eval(beta, g, dg);
    converged = true;
  }
  while (!converged && it < settings.max_iterations) {
    ++it;
    eval(beta, g, dg);
    if (!isfinite(g)) break;
    if (abs(g) <= g_tol) {
      converged = true;
      break;
    }
    if (g > S(0)) lo = beta;
    else hi = beta;
    S next = (dg != S(0) && isfinite(dg)) ? beta - g / dg : lo - S(1);  // (6.12) Newton
    if (!(next > lo && next < hi)) next = S(0.5) * (lo + hi);           // bisection
    if (next == beta) {  // no representable progress: accept if the bracket has collapsed
      converged = abs(g) <= S(16) * g_tol;
      break;
    }
    beta = next;
  }
  if (!converged) return fallback(AeroInversionStatus::iteration_cap, it, evaluations);
  const S cb = cos(beta), sb = sin(beta);
  out.direction.r3d = f * cb + nh * sb;
  out.direction.k1 = F.dot(out.direction.r3d);  // (6.2)
  out.angle = beta;
  out.iterations = it;
  out.drag_evaluations = evaluations;
  out.residual = abs(g);  // F and A lie in the plane: |g| is the whole residual |k r3 + A/m - F| (6.4)
  out.status = AeroInversionStatus::converged;
  return out;
}

/// (c) The rates of the exact inverse by the implicit function theorem (6.13)-(6.15): at a solution
/// (k, r3) of k r3 + A(v, r3)/m = F, |r3| = 1, with B = k I + dA/dr3 / m and a tangent basis (t, b),
///   first order:  k' r3 + B r3' = F' - (dA/dv) v'/m,                         r3 . r3' = 0
///   second order: k'' r3 + B r3'' = F'' - [(dA/dv) v'' + D2A[z', z'] + 2 m k' r3'] / m,
///                 r3 . r3'' = -|r3'|^2,   z' = (v', r3')
/// solved through the 2x2 tangential block K = [t b]^T B [t b]. Writes r3d', r3d'', k', k'' into
/// `out` and sets rates_singular when |det K| is below a tolerance relative to k^2.
template <class S, class C>
void aero_inversion_rates(const AeroInversionModel<S, C>& model, const Vec3<S>& v, const AeroInversionRatesInput<S>& d,
                          AeroThrustInversion<S>& out) noexcept {
  using std::abs;
  using M2 = Eigen::Matrix<S, 2, 2>;
  using V2 = Eigen::Matrix<S, 2, 1>;
  using V6 = Eigen::Matrix<S, 6, 1>;
  const S m = model.mass;
  const Vec3<S> r3 = out.direction.r3d;
  const S k = out.direction.k1;
  const aero::NormalDragJet<S> j = aero::normal_drag_jet(model.drag, model.coefficient, v, r3, aero::JetOrder::second);
  ++out.drag_evaluations;
  const Mat3<S> B = Mat3<S>::Identity() * k + j.d_r3 / m;
  Vec3<S> t, b;
  detail::tangent_basis(r3, t, b);
  const Vec3<S> Bt = B * t, Bb = B * b;
  M2 K;
  K << t.dot(Bt), t.dot(Bb), b.dot(Bt), b.dot(Bb);
  const S det = K(0, 0) * K(1, 1) - K(0, 1) * K(1, 0);
  const S scale = (k * k > S(1) ? k * k : S(1));
  if (!(abs(det) > S(64) * std::numeric_limits<S>::epsilon() * scale)) {
    out.rates_singular = true;
    out.direction.r3d_dot = Vec3<S>::Zero();
    out.direction.r3d_ddot = Vec3<S>::Zero();
    out.direction.k1_dot = S(0);
    out.k1_ddot = S(0);
    return;
  }
  M2 Kinv;
  Kinv << K(1, 1), -K(0, 1), -K(1, 0), K(0, 0);
  Kinv /= det;
  auto solve = [&](const Vec3<S>& rhs, const Vec3<S>& normal_part, S& kdot, Vec3<S>& rdot) {
    // unknown rdot = normal_part + x1 t + x2 b (normal_part along r3 fixed by the constraint)
    const Vec3<S> r = rhs - B * normal_part;
    const V2 x = Kinv * V2(t.dot(r), b.dot(r));
    const Vec3<S> tang = t * x[0] + b * x[1];
    rdot = normal_part + tang;
    kdot = r3.dot(r - B * tang);
  };
  // (6.13) first order
  const Vec3<S> rhs1 = d.F_dot - j.d_v * d.v_dot / m;
  S kd;
  Vec3<S> rd;
  solve(rhs1, Vec3<S>::Zero(), kd, rd);
  // (6.14) second order
  V6 z;
  z << d.v_dot, rd;
  Vec3<S> H;
  for (int i = 0; i < 3; ++i) H[i] = z.dot(j.hessian[i] * z);
  const Vec3<S> rhs2 = d.F_ddot - (j.d_v * d.v_ddot + H) / m - rd * (S(2) * kd);
  S kdd;
  Vec3<S> rdd;
  solve(rhs2, r3 * (-rd.squaredNorm()), kdd, rdd);
  out.direction.r3d_dot = rd;
  out.direction.r3d_ddot = rdd;
  out.direction.k1_dot = kd;
  out.k1_ddot = kdd;
}

/// (b) + (c): the numerical inverse and its implicit-function rates (6.10)-(6.15). On a failed root
/// find the fallback of solve_aero_thrust_axis is returned with the frozen-c rates of (a) and the
/// failure status. With the model disabled: invert_thrust_direction exactly.
template <class S, class C>
AeroThrustInversion<S> numerical_aero_inversion(const AeroInversionModel<S, C>& model, const Vec3<S>& F,
                                                const Vec3<S>& v, const AeroInversionRatesInput<S>& d,
                                                const Vec3<S>& warm, const AeroNewtonSettings<S>& settings = {}) noexcept {
  if (!model.enabled) return approximate_aero_inversion(model, F, v, d, 1, settings.gravity);
  AeroThrustInversion<S> out = solve_aero_thrust_axis(model, F, v, warm, settings);
  if (out.status == AeroInversionStatus::singular) return out;
  if (out.status != AeroInversionStatus::converged) {
    AeroThrustInversion<S> a = approximate_aero_inversion(model, F, v, d, 1, settings.gravity);
    a.status = out.status;
    a.iterations = out.iterations;
    a.drag_evaluations += out.drag_evaluations;
    return a;
  }
  aero_inversion_rates(model, v, d, out);
  return out;
}

}  // namespace vtolkit
