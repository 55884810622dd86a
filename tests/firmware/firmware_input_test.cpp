// The firmware API refuses bad measurements: SampledController::update (PVTOL) and
// SampledCascade6::update (6DOF) return non_finite_input for a NaN/inf component or dt,
// out_of_range_input beyond the measurement limit (or |q| far from 1, dt <= 0), and leave `out`,
// the memory and the clock untouched; a good measurement gives ok. The premise is checked too: the
// saturated virtual control's law, evaluated directly, does turn an infinite position into a
// finite command with `singular` false, which is why update() must look at the input first.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "../unit/cascade6_support.hpp"
#include "vtolkit/control/sampled_cascade6.hpp"
#include "vtolkit/control/sampled_controller.hpp"
#include "vtolkit/control/saturated_virtual_control.hpp"

namespace vtolkit {
namespace {

using namespace vtolkit::test;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

using SatPvtol = CascadeController<double, SaturatedVirtualControl<double>, AnyThrustLaw<double>>;

SatPvtol saturated_pvtol() {
  SatPvtol k;
  k.virtual_control.gains = {1.0, 2.0, 1.0, 2.0};
  k.virtual_control.b0 = 0.5;
  k.attitude.gains = {1.0, 2.0};
  k.thrust_law = make_law<double>({LawKind::nonneg_modified, 1});
  k.gravity = 1.0;
  k.epsilon = 0.0;
  return k;
}

double& component(PvtolState<double>& s, int i) {
  double* p[] = {&s.x, &s.vx, &s.y, &s.vy, &s.theta, &s.omega};
  return *p[i];
}

TEST(FirmwareInput, SaturatedLawMapsAnInfinitePositionToAFiniteUnflaggedCommand) {
  // the premise: evaluated directly, the law turns an infinite vertical position into a finite
  // command with `singular` false (b0 phi(.) bounds a_d_bar_y and phi' = 0 kills its
  // derivatives), so without the input check update() would have accepted it
  const SatPvtol k = saturated_pvtol();
  const auto memory = k.initial_memory(to_control_point(PvtolState<double>{}, 0.0));
  int finite_unflagged = 0;
  for (double y : {kInf, -kInf}) {
    const PvtolState<double> s{0.3, -0.2, y, 0.1, 0.2, 0.0};
    const auto out = k.compute(s, memory);
    finite_unflagged += !out.singular && std::isfinite(out.u1) && std::isfinite(out.u2);
    std::printf("[ measured ] y = %g: singular %d, u1 = %g, u2 = %g\n", y, int(out.singular), out.u1, out.u2);
  }
  EXPECT_GT(finite_unflagged, 0);
  SampledController<SatPvtol> fw(k);
  SatPvtol::Output out;
  EXPECT_EQ(fw.update(PvtolState<double>{0.3, -0.2, kInf, 0.1, 0.2, 0.0}, 0.01, out).status,
            UpdateStatus::non_finite_input);
}

TEST(FirmwareInput, PvtolRejectsEveryNonFiniteComponentBeforeComputing) {
  for (int i = 0; i < 6; ++i)
    for (double bad : {kNan, kInf, -kInf}) {
      SampledController<SatPvtol> fw(saturated_pvtol());
      const PvtolState<double> good{0.3, -0.2, 0.5, 0.1, 0.2, 0.0};
      SatPvtol::Output out;
      ASSERT_TRUE(fw.update(good, 0.01, out));
      const auto memory = fw.memory().k2_ref;
      PvtolState<double> s = good;
      component(s, i) = bad;
      out.u1 = 123.0;  // sentinel: update must not touch out
      const UpdateResult r = fw.update(s, 0.01, out);
      EXPECT_FALSE(r) << "component " << i << " = " << bad;
      EXPECT_EQ(r.status, UpdateStatus::non_finite_input) << i << " " << to_string(r.status);
      EXPECT_EQ(out.u1, 123.0);
      EXPECT_EQ(fw.memory().k2_ref, memory);
    }
}

TEST(FirmwareInput, PvtolRangeAndTimeStep) {
  SampledController<SatPvtol> fw(saturated_pvtol());
  SatPvtol::Output out;
  const PvtolState<double> far{2e6, 0, 0.5, 0, 0.1, 0};
  EXPECT_EQ(fw.update(far, 0.01, out).status, UpdateStatus::out_of_range_input);
  fw.set_measurement_limit(1e7);
  EXPECT_EQ(fw.update(far, 0.01, out).status, UpdateStatus::ok);
  const PvtolState<double> good{0.3, -0.2, 0.5, 0.1, 0.2, 0.0};
  EXPECT_EQ(fw.update(good, kNan, out).status, UpdateStatus::non_finite_input);
  EXPECT_EQ(fw.update(good, 0.0, out).status, UpdateStatus::out_of_range_input);
  EXPECT_EQ(fw.update(good, -0.01, out).status, UpdateStatus::out_of_range_input);
  const UpdateResult ok = fw.update(good, 0.01, out);
  EXPECT_TRUE(ok);
  EXPECT_TRUE(ok == UpdateStatus::ok);
  EXPECT_TRUE(std::isfinite(out.u1) && std::isfinite(out.u2));
}

using Sat6 = Controller6<SaturatedVirtualControl6<double>, SphereAttitudeBackstepping<double>>;

Sat6 saturated_cascade6() {
  Sat6 k;
  const Vehicle6 veh;
  k.vehicle = veh.params();
  k.thrust_law = make_law<double>({LawKind::nonneg_modified, 1});
  k.virtual_control = make_virtual6<SaturatedVirtualControl6<double>>(veh.gravity, 0.5 * veh.gravity);
  k.yaw_damping = 0.02;
  return k;
}

double& component(RigidBodyState<double>& s, int i) {
  if (i < 3) return s.position[i];
  if (i < 6) return s.velocity[i - 3];
  if (i == 6) return s.attitude.w;
  if (i == 7) return s.attitude.x;
  if (i == 8) return s.attitude.y;
  if (i == 9) return s.attitude.z;
  return s.body_rate[i - 10];
}

RigidBodyState<double> good6() {
  return state6(Vec3<double>(0.5, -0.3, 0.2), Vec3<double>(0.1, 0.0, -0.1), 0.2, -0.1, 0.3, Vec3<double>(0.05, 0, 0),
                Vehicle6{}.Ixx / (Vehicle6{}.mass * Vehicle6{}.l));
}

TEST(FirmwareInput, Cascade6RejectsEveryNonFiniteComponentBeforeComputing) {
  for (int i = 0; i < RigidBodyState<double>::size; ++i)
    for (double bad : {kNan, kInf, -kInf}) {
      SampledCascade6<Sat6> fw(saturated_cascade6());
      Sat6::Output out;
      ASSERT_TRUE(fw.update(good6(), 0.005, out));
      const double t = fw.time();
      RigidBodyState<double> s = good6();
      component(s, i) = bad;
      out.input.thrust = 123.0;
      const UpdateResult r = fw.update(s, 0.005, out);
      EXPECT_FALSE(r) << "component " << i << " = " << bad;
      EXPECT_EQ(r.status, UpdateStatus::non_finite_input) << i << " " << to_string(r.status);
      EXPECT_EQ(out.input.thrust, 123.0);
      EXPECT_EQ(fw.time(), t);
    }
}

TEST(FirmwareInput, Cascade6RangeQuaternionAndTimeStep) {
  SampledCascade6<Sat6> fw(saturated_cascade6());
  Sat6::Output out;
  RigidBodyState<double> s = good6();
  s.position[2] = -3e6;
  EXPECT_EQ(fw.update(s, 0.005, out).status, UpdateStatus::out_of_range_input);
  s = good6();
  s.attitude = Quaternion<double>{2 * s.attitude.w, 2 * s.attitude.x, 2 * s.attitude.y, 2 * s.attitude.z};
  EXPECT_EQ(fw.update(s, 0.005, out).status, UpdateStatus::out_of_range_input);
  EXPECT_EQ(fw.update(good6(), 0.0, out).status, UpdateStatus::out_of_range_input);
  EXPECT_EQ(fw.update(good6(), kInf, out).status, UpdateStatus::non_finite_input);
  EXPECT_EQ(fw.time(), 0.0);
  const UpdateResult ok = fw.update(good6(), 0.005, out);
  EXPECT_TRUE(ok) << to_string(ok.status);
  EXPECT_TRUE(out.finite());
  EXPECT_EQ(fw.time(), 0.005);
}

}  // namespace
}  // namespace vtolkit
