// Regression test on thesis Fig. 2.7 (section 2.4.3.2): the symmetric VTOL vehicle under feedback
// linearisation of its CG, through the CLI's path: scenarios/thesis/fig2_7.yaml ->
// load_scenario_file -> run_scenario. The thesis gives no numbers for this figure (its vehicle
// data are not stated; the scenario documents the ones used), so the checks are its prose made
// quantitative [text] and consequences of the equations worked out by hand [hand]:
//   * [text] "the CG of the vehicle is exactly stabilised": [hand] with kp = 1, kd = 2 every CG
//     coordinate is x(t) = (x0 + (v0 + x0) t) e^-t;
//   * [text] "the system response is clearly impractical ... undesirable rotational behaviour":
//     the body tumbles (its thrust axis passes beyond horizontal, through inverted);
//   * [text] "requires negative values of primary thrust Tz": min Tz < 0; [hand] by (2.33)
//     Tz = m r3 . (x'' + g Ez) and (Tx, Ty) = m (r1, r2) . (x'' + g Ez) with x'' the linear response;
//   * [text] "large values of orientation control thrusts Tx and Ty": beyond half the weight;
//   * [hand] tau_z = 0 and Ixx = Iyy keep wz = 0 (2.45);
//   * [hand] the fall starts as the saddle of (2.42): the tilt grows like cosh(sqrt(l m g / Ixx) t).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "registry/registry.hpp"
#include "scenario/scenario.hpp"

namespace {

using namespace vtolkit;
using namespace vtolkit::app;

constexpr double kPi = 3.14159265358979323846;

struct Fig27 {
  Scenario scenario;
  RunResult result;
  double at(std::size_t row, const std::string& name) const {
    return result.series.at(row, result.series.column(name));
  }
  std::size_t rows() const { return result.series.rows(); }
};

const Fig27& fig27() {
  static const Fig27 f = [] {
    Fig27 r;
    r.scenario = load_scenario_file(std::string(VTOLKIT_SOURCE_DIR) + "/scenarios/thesis/fig2_7.yaml");
    r.result = run_scenario(r.scenario);
    return r;
  }();
  return f;
}

/// [hand] x(t) = (x0 + (v0 + x0) t) e^-t and its derivatives (double pole at -1).
struct Response {
  double x, v, a;
};
Response response(double x0, double v0, double t) {
  const double e = std::exp(-t), b = v0 + x0;
  const double x = (x0 + b * t) * e, v = (b - x0 - b * t) * e;
  return {x, v, -x - 2 * v};
}

TEST(Fig27, RunsToTheEnd) {
  const auto& f = fig27();
  ASSERT_EQ(f.result.report.status, RunStatus::ok);
  EXPECT_EQ(f.rows(), 151u);  // 1.5 s at 0.01 s
  ASSERT_TRUE(f.scenario.model.rigid_body.has_value());
  EXPECT_EQ(f.scenario.model.type, "symmetric-vtol");
}

TEST(Fig27, CgIsExactlyTheLinearResponse) {
  const auto& f = fig27();
  const double x0[] = {0.5, -0.3, 0.2};
  const char* pos[] = {"x", "y", "z"};
  const char* vel[] = {"vx", "vy", "vz"};
  double worst = 0;
  for (std::size_t r = 0; r < f.rows(); ++r)
    for (int k = 0; k < 3; ++k) {
      const Response z = response(x0[k], 0.0, f.at(r, "t"));
      worst = std::max({worst, std::abs(f.at(r, pos[k]) - z.x), std::abs(f.at(r, vel[k]) - z.v)});
    }
  std::printf("[ measured ] max CG deviation from the linear response %.3g m\n", worst);
  EXPECT_LT(worst, 1e-7);
}

TEST(Fig27, BodyTumblesAndThrustGoesNegative) {
  const auto& f = fig27();
  const double m = 2.0, g = 9.81;
  double max_tilt = 0, min_tz = 1e300, max_lateral = 0, max_wz = 0;
  for (std::size_t r = 0; r < f.rows(); ++r) {
    max_tilt = std::max(max_tilt, f.at(r, "tilt"));
    min_tz = std::min(min_tz, f.at(r, "T_z"));
    max_lateral = std::max({max_lateral, std::abs(f.at(r, "T_x")), std::abs(f.at(r, "T_y"))});
    max_wz = std::max(max_wz, std::abs(f.at(r, "omega_z")));
  }
  std::printf("[ measured ] max tilt %.3f rad, min Tz %.3f N (weight %.3f N), max |Tx|, |Ty| %.3f N\n",
              max_tilt, min_tz, m * g, max_lateral);
  EXPECT_GT(max_tilt, 0.75 * kPi);         // [text] tumbles: well past horizontal
  EXPECT_LT(min_tz, -0.5 * m * g);         // [text] negative primary thrust
  EXPECT_GT(max_lateral, 0.5 * m * g);     // [text] large control thrusts
  EXPECT_LT(max_wz, 1e-12);                // [hand] (2.45)
  EXPECT_LT(f.result.metrics.min_u1, 0.0);  // the run summary shows it too (u1 = Tz)
}

// [hand] (2.33): the inputs are the body components of m (x'' + g Ez) for the linear response.
TEST(Fig27, InputsAreTheBodyForceOfTheLinearResponse) {
  const auto& f = fig27();
  const double m = 2.0, g = 9.81, x0[] = {0.5, -0.3, 0.2};
  double worst = 0;
  for (std::size_t r = 0; r < f.rows(); ++r) {
    const double t = f.at(r, "t");
    double need[3];
    for (int k = 0; k < 3; ++k) need[k] = m * response(x0[k], 0.0, t).a;
    need[2] += m * g;
    // columns of R from the quaternion
    const double w = f.at(r, "qw"), x = f.at(r, "qx"), y = f.at(r, "qy"), z = f.at(r, "qz");
    const double r1[] = {1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)};
    const double r2[] = {2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)};
    const double r3[] = {2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)};
    auto dot = [&](const double* a) { return a[0] * need[0] + a[1] * need[1] + a[2] * need[2]; };
    worst = std::max({worst, std::abs(f.at(r, "T_z") - dot(r3)), std::abs(f.at(r, "T_x") - dot(r1)),
                      std::abs(f.at(r, "T_y") - dot(r2))});
    // (2.44): tau = (l Ty, -l Tx, 0)
    worst = std::max({worst, std::abs(f.at(r, "tau_x") - 0.2 * f.at(r, "T_y")),
                      std::abs(f.at(r, "tau_y") + 0.2 * f.at(r, "T_x")), std::abs(f.at(r, "tau_z"))});
  }
  EXPECT_LT(worst, 1e-6);
}

// [hand] Near upright the zero dynamics are the saddle of (2.42): starting at rest, the linearised
// roll and pitch are phi0 cosh(r t), theta0 cosh(r t) with r = sqrt(l m g / Ixx) = 8.86 /s, so the
// small tilt grows as tilt0 cosh(r t) (the CG is nearly still: the thesis's "falls away").
TEST(Fig27, FallStartsAtTheSaddleRate) {
  const auto& f = fig27();
  const double rate = std::sqrt(0.2 * 2.0 * 9.81 / 0.05);
  for (std::size_t row : {5u, 10u}) {
    const double t = f.at(row, "t"), predicted = f.at(0, "tilt") * std::cosh(rate * t);
    std::printf("[ measured ] tilt(%.2f) = %.4f, tilt0 cosh(r t) = %.4f\n", t, f.at(row, "tilt"), predicted);
    EXPECT_NEAR(f.at(row, "tilt"), predicted, 0.03 * predicted);
  }
  // were upright the centre of the thesis's prose, the tilt would only oscillate about its start
  EXPECT_GT(f.at(30, "tilt"), 5 * f.at(0, "tilt"));
}

}  // namespace
