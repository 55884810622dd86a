// Wind models (include/vtolkit/sim/wind.hpp, docs/wind.md): the 1-cosine gust against its formula
// written out here; the Dryden records' sample statistics (variance, autocorrelation) against the
// analytic autocorrelations of the MIL-F-8785C spectra; the scale lengths against hand-computed
// values; streams keyed by (seed, run, realisation); the plant feels v - w(t); a closed-loop run of
// the aero cascade in turbulence completes, replays, and a campaign of it is the same on 1 and 2 threads.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "campaign/campaign.hpp"
#include "registry/run_loop.hpp"
#include "scenario/scenario.hpp"
#include "vtolkit/sim/wind.hpp"

namespace {

using namespace vtolkit;
using namespace vtolkit::app;
constexpr double kPi = 3.14159265358979323846;

TEST(Wind, OneMinusCosineGustFollowsItsFormula) {
  OneMinusCosineGust<double> g;
  g.start = 2.0;
  g.rise_time = 1.5;
  g.amplitude = Vec3<double>(3.0, -4.0, 1.0);
  for (const GustShape shape : {GustShape::ramp, GustShape::pulse}) {
    g.shape = shape;
    for (int i = -20; i <= 100; ++i) {
      const double t = 2.0 + 0.05 * i;
      const double x = t - 2.0;  // the formula, written out: Vm/2 (1 - cos(pi x/T)) over [0, T] (ramp) or [0, 2T]
      double f = 0;
      if (x > 0 && x < 1.5) f = 0.5 * (1 - std::cos(kPi * x / 1.5));
      else if (x >= 1.5 && shape == GustShape::ramp) f = 1;
      else if (x >= 1.5 && x < 3.0) f = 0.5 * (1 - std::cos(kPi * x / 1.5));
      const Vec3<double> w = g.velocity(t);
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(w[j], g.amplitude[j] * f, 1e-14) << int(shape) << " t=" << t;
    }
    EXPECT_NEAR(g.profile(2.75), 0.5, 1e-15);  // halfway up at T/2
  }
  g.shape = GustShape::pulse;
  EXPECT_NEAR(g.profile(3.5), 1.0, 1e-15);  // the peak at T
  EXPECT_EQ(g.profile(5.0), 0.0);            // over after 2T
}

TEST(Wind, DrydenLowAltitudeScaleLengthsAndIntensities) {
  // h = 1000 ft: 0.177 + 0.000823 h = 1, so L_u = L_v = L_w = h and sigma_u = sigma_v = sigma_w
  const DrydenParams<double> top = dryden_low_altitude(1000 * kFootMetres, 15.0);
  EXPECT_NEAR(top.length_u, 304.8, 1e-9);
  EXPECT_NEAR(top.length_w, 304.8, 1e-9);
  EXPECT_NEAR(top.sigma_w, 1.5, 1e-12);
  EXPECT_NEAR(top.sigma_u, 1.5, 1e-12);
  // h = 20 ft (by hand: 0.177 + 0.01646 = 0.19346; 0.19346^1.2 = 0.13929, 0.19346^0.4 = 0.51842)
  const DrydenParams<double> low = dryden_low_altitude(20 * kFootMetres, 10.0);
  EXPECT_NEAR(low.length_u / kFootMetres, 20 / 0.13929, 0.02);
  EXPECT_NEAR(low.length_w / kFootMetres, 20, 1e-9);
  EXPECT_NEAR(low.sigma_w, 1.0, 1e-12);
  EXPECT_NEAR(low.sigma_u, 1 / 0.51842, 1e-3);
  EXPECT_EQ(low.sigma_v, low.sigma_u);
  EXPECT_EQ(low.length_v, low.length_u);
}

/// A turbulence scenario's record through the application's path (Philox keyed by seed, run).
struct Record {
  std::vector<double> buffer;
  TurbulenceRecord<double> r;
};
AeroModelConfig turbulence_config(double w20, double altitude, double speed, double rate, std::uint32_t realisation = 0) {
  AeroModelConfig c;
  c.type = "first-order";
  c.turbulence.w20 = w20;
  c.turbulence.altitude = altitude;
  c.turbulence.speed = speed;
  c.turbulence.sample_rate = rate;
  c.turbulence.realisation = realisation;
  return c;
}
Record record(const AeroModelConfig& c, double duration, std::uint64_t seed, std::uint64_t run) {
  Record rec;
  rec.r = scenario_turbulence(c, false, duration, seed, run, rec.buffer);
  return rec;
}

/// Sample autocorrelation of component j at lag m (the record's mean removed).
double autocovariance(const std::vector<double>& b, int j, std::size_t m) {
  const std::size_t n = b.size() / 3;
  double mean = 0;
  for (std::size_t k = 0; k < n; ++k) mean += b[3 * k + std::size_t(j)];
  mean /= double(n);
  double s = 0;
  for (std::size_t k = 0; k + m < n; ++k) s += (b[3 * k + std::size_t(j)] - mean) * (b[3 * (k + m) + std::size_t(j)] - mean);
  return s / double(n - m);
}

// The record is the continuous process sampled exactly, at any rate: the statistics are checked at
// 20 Hz over 20000 s (4e5 samples, 2e6 normal numbers: well under a second) so that the record is
// long against the correlation times L/V (3.4 s for u, 0.5 s for w at h = 10 m, V = 20 m/s). The
// estimators' standard deviations are about sqrt(2 L/(V T)) sigma^2 (T: the record's length); the
// tolerances are 5 of them.
TEST(Wind, DrydenRecordHasTheSpectrumsVarianceAndAutocorrelation) {
  const double V = 20, h = 10, T = 20000;
  const AeroModelConfig c = turbulence_config(15.4, h, V, 20.0);
  const Record rec = record(c, T, 11, 3);
  ASSERT_TRUE(rec.r.active());
  const DrydenParams<double> p = dryden_low_altitude(h, 15.4);
  const double sigma[3] = {p.sigma_u, p.sigma_v, p.sigma_w}, L[3] = {p.length_u, p.length_v, p.length_w};
  for (int j = 0; j < 3; ++j) {
    const double tol = 5 * std::sqrt(2 * L[j] / (V * T));
    const double var = autocovariance(rec.buffer, j, 0);
    EXPECT_NEAR(var / (sigma[j] * sigma[j]), 1.0, tol) << "component " << j;
    double worst = 0;
    for (const double lag_over_t : {0.25, 0.5, 1.0, 2.0}) {  // lags in units of L/V
      const double tau = lag_over_t * L[j] / V;
      const std::size_t m = std::size_t(std::lround(tau * 20.0));
      const double x = V * double(m) / 20.0;  // the lag actually taken, as a distance
      // the analytic autocorrelations (docs/wind.md#dryden): exp(-x/L), (1 - x/(2L)) exp(-x/L)
      const double expected = j == 0 ? std::exp(-x / L[j]) : (1 - x / (2 * L[j])) * std::exp(-x / L[j]);
      const double measured = autocovariance(rec.buffer, j, m) / (sigma[j] * sigma[j]);
      EXPECT_NEAR(measured, expected, tol) << "component " << j << " lag " << tau << " s";
      worst = std::max(worst, std::abs(measured - expected));
    }
    std::printf("[ measured ] %c: variance / sigma^2 %.4f, max |rho - rho_Dryden| %.4f  (tolerance %.3f)\n",
                "uvw"[j], var / (sigma[j] * sigma[j]), worst, tol);
  }
  // the lateral correlation turns negative beyond x = 2L (the spectrum's (1 + 3 (L W)^2) numerator),
  // the longitudinal one never does: at x = 3 L, -0.025 and +0.05 of sigma^2
  const std::size_t m3 = std::size_t(std::lround(3 * L[2] / V * 20.0));
  EXPECT_LT(autocovariance(rec.buffer, 2, m3), 0.0);
}

// The PSD at a few frequencies: averaged periodograms of 2^12-sample segments (direct DFT at the
// chosen bins, Hann window) against the analytic one-sided temporal PSD Phi(w/V)/V; the estimate
// of 97 segments has a relative standard deviation of about 1/sqrt(97) = 0.10, tolerance 0.4 (the
// window's leakage at the lowest bin is a few percent).
TEST(Wind, DrydenRecordHasTheSpectrum) {
  const double V = 20, h = 10, rate = 20, T = 20000;
  const Record rec = record(turbulence_config(15.4, h, V, rate), T, 5, 0);
  const DrydenParams<double> p = dryden_low_altitude(h, 15.4);
  const std::size_t n = 4096, segments = rec.buffer.size() / 3 / n;
  std::vector<double> window(n);
  double wsum2 = 0;
  for (std::size_t k = 0; k < n; ++k) {
    window[k] = 0.5 - 0.5 * std::cos(2 * kPi * double(k) / double(n));
    wsum2 += window[k] * window[k];
  }
  for (int j = 0; j < 3; ++j) {
    const double sigma = j == 0 ? p.sigma_u : j == 1 ? p.sigma_v : p.sigma_w;
    const double L = j == 0 ? p.length_u : j == 1 ? p.length_v : p.length_w;
    for (const std::size_t bin : {std::size_t(8), std::size_t(40), std::size_t(200), std::size_t(800)}) {
      const double f = double(bin) * rate / double(n), omega = 2 * kPi * f;  // [Hz], [rad/s]
      double psd = 0;
      for (std::size_t s = 0; s < segments; ++s) {
        double re = 0, im = 0, c = 1, sn = 0;  // e^{-i omega k/rate} by a rotation per sample
        const double dc = std::cos(omega / rate), ds = std::sin(omega / rate);
        for (std::size_t k = 0; k < n; ++k) {
          const double v = window[k] * rec.buffer[3 * (s * n + k) + std::size_t(j)];
          re += v * c;
          im -= v * sn;
          const double c1 = c * dc - sn * ds;
          sn = sn * dc + c * ds;
          c = c1;
        }
        psd += 2 * (re * re + im * im) / (rate * wsum2);  // one-sided, per Hz
      }
      psd /= double(segments);
      // the spectra of the specification in spatial frequency W = omega/V [rad/m], one-sided in W:
      // per rad/s divide by V, per Hz multiply by 2 pi
      const double W = omega / V, lw = L * W;
      const double phi = j == 0 ? sigma * sigma * 2 * L / kPi / (1 + lw * lw)
                                : sigma * sigma * L / kPi * (1 + 3 * lw * lw) / ((1 + lw * lw) * (1 + lw * lw));
      const double expected = phi / V * 2 * kPi;
      EXPECT_NEAR(psd / expected, 1.0, 0.4) << "component " << j << " f " << f << " Hz";
      std::printf("[ measured ] %c: PSD / Dryden at %.3f Hz %.3f  (tolerance 0.4)\n", "uvw"[j], f, psd / expected);
    }
  }
}

TEST(Wind, TurbulenceStreamsDependOnlyOnTheirKey) {
  const AeroModelConfig c = turbulence_config(7.7, 10, 0, 100);
  const Record a = record(c, 5, 21, 4), same = record(c, 5, 21, 4), other_run = record(c, 5, 21, 5),
               other_seed = record(c, 5, 22, 4), other_realisation = record(turbulence_config(7.7, 10, 0, 100, 1), 5, 21, 4);
  ASSERT_EQ(a.buffer.size(), 3u * 502u);  // [0, 5 s + one period] at 100 Hz
  EXPECT_EQ(a.buffer, same.buffer);
  EXPECT_NE(a.buffer, other_run.buffer);
  EXPECT_NE(a.buffer, other_seed.buffer);
  EXPECT_NE(a.buffer, other_realisation.buffer);
  // a prefix of a longer record is the shorter record: sample k depends on k, not on the length
  const Record longer = record(c, 9, 21, 4);
  EXPECT_TRUE(std::equal(a.buffer.begin(), a.buffer.end(), longer.buffer.begin()));
}

TEST(Wind, TurbulenceRecordIsInterpolatedAndHeldAlongItsAxes) {
  AeroModelConfig c = turbulence_config(7.7, 10, 0, 100);
  c.wind = {3.0, 4.0, 0.0};  // u along (0.6, 0.8, 0), v along Ez x u = (-0.8, 0.6, 0), w along Ez
  const Record rec = record(c, 1, 1, 1);
  const TurbulenceRecord<double>& r = rec.r;
  const double* b = rec.buffer.data();
  auto inertial = [&](double u, double v, double w) { return Vec3<double>(0.6 * u - 0.8 * v, 0.8 * u + 0.6 * v, w); };
  const Vec3<double> at0 = r.velocity(0.0), e0 = inertial(b[0], b[1], b[2]);
  EXPECT_LT((at0 - e0).norm(), 1e-14);
  const Vec3<double> mid = r.velocity(0.0525), lo = inertial(b[15], b[16], b[17]), hi = inertial(b[18], b[19], b[20]);
  EXPECT_LT((mid - (0.75 * lo + 0.25 * hi)).norm(), 1e-12);  // t = 5.25 periods
  const std::size_t last = r.count - 1;
  EXPECT_LT((r.velocity(50.0) - inertial(b[3 * last], b[3 * last + 1], b[3 * last + 2])).norm(), 1e-14);
  EXPECT_LT((r.velocity(-1.0) - e0).norm(), 1e-14);
}

// The plant in a wind field feels v - w - w_field(t): its rates equal those of the same plant in the
// constant wind w + w_field(t); without a field rates(t, ...) is rates(...) bit for bit.
TEST(Wind, RigidBodyPlantFeelsTheWindFieldAtTheRatesTime) {
  const Scenario s = load_scenario_text(R"(model:
  type: symmetric-vtol
  mass: 2.0
  inertia: {xx: 0.05, zz: 0.03}
  eccentricity: 0.2
  aero: {type: first-order, wind: {x: 2.0}, gust: {x: 3.0, z: -1.0, start: 0.5, rise_time: 0.4, shape: pulse}}
controller: {type: feedback-linearisation, yaw: damp, target: {x: 0, y: 0, z: 0}}
initial_state: {x: 0, y: 0, z: 0, vx: 1.0, roll: 0.3}
simulation: {duration: 1, sample_period: 0.1}
)",
                                        "<test>");
  const RigidBodyAppPlant plant = make_rigid_body_plant(s);
  ASSERT_TRUE(plant.wind_field.active());
  const auto k = plant.kinematics(initial_rigid_body_state(s));
  const Vtol6Input<double> u{20.0, Vec3<double>(0.01, -0.02, 0.0)};
  for (const double t : {0.0, 0.6, 0.7, 0.9, 2.0}) {
    double dx[13], ref[13];
    plant.rates(t, k, u, dx);
    RigidBodyAppPlant frozen = plant;
    frozen.wind_field = {};
    const double f = t > 0.5 && t < 1.3 ? 0.5 * (1 - std::cos(kPi * (t - 0.5) / 0.4)) : 0.0;
    frozen.wind = Vec3<double>(2.0 + 3.0 * f, 0.0, -1.0 * f);
    frozen.rates(k, u, ref);
    for (int i = 0; i < 13; ++i) EXPECT_NEAR(dx[i], ref[i], 1e-13 * (1 + std::abs(ref[i]))) << "t " << t << " i " << i;
  }
  RigidBodyAppPlant still = plant;
  still.wind_field = {};
  double a[13], b[13];
  still.rates(0.7, k, u, a);
  still.rates(k, u, b);
  for (int i = 0; i < 13; ++i) EXPECT_EQ(a[i], b[i]);
}

TEST(Wind, PvtolPlantFeelsTheGustInItsPlane) {
  const Scenario s = load_scenario_text(R"(model:
  type: pvtol
  gravity: 9.81
  mass: 2.0
  aero: {type: first-order, wind: {x: 1.0}, gust: {x: 2.0, y: 0.5, rise_time: 0.5}}
controller: {type: cascade}
initial_state: {theta: 0.2, vx: 0.5}
simulation: {duration: 1, sample_period: 0.1}
)",
                                        "<test>");
  const PvtolAppPlant plant = make_pvtol_plant(s);
  const auto k = plant.kinematics(initial_cg_state(s));
  const PvtolInput<double> u{9.81, 0.1};
  double dx[6], ref[6];
  plant.rates(0.25, k, u, dx);  // halfway up the ramp: w = (1 + 1, 0.25)
  PvtolAppPlant frozen = plant;
  frozen.wind_field = {};
  frozen.wind = Vec2<double>(2.0, 0.25);
  frozen.rates(k, u, ref);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(dx[i], ref[i], 1e-13 * (1 + std::abs(ref[i]))) << i;
}

constexpr const char* kTurbulentHover = R"(model:
  type: symmetric-vtol
  mass: 2.0
  inertia: {xx: 0.05, zz: 0.03}
  eccentricity: 0.2
  aero: {type: first-order, wind: {x: 5.0}, turbulence: {w20: 7.7, altitude: 10}}
controller:
  type: aero-cascade
  inversion: numerical
  thrust_law: modified-nonnegative
  attitude_error: sphere
  gains: {c11: 1, c12: 2, c21: 1, c22: 2, d1: 4, d2: 4}
initial_state: {lambda_x: 0, lambda_y: 0, lambda_z: 0}
simulation: {duration: 3, sample_period: 0.1, rtol: 1.0e-7, atol: 1.0e-7}
sensors: {seed: 9}
)";

TEST(Wind, AeroCascadeInTurbulenceCompletesAndReplays) {
  const Scenario s = load_scenario_text(kTurbulentHover, "<test>");
  const RunResult a = run_scenario(s, true), b = run_scenario(s, true);
  ASSERT_EQ(a.report.status, RunStatus::ok);
  EXPECT_EQ(a.series.data, b.series.data);  // replayable: bit for bit
  const std::size_t wx = a.series.column("wind_x"), wz = a.series.column("wind_z");
  double spread = 0;
  for (std::size_t i = 0; i < a.series.rows(); ++i) spread = std::max(spread, std::abs(a.series.at(i, wx) - 5.0));
  EXPECT_GT(spread, 0.05);  // the wind column carries the turbulence around the 5 m/s mean
  EXPECT_LT(spread, 5.0);
  EXPECT_NE(a.series.at(3, wz), 0.0);
  // another run index: another realisation
  Scenario other = s;
  other.sensors.run = 1;
  const RunResult c = run_scenario(other, true);
  ASSERT_EQ(c.report.status, RunStatus::ok);
  EXPECT_NE(a.series.at(5, wx), c.series.at(5, wx));
}

TEST(Wind, CampaignsSampleTheGustAndTurbulenceKeys) {
  Scenario s = load_scenario_text(kTurbulentHover, "<test>");
  const auto parsed = s.model.aero;
  EXPECT_EQ(set_scenario_number(s, "model.aero.turbulence.w20", 15.4), "");
  EXPECT_EQ(set_scenario_number(s, "model.aero.gust.y", 2.0), "");
  EXPECT_EQ(set_scenario_number(s, "model.aero.gust.rise_time", 0.5), "");
  EXPECT_EQ(s.model.aero->turbulence.w20, 15.4);
  EXPECT_EQ(s.model.aero->gust.amplitude[1], 2.0);
  EXPECT_EQ(s.model.aero->gust.rise_time, 0.5);
  EXPECT_EQ(parsed->turbulence.w20, 7.7);  // a copy: the parsed model is shared
  EXPECT_NE(set_scenario_number(s, "model.aero.turbulence.altitude", 1000.0), "");  // above 1000 ft
  EXPECT_NE(set_scenario_number(s, "model.aero.gust.rise_time", 0.0), "");
  EXPECT_NE(set_scenario_number(s, "simulation.duration", 1e5), "");  // 1e7 turbulence samples
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}

TEST(Wind, TurbulenceCampaignIsTheSameOnOneAndTwoThreads) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(::testing::TempDir()) / ("vtolkit_wind_campaign_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  {
    std::ofstream f(root / "campaign.yaml");
    f << "name: wind_campaign\ndescription: wind_test.cpp\nscenario:\n";
    std::stringstream body(kTurbulentHover);
    for (std::string line; std::getline(body, line);) {
      if (const auto at = line.find("duration: 3,"); at != std::string::npos) line.replace(at, 12, "duration: 1.5,");
      f << "  " << line << "\n";
    }
    f << "controllers:\n  numerical: {inversion: numerical}\nruns: 4\nseed: 5\nsampling:\n  - {type: uniform, key: initial_state.lambda_x, low: -0.01, high: 0.01}\nmetrics: [cost_mu, cost_thrust]\n";
  }
  const CampaignSpec spec = load_campaign_file((root / "campaign.yaml").string());
  std::string runs[2];
  for (unsigned threads : {1u, 2u}) {
    CampaignOptions o;
    o.output_dir = (root / ("t" + std::to_string(threads))).string();
    o.threads = threads;
    ASSERT_TRUE(run_campaign(spec, o).complete);
    runs[threads - 1] = slurp(fs::path(o.output_dir) / "runs.csv");
  }
  EXPECT_FALSE(runs[0].empty());
  EXPECT_EQ(runs[0], runs[1]);
  std::size_t ok = 0;  // every run completed
  for (std::size_t at = runs[0].find(",ok,"); at != std::string::npos; at = runs[0].find(",ok,", at + 1)) ++ok;
  EXPECT_EQ(ok, 4u) << runs[0];
  std::error_code ec;
  fs::remove_all(root, ec);
}

}  // namespace
