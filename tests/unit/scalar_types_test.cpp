// The header-only core is templated on the scalar: every model and controller configuration must
// instantiate and run with double, float and Eigen::AutoDiffScalar (flight computers use float;
// AD is how the other tests differentiate the controller). Checks:
//   * every part (model, control point, inversion, each concrete thrust law and AnyThrustLaw,
//     backstepping, cascade controller, sampled controller, memory I/O) runs with each type and
//     agrees with the double evaluation: AD values exactly, float to ~1e-4 relative;
//   * SampledController<float> at 100 Hz recovers the inverted start of Fig. 3.6 when driven by a
//     plain RK4 integration of the plant (done here), and stays close to the double controller;
//   * the same sampled-data loop in double reproduces simulate()'s sampled-data mode.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <tuple>
#include <utility>

#include "test_support.hpp"

namespace {
using namespace vtolkit;
using namespace vtolkit::test;

double to_d(double v) { return v; }
double to_d(float v) { return static_cast<double>(v); }
double to_d(const AD& v) { return v.value(); }

/// Relative tolerance of each scalar type against the double evaluation of the same code.
template <class S>
double type_tolerance() {
  if constexpr (std::is_same_v<S, float>) {
    return 1e-4;
  } else {
    return 1e-13;
  }
}

/// The concrete thrust-law types (not only the run-time AnyThrustLaw wrapper).
template <class S>
auto concrete_laws(double rho) {
  return std::make_tuple(ConventionalThrustLaw<S>{}, ModifiedThrustLaw<S>{},
                         NonNegativeThrustLaw<S, ModifiedThrustLaw<S>>{}, WeightedThrustLaw<S>{S(rho)},
                         NonNegativeThrustLaw<S, WeightedThrustLaw<S>>{WeightedThrustLaw<S>{S(rho)}},
                         make_law<S>({LawKind::nonneg_weighted, rho}));
}

template <class TupleA, class TupleB, class F, std::size_t... I>
void for_each_pair_impl(const TupleA& a, const TupleB& b, F&& f, std::index_sequence<I...>) {
  (f(std::get<I>(a), std::get<I>(b), I), ...);
}
template <class TupleA, class TupleB, class F>
void for_each_pair(const TupleA& a, const TupleB& b, F&& f) {
  for_each_pair_impl(a, b, f, std::make_index_sequence<std::tuple_size_v<TupleA>>{});
}

/// A controller of any scalar type with non-default gains and coupling.
template <class S, class Law>
CascadeController<S, PlainVirtualControl<S>, Law> configured(const Law& law) {
  CascadeController<S, PlainVirtualControl<S>, Law> c;
  c.virtual_control.gains = {S(1.5), S(2.5), S(0.8), S(1.8)};
  c.attitude.gains = {S(2), S(3)};
  c.thrust_law = law;
  c.gravity = S(1);
  c.epsilon = S(0.2);
  return c;
}

template <class S>
class ScalarTypes : public ::testing::Test {};
using Scalars = ::testing::Types<double, float, AD>;
TYPED_TEST_SUITE(ScalarTypes, Scalars);

// The model and the control point in S against double.
TYPED_TEST(ScalarTypes, ModelAndControlPointAgreeWithDouble) {
  using S = TypeParam;
  const double tol = type_tolerance<S>();
  std::mt19937 rng(1);
  Pvtol<S> plant;
  plant.params.epsilon = S(0.25);
  Pvtol<double> plant_d;
  plant_d.params.epsilon = 0.25;
  for (int i = 0; i < 200; ++i) {
    const PvtolState<double> s = random_state(rng);
    const PvtolState<S> sS = cast_state<S>(s);
    const PvtolInput<S> u{S(1.3), S(-0.7)};
    const PvtolState<S> d = plant.derivative(sS, u);
    const PvtolState<double> dd = plant_d.derivative(s, {1.3, -0.7});
    const ControlPointState<S> p = to_control_point(sS, S(0.25));
    const ControlPointState<double> pd = to_control_point(s, 0.25);
    const PvtolState<S> back = to_centre_of_gravity(p, S(0.25));
    const ControlPointState<S> dp = decoupled_derivative(p, control_point_thrust(S(1.3), p.omega, S(0.25)), S(-0.7), S(1));
    const ControlPointState<double> dpd = decoupled_derivative(pd, control_point_thrust(1.3, pd.omega, 0.25), -0.7, 1.0);
    const std::array<std::pair<double, double>, 19> pairs = {{
        {to_d(d.x), dd.x}, {to_d(d.vx), dd.vx}, {to_d(d.y), dd.y}, {to_d(d.vy), dd.vy},
        {to_d(d.theta), dd.theta}, {to_d(d.omega), dd.omega},
        {to_d(p.lambda_x), pd.lambda_x}, {to_d(p.sigma_x), pd.sigma_x},
        {to_d(p.lambda_y), pd.lambda_y}, {to_d(p.sigma_y), pd.sigma_y},
        {to_d(back.x), s.x}, {to_d(back.vx), s.vx}, {to_d(back.y), s.y}, {to_d(back.vy), s.vy},
        {to_d(dp.sigma_x), dpd.sigma_x}, {to_d(dp.sigma_y), dpd.sigma_y},
        {to_d(physical_thrust(S(0.5), S(2), S(0.25))), 1.5},
        {to_d(wrap_to_pi(S(7.0))), 7.0 - 2 * kPiD},
        {to_d(unwrap_near(S(3.0), S(-9.0))), 3.0 - 4 * kPiD}}};
    for (const auto& [got, want] : pairs) EXPECT_NEAR(got, want, tol * (1 + std::abs(want)));
  }
}

// Every concrete law, in a cascade controller and a sampled controller, in S against double.
TYPED_TEST(ScalarTypes, EveryControllerConfigurationAgreesWithDouble) {
  using S = TypeParam;
  const double tol = type_tolerance<S>();
  for (const double rho : {0.0, 0.5, 4.0}) {
    for_each_pair(concrete_laws<S>(rho), concrete_laws<double>(rho), [&](const auto& law_s,
                                                                       const auto& law_d,
                                                                       std::size_t index) {
      SCOPED_TRACE("law #" + std::to_string(index) + " rho=" + std::to_string(rho));
      const auto ctl = configured<S>(law_s);
      const auto ctl_d = configured<double>(law_d);
      using Ctl = std::decay_t<decltype(ctl)>;
      using CtlD = std::decay_t<decltype(ctl_d)>;
      SampledController<Ctl> sampled(ctl);
      SampledController<CtlD> sampled_d(ctl_d);
      std::mt19937 rng(77);
      int checked = 0;
      double worst = 0;
      for (int i = 0; i < 3000 && checked < 300; ++i) {
        const PvtolState<double> s = random_state(rng);
        const typename CtlD::Memory mem_d = ctl_d.initial_memory(to_control_point(s, 0.2));
        const typename CtlD::Output od = ctl_d.compute(s, mem_d);
        // float needs a well-conditioned state: k1 bounded away from 0 (the k2 derivatives scale
        // like 1/k1^2, 1/k1^4) and, for the vertical linearisation, theta away from +-pi/2
        if (od.diag.k1 < 0.3) continue;
        if (rho == 0.0 && std::abs(std::cos(s.theta)) < 0.3) continue;
        ++checked;
        const PvtolState<S> sS = cast_state<S>(s);
        const typename Ctl::Memory mem = ctl.initial_memory(to_control_point(sS, S(0.2)));
        const typename Ctl::Output o = ctl.compute(sS, mem);
        EXPECT_FALSE(o.singular);
        const CascadeDiagnostics<S>& e = o.diag;
        const CascadeDiagnostics<double>& d = od.diag;
        const std::array<std::pair<double, double>, 17> pairs = {{
            {to_d(o.u1), od.u1}, {to_d(o.u2), od.u2}, {to_d(mem.k2_ref), mem_d.k2_ref},
            {to_d(e.k1), d.k1}, {to_d(e.k1_dot), d.k1_dot}, {to_d(e.k2), d.k2},
            {to_d(e.k2_dot), d.k2_dot}, {to_d(e.k2_ddot), d.k2_ddot}, {to_d(e.zeta1), d.zeta1},
            {to_d(e.zeta2), d.zeta2}, {to_d(e.a_d.x()), d.a_d.x()}, {to_d(e.a_d_dot.y()), d.a_d_dot.y()},
            {to_d(e.psi.x()), d.psi.x()}, {to_d(e.psi_norm), d.psi_norm}, {to_d(e.u1_bar), d.u1_bar},
            {to_d(e.u1_bar_dot), d.u1_bar_dot}, {to_d(o.memory_rate.k2_ref), od.memory_rate.k2_ref}}};
        for (const auto& [got, want] : pairs) {
          EXPECT_NEAR(got, want, tol * (1 + std::abs(want)));
          worst = std::max(worst, std::abs(got - want) / (1 + std::abs(want)));
        }
        // the sampled controller from a fresh reset returns the same command and advances the
        // memory to the k2 just used
        typename Ctl::Output os;
        typename CtlD::Output osd;
        sampled.reset(sS);
        sampled_d.reset(s);
        ASSERT_TRUE(sampled.update(sS, S(0.01), os));
        ASSERT_TRUE(sampled_d.update(s, 0.01, osd));
        EXPECT_NEAR(to_d(os.u2), osd.u2, tol * (1 + std::abs(osd.u2)));
        EXPECT_NEAR(to_d(sampled.memory().k2_ref), osd.diag.k2, tol * (1 + std::abs(osd.diag.k2)));
        // memory serialisation round trip
        std::array<S, Ctl::Memory::size> buf{};
        sampled.memory().write(buf.begin());
        EXPECT_EQ(to_d(Ctl::Memory::read(buf.begin()).k2_ref), to_d(sampled.memory().k2_ref));
      }
      EXPECT_GE(checked, 250);
      ::testing::Test::RecordProperty("worst_rel_" + std::to_string(index) + "_" + std::to_string(rho),
                     std::to_string(worst));
    });
  }
}

// The Chapter 4 virtual controls (saturated, added dynamics; through AnyVirtualControl and as
// concrete types) in S against double, at states whose a_d_bar lies near the singular point
// g_vec, where the repulsive force of (4.23) acts.
TYPED_TEST(ScalarTypes, Chapter4VirtualControlsAgreeWithDouble) {
  using S = TypeParam;
  const double tol = type_tolerance<S>();
  for (int which = 0; which < kVirtualVariants; ++which) {
    SCOPED_TRACE(virtual_name(which));
    Controller4<S> c;
    c.virtual_control = make_virtual<S>(which);
    c.thrust_law = make_law<S>({LawKind::nonneg_modified, 1});
    Controller4<double> cd;
    cd.virtual_control = make_virtual<double>(which);
    cd.thrust_law = make_law<double>({LawKind::nonneg_modified, 1});
    SampledController<Controller4<S>> sampled(c);
    std::mt19937 rng(404);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    int checked = 0;
    for (int i = 0; i < 3000 && checked < 200; ++i) {
      const PvtolState<double> s = random_state(rng);
      Controller4<double>::Memory md = cd.initial_memory(to_control_point(s, 0.0));
      if (which >= 3) {
        const Vec2<double> a_d = cd.virtual_control.value(Vec2<double>(s.x, s.y),
                                                          Vec2<double>(s.vx, s.vy), {});
        md.virtual_control.delta = Vec2<double>(0.6 * unit(rng), -1.0 + 0.6 * unit(rng)) - a_d;
        md.virtual_control.delta_dot = Vec2<double>(unit(rng), unit(rng));
      }
      const Controller4<double>::Output od = cd.compute(s, md);
      if (od.diag.k1 < 0.3) continue;  // float: well-conditioned states only
      ++checked;
      typename Controller4<S>::Memory m;
      m.k2_ref = S(md.k2_ref);
      m.virtual_control.delta = Vec2<S>(S(md.virtual_control.delta.x()), S(md.virtual_control.delta.y()));
      m.virtual_control.delta_dot =
          Vec2<S>(S(md.virtual_control.delta_dot.x()), S(md.virtual_control.delta_dot.y()));
      const typename Controller4<S>::Output o = c.compute(cast_state<S>(s), m);
      EXPECT_NEAR(to_d(o.u1), od.u1, tol * (1 + std::abs(od.u1)));
      EXPECT_NEAR(to_d(o.u2), od.u2, tol * (1 + std::abs(od.u2)));
      EXPECT_NEAR(to_d(o.diag.k2_ddot), od.diag.k2_ddot, tol * (1 + std::abs(od.diag.k2_ddot)));
      EXPECT_NEAR(to_d(o.memory_rate.virtual_control.delta_dot.x()),
                  od.memory_rate.virtual_control.delta_dot.x(),
                  tol * (1 + std::abs(od.memory_rate.virtual_control.delta_dot.x())));
      typename Controller4<S>::Output os;
      sampled.reset(cast_state<S>(s));
      EXPECT_TRUE(sampled.update(cast_state<S>(s), S(0.01), os));
    }
    EXPECT_GE(checked, 150);
  }
  // the concrete part types instantiate as well
  ControlPointState<S> p;
  p.lambda_y = S(0.5);
  const CascadeController<S, SaturatedVirtualControl<S>, ModifiedThrustLaw<S>> sat{};
  const CascadeController<S, DynamicVirtualControl<S>, ConventionalThrustLaw<S>> dyn{};
  const auto o1 = sat.compute(p, sat.initial_memory(p));
  const auto o2 = dyn.compute(p, dyn.initial_memory(p));
  EXPECT_FALSE(o1.singular);
  EXPECT_FALSE(o2.singular);
  EXPECT_NEAR(to_d(o1.diag.k1), 1.0 - 0.5 * std::tanh(0.5), 1e-6);  // a_dy = b0 tanh(-0.5)
  EXPECT_NEAR(to_d(o2.diag.k1), 0.5, 1e-6);                          // a_dy = -0.5, delta = 0
}

// ------------------------------------------------------------------------------------------------
// Sampled-data flight: SampledController<S> at 100 Hz; between samples the plant (double, eq. 2.24)
// is integrated by classical RK4 with 10 sub-steps, the command held (zero-order hold).
template <class S>
struct SampledRun {
  bool ok = true;
  std::vector<PvtolState<double>> states;  ///< at every control sample
};

template <class S>
SampledRun<S> fly_sampled(const LawSpec& law, const PvtolState<double>& cg0, double duration,
                          double rate = 100.0) {
  using C = Controller<S>;
  SampledController<C> sc(make_controller<S>(law));
  Pvtol<double> plant;
  const double dt = 1.0 / rate;
  const int sub = 10;
  const double h = dt / sub;
  SampledRun<S> r;
  PvtolState<double> s = cg0;
  sc.reset(cast_state<S>(s));
  const int n = static_cast<int>(std::lround(duration * rate));
  for (int k = 0; k < n; ++k) {
    r.states.push_back(s);
    typename C::Output out;
    if (!sc.update(cast_state<S>(s), S(dt), out)) {
      r.ok = false;
      return r;
    }
    const PvtolInput<double> u{to_d(out.u1), to_d(out.u2)};
    auto f = [&](const PvtolState<double>& q) { return plant.derivative(q, u); };
    auto axpy = [](const PvtolState<double>& a, double c, const PvtolState<double>& b) {
      return PvtolState<double>{a.x + c * b.x,         a.vx + c * b.vx, a.y + c * b.y,
                                a.vy + c * b.vy,       a.theta + c * b.theta,
                                a.omega + c * b.omega};
    };
    for (int j = 0; j < sub; ++j) {
      const PvtolState<double> k1 = f(s), k2 = f(axpy(s, h / 2, k1)), k3 = f(axpy(s, h / 2, k2)),
                               k4 = f(axpy(s, h, k3));
      s = axpy(s, h / 6, k1);
      s = axpy(s, h / 3, k2);
      s = axpy(s, h / 3, k3);
      s = axpy(s, h / 6, k4);
    }
  }
  r.states.push_back(s);
  return r;
}

double mu_of(const PvtolState<double>& s) {
  return Loop::mu_norm(to_control_point(s, 0.0));
}

// Expected: |mu(20)| < 1e-4 (continuous-time runs reach ~1e-5; float and 100 Hz sampling cost
// little: observed <= 2.4e-5), theta(20) within 1e-3 of a multiple of 2 pi, and the float run within
// 1e-4 of the double run at every sample (observed <= 5e-6: the loop is exponentially stable, so
// float round-off does not accumulate).
TEST(SampledFloat, RecoversTheInvertedStartAt100Hz) {
  const PvtolState<double> cg0 = to_centre_of_gravity(fig36_state(), 0.0);
  for (const LawSpec& law : all_laws()) {
    if (law.vertical_linearisation()) continue;  // singular at theta = pi/2, which it must cross
    SCOPED_TRACE(law.name());
    const SampledRun<float> f = fly_sampled<float>(law, cg0, 20.0);
    const SampledRun<double> d = fly_sampled<double>(law, cg0, 20.0);
    ASSERT_TRUE(f.ok);
    ASSERT_TRUE(d.ok);
    const PvtolState<double>& end = f.states.back();
    EXPECT_LT(mu_of(end), 1e-4);
    const double turns = end.theta / (2 * kPiD);
    EXPECT_NEAR(end.theta, 2 * kPiD * std::round(turns), 1e-3);
    double worst = 0;
    for (std::size_t i = 0; i < f.states.size(); ++i) {
      const PvtolState<double>& a = f.states[i];
      const PvtolState<double>& b = d.states[i];
      worst = std::max({worst, std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.vx - b.vx),
                        std::abs(a.vy - b.vy), std::abs(a.theta - b.theta)});
    }
    EXPECT_LT(worst, 1e-4);
    char buf[64];
    std::snprintf(buf, sizeof buf, "mu_end=%.3g float_vs_double=%.3g", mu_of(end), worst);
    RecordProperty("sampled_float_" + law.name(), buf);
  }
}

// The hand-written sampled-data loop above (double) against simulate()'s sampled-data mode
// (control_rate = 100 Hz, dopri5 between samples at 1e-10): two independent integrations of the
// same zero-order-hold system must agree to integration accuracy.
TEST(SampledFloat, HandWrittenLoopMatchesSimulateSampledMode) {
  const PvtolState<double> cg0 = to_centre_of_gravity(fig36_state(), 0.0);
  for (const LawSpec& law : {LawSpec{LawKind::conventional, 1}, LawSpec{LawKind::nonneg_modified, 1},
                             LawSpec{LawKind::weighted, 4}}) {
    SCOPED_TRACE(law.name());
    const SampledRun<double> d = fly_sampled<double>(law, cg0, 10.0);
    ASSERT_TRUE(d.ok);
    SimulationOptions o = tight_options(10.0, 0.01);
    o.control_rate = 100.0;
    const Trajectory tr = run(make_loop(law), cg0, o);
    ASSERT_EQ(tr.report.status, RunStatus::ok);
    ASSERT_EQ(tr.samples.size(), d.states.size());
    for (std::size_t i = 0; i < d.states.size(); ++i) {
      const PvtolState<double> s = Loop::plant_state(tr.samples[i].x);
      EXPECT_NEAR(s.x, d.states[i].x, 1e-7) << "t=" << tr.samples[i].t;
      EXPECT_NEAR(s.y, d.states[i].y, 1e-7) << "t=" << tr.samples[i].t;
      EXPECT_NEAR(s.theta, d.states[i].theta, 1e-7) << "t=" << tr.samples[i].t;
    }
  }
}

}  // namespace
