#include <gtest/gtest.h>

#include "vtolkit/control/any_thrust_law.hpp"
#include "vtolkit/control/cascade_controller.hpp"
#include "vtolkit/control/plain_virtual_control.hpp"
#include "vtolkit/sim/closed_loop.hpp"
#include "vtolkit/sim/simulate.hpp"

namespace {
using namespace vtolkit;
TEST(Smoke, InvertedRecoveryConverges) {
  using C = CascadeController<double, PlainVirtualControl<double>, AnyThrustLaw<double>>;
  PvtolClosedLoop<C> loop;
  loop.controller.thrust_law.law = NonNegativeThrustLaw<double, ModifiedThrustLaw<double>>{};
  PvtolState<double> s0;
  s0.y = -1;
  s0.theta = 3.141592653589793;
  auto x = loop.initial_state(s0);
  SimulationOptions o;
  o.duration = 20;
  double last_mu = 1e9;
  auto rep = simulate(loop, x, o, [&](double, const auto& xs, const auto&) {
    last_mu = PvtolClosedLoop<C>::mu_norm(loop.control_point(xs));
  }, [](double, const auto&, const auto&) {});
  EXPECT_EQ(rep.status, RunStatus::ok);
  EXPECT_LT(last_mu, 1e-4);
}
}  // namespace
