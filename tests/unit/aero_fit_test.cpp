// Fitting the RBF network (thesis (2.66)-(2.69)), its data files and its model file:
//   * a known smooth CN(Re, alpha) is recovered to a stated accuracy (both bases), SVD and QR agree,
//     and the normal equations (2.69) lose the accuracy the orthogonal solvers keep;
//   * noisy data: the held-out error estimates the noise, the error against the truth grows
//     about linearly with the noise (graceful), ridge regularisation shrinks the weights;
//   * too few points, a single Re, too small a grid: RbfFitError;
//   * CSV errors name file:line:column and the column; the model YAML round-trips exactly and its
//     errors name the line.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "aero/aero_model_file.hpp"
#include "aero/aero_samples.hpp"
#include "aero/rbf_fit.hpp"
#include "scenario/config_error.hpp"

namespace {

using namespace vtolkit;
using namespace vtolkit::app;
constexpr double kPi = 3.14159265358979323846;

/// The test surface: cos^2 alpha (0.8 + 0.3 sin 3u + 0.1 sin alpha), u = log-normalised Re on
/// [1e3, 1e7]. Smooth, not symmetric in alpha, zero in axial flow.
double truth(double re, double alpha) {
  const double u = (std::log(re) - std::log(1e3)) / (std::log(1e7) - std::log(1e3));
  const double c = std::cos(alpha);
  return c * c * (0.8 + 0.3 * std::sin(3 * u) + 0.1 * std::sin(alpha));
}

std::vector<AeroSample> grid_samples(int nre, int nalpha, double noise = 0, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<AeroSample> v;
  for (int i = 0; i < nre; ++i)
    for (int j = 0; j < nalpha; ++j) {
      AeroSample s;
      s.re = std::exp(std::log(1e3) + (std::log(1e7) - std::log(1e3)) * i / (nre - 1));
      s.alpha = -kPi / 2 + kPi * j / (nalpha - 1);
      s.cn = truth(s.re, s.alpha) + noise * g(rng);
      s.line = int(v.size()) + 2;
      v.push_back(s);
    }
  return v;
}

/// Max |network - truth| on a 61 x 61 grid that is not the data grid.
double max_error_vs_truth(const AppRbfNetwork& n) {
  double e = 0;
  for (int i = 0; i < 61; ++i)
    for (int j = 0; j < 61; ++j) {
      const double re = std::exp(std::log(1e3) + (std::log(1e7) - std::log(1e3)) * (i + 0.37) / 61.37);
      const double a = -kPi / 2 + kPi * (j + 0.21) / 61.21;
      e = std::max(e, std::abs(n.normal(re, std::sin(a)) - truth(re, a)));
    }
  return e;
}

RbfFitOptions options(int ns, int nr, int pad = 2) {
  RbfFitOptions o;
  o.n_sin = ns;
  o.n_re = nr;
  o.pad = pad;
  return o;
}

TEST(RbfFit, RecoversAKnownSmoothFunction) {
  const auto data = grid_samples(31, 31);
  RbfFitOptions o = options(10, 12);
  const RbfFitResult r = fit_rbf(data, o);
  EXPECT_EQ(r.rows, data.size());
  EXPECT_EQ(r.cols, 120u);
  EXPECT_EQ(r.rank, 120);
  EXPECT_GT(r.condition_number, 1e3);  // Gaussian bases are ill-conditioned: why not (2.69)
  EXPECT_LT(r.all.rms, 1e-5);
  EXPECT_LT(max_error_vs_truth(r.network), 1e-4);  // stated accuracy, cross-flow basis
  EXPECT_LT(r.holdout.rms, 3 * r.training.rms + 1e-6);
  EXPECT_EQ(r.network.normal(5e4, 1.0), 0.0);  // cross-flow basis: no normal force in axial flow
  o.basis = aero::RbfBasis::thesis;
  const RbfFitResult t = fit_rbf(data, o);
  EXPECT_LT(max_error_vs_truth(t.network), 2e-3);  // plain (2.61) must also learn the cos^2 alpha
  // the thesis's grid without padding is poorer near the edges of the data
  const RbfFitResult p0 = fit_rbf(data, options(10, 12, 0));
  EXPECT_GT(max_error_vs_truth(p0.network), 10 * max_error_vs_truth(r.network));
}

TEST(RbfFit, SvdAndQrAgreeAndTheNormalEquationsDoNot) {
  const auto data = grid_samples(25, 25);
  RbfFitOptions o = options(10, 10, 3);
  o.holdout = 0;
  o.width_factor = 2;  // wide Gaussians, 3 padding centres: very accurate, and cond(G) ~ 1e16
  o.solver = RbfSolver::svd;
  const RbfFitResult s = fit_rbf(data, o);
  o.solver = RbfSolver::qr;
  const RbfFitResult q = fit_rbf(data, o);
  EXPECT_NEAR(s.all.rms, q.all.rms, 1e-9);
  for (const AeroSample& p : data)
    EXPECT_NEAR(s.network.normal(p.re, std::sin(p.alpha)), q.network.normal(p.re, std::sin(p.alpha)), 1e-7);
  // (2.69) literally: w = (G^T G)^-1 G^T Y. With cond(G) ~ 1e16 the matrix G^T G (cond ~ 1e32)
  // is not even numerically positive definite (Cholesky fails), and a pivoted LDL^T solve loses
  // more than a decade of accuracy. (At cond(G) ~ 1e7 the residual would still be fine: the
  // weight errors lie where G is small.)
  Eigen::MatrixXd G(Eigen::Index(data.size()), s.network.centres());
  Eigen::VectorXd y(Eigen::Index(data.size()));
  std::vector<double> row(std::size_t(s.network.centres()));
  for (std::size_t i = 0; i < data.size(); ++i) {
    s.network.basis_row(data[i].re, std::sin(data[i].alpha), row.data());
    for (int c = 0; c < s.network.centres(); ++c) G(Eigen::Index(i), c) = row[std::size_t(c)];
    y(Eigen::Index(i)) = data[i].cn;
  }
  const Eigen::MatrixXd GtG = G.transpose() * G;
  EXPECT_NE(GtG.llt().info(), Eigen::Success);
  const Eigen::VectorXd w = GtG.ldlt().solve(G.transpose() * y);
  const double rms_normal = std::sqrt((y - G * w).squaredNorm() / double(y.size()));
  EXPECT_GT(s.condition_number, 1e12);
  EXPECT_GT(rms_normal, 10 * s.all.rms) << "normal equations rms " << rms_normal << " vs SVD " << s.all.rms;
}

TEST(RbfFit, NoisyDataDegradeGracefully) {
  double previous = 0;
  for (double noise : {1e-3, 1e-2, 5e-2}) {
    const auto data = grid_samples(31, 31, noise, 17);
    RbfFitOptions o = options(10, 12);
    const RbfFitResult r = fit_rbf(data, o);
    // the held-out error is an estimate of the noise level
    EXPECT_GT(r.holdout.rms, 0.8 * noise) << noise;
    EXPECT_LT(r.holdout.rms, 1.5 * noise) << noise;
    // the fitted surface is closer to the truth than the data are (averaging), and the error grows
    // with the noise, not faster than it
    const double e = max_error_vs_truth(r.network);
    EXPECT_LT(e, 3 * noise) << noise;
    EXPECT_GT(e, previous);
    previous = e;
    // ridge regularisation trades a little fit for smaller weights
    RbfFitOptions oridge = o;
    oridge.ridge = 1e-3;
    const RbfFitResult rr = fit_rbf(data, oridge);
    EXPECT_LT(rr.weight_norm, r.weight_norm);
    EXPECT_LT(rr.regularised_condition, r.condition_number);
    EXPECT_GE(rr.all.rms, r.all.rms - 1e-12);
  }
}

TEST(RbfFit, RidgeShrinksTheWeightsMonotonically) {
  const auto data = grid_samples(20, 20, 1e-2, 3);
  double previous = INFINITY;
  for (double ridge : {0.0, 1e-6, 1e-3, 1e-1, 10.0, 1e6}) {
    RbfFitOptions o = options(8, 8);
    o.ridge = ridge;
    o.holdout = 0;
    const RbfFitResult r = fit_rbf(data, o);
    EXPECT_LT(r.weight_norm, previous) << ridge;
    previous = r.weight_norm;
  }
  EXPECT_LT(previous, 1e-2);
}

TEST(RbfFit, RejectsDataThatCannotDetermineTheCentres) {
  const auto data = grid_samples(6, 6);  // 36 points
  EXPECT_THROW(fit_rbf(data, options(8, 8)), RbfFitError);  // 64 centres
  RbfFitOptions o = options(6, 6);                          // 36 centres: all points needed
  EXPECT_THROW(fit_rbf(data, o), RbfFitError);              // 20% held out
  o.holdout = 0;
  EXPECT_NO_THROW(fit_rbf(data, o));
  EXPECT_THROW(fit_rbf(data, options(5, 5, 2)), RbfFitError);  // fewer than 2 + 2 pad per axis
  std::vector<AeroSample> same(50);
  for (std::size_t i = 0; i < same.size(); ++i) same[i] = {1e4, -1.5 + 0.06 * double(i), 1.0, int(i)};
  try {
    fit_rbf(same, options(6, 6));
    ADD_FAILURE();
  } catch (const RbfFitError& e) {
    EXPECT_NE(std::string(e.what()).find("same Re"), std::string::npos) << e.what();
  }
}

TEST(RbfFit, HoldoutMaskIsDeterministicAndHasTheFraction) {
  const auto a = holdout_mask(10000, 0.2, 1), b = holdout_mask(10000, 0.2, 1), c = holdout_mask(10000, 0.2, 2);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  std::size_t n = 0;
  for (bool x : a) n += x;
  EXPECT_NEAR(double(n) / 10000, 0.2, 0.02);
  for (bool x : holdout_mask(100, 0.0, 1)) EXPECT_FALSE(x);
}

// ---- data files ----------------------------------------------------------------------------------
void expect_error(const std::string& text, int line, int col, const std::string& key,
                  const std::string& fragment) {
  try {
    parse_aero_samples(text, "data.csv");
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "data.csv");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.column(), col) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(AeroSamples, ReadsCommentsAnyColumnOrderAndExtraColumns) {
  const AeroSamples s =
      parse_aero_samples("# comment\n\nalpha, CN ,Re,source\n0.5,0.7,1e4,tunnel\n -0.25 , 1 ,2e5,x\r\n", "d.csv");
  ASSERT_EQ(s.points.size(), 2u);
  EXPECT_EQ(s.header_line, 3);
  EXPECT_EQ(s.points[0].re, 1e4);
  EXPECT_EQ(s.points[0].alpha, 0.5);
  EXPECT_EQ(s.points[0].cn, 0.7);
  EXPECT_EQ(s.points[1].alpha, -0.25);
  EXPECT_EQ(s.points[1].line, 5);
  EXPECT_EQ(s.last_line, 5);
}

TEST(AeroSamples, BadFilesNameLineColumnAndKey) {
  expect_error("", 1, 1, "header", "empty file");
  expect_error("Re,alpha\n1,2\n", 1, 1, "header", "missing column 'CN'");
  expect_error("Re,angle,CN\n1,2,3\n", 1, 1, "header", "missing column 'alpha'");
  expect_error("Re,alpha,CN,Re\n", 1, 13, "header", "appears twice");
  expect_error("Re,alpha,CN\n", 1, 1, "data", "no data rows");
  expect_error("Re,alpha,CN\n1e4,0.1,0.5\n1e4,0.2\n", 3, 8, "row", "has 2 fields");
  expect_error("Re,alpha,CN\n1e4,0.1,0.5,9\n", 2, 13, "row", "has 4 fields");
  expect_error("Re,alpha,CN\n1e4,abc,0.5\n", 2, 5, "alpha", "expected a number, got \"abc\"");
  expect_error("Re,alpha,CN\n1e4,0.1,nan\n", 2, 9, "CN", "expected a finite number");
  expect_error("Re,alpha,CN\n1e4,0.1,  inf\n", 2, 11, "CN", "expected a finite number");
  expect_error("Re,alpha,CN\n1e999,0.1,1\n", 2, 1, "Re", "expected a finite number");
  expect_error("Re,alpha,CN\n1e4,0.1,\n", 2, 9, "CN", "expected a number, got \"\"");
  expect_error("Re,alpha,CN\n0,0.1,1\n", 2, 1, "Re", "expected Re > 0");
  expect_error("Re,alpha,CN\n-5,0.1,1\n", 2, 1, "Re", "expected Re > 0");
  expect_error("Re,alpha,CN\n1e4,45,1\n", 2, 5, "alpha", "degrees?");
  expect_error("Re,alpha,CN\n1e4,1.6,1\n", 2, 5, "alpha", "|alpha| <= pi/2");
  EXPECT_NO_THROW(parse_aero_samples("Re,alpha,CN\n0,0.1,1\n", "d.csv", true));
}

TEST(AeroSamples, UnreadableFile) {
  try {
    read_aero_samples("/nonexistent/dir/data.csv");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/dir/data.csv");
    EXPECT_EQ(e.line(), 1);
    EXPECT_NE(std::string(e.what()).find("cannot read"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_aero_samples("/"), ConfigError);
}

// ---- model file ----------------------------------------------------------------------------------
TEST(RbfModelFile, RoundTripsExactly) {
  const auto data = grid_samples(20, 20);
  RbfFitOptions o = options(7, 9, 1);
  o.basis = aero::RbfBasis::thesis;
  o.re_scale = aero::ReynoldsScale::linear;
  o.width_factor = 1.3;
  const RbfFitResult r = fit_rbf(data, o);
  std::ostringstream out;
  write_rbf_model(out, r.network, {"vtolkit aero fit d.csv", "d.csv", &r});
  const AppRbfNetwork n = load_rbf_model_text(out.str(), "m.yaml");
  EXPECT_EQ(n.basis, r.network.basis);
  EXPECT_EQ(n.re_scale, r.network.re_scale);
  EXPECT_EQ(n.n_sin, 7);
  EXPECT_EQ(n.n_re, 9);
  EXPECT_EQ(n.pad_sin, 1);
  EXPECT_EQ(n.pad_re, 1);
  EXPECT_EQ(n.re_min, r.network.re_min);
  EXPECT_EQ(n.re_max, r.network.re_max);
  EXPECT_EQ(n.width_sin, r.network.width_sin);
  EXPECT_EQ(n.width_re, r.network.width_re);
  for (int i = 0; i < n.centres(); ++i) EXPECT_EQ(n.weights[std::size_t(i)], r.network.weights[std::size_t(i)]);
}

void expect_model_error(const std::string& text, int line, const std::string& key, const std::string& fragment) {
  try {
    load_rbf_model_text(text, "m.yaml");
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(RbfModelFile, ErrorsNameTheLine) {
  const std::string ok =
      "type: rbf\nbasis: cross-flow\nre_scale: log\nre_range: [1000, 1.0e+07]\ncentres: [2, 3]\n"
      "width: [1, 0.5]\nweights:\n  - [1, 2, 3]\n  - [4, 5, 6]\n";
  EXPECT_NO_THROW(load_rbf_model_text(ok, "m.yaml"));
  auto edit = [&](const std::string& a, const std::string& b) {
    std::string t = ok;
    t.replace(t.find(a), a.size(), b);
    return t;
  };
  expect_model_error(edit("type: rbf", "type: spline"), 1, "type", "expected rbf");
  expect_model_error(edit("basis: cross-flow", "basis: other"), 2, "basis", "cross-flow, thesis");
  expect_model_error(edit("re_range: [1000, 1.0e+07]", "re_range: [1000]"), 4, "re_range", "two numbers");
  expect_model_error(edit("re_range: [1000, 1.0e+07]", "re_range: [0, 1.0e+07]"), 4, "re_range", "Re > 0");
  expect_model_error(edit("centres: [2, 3]", "centres: [2, 3.5]"), 5, "centres", "integer");
  expect_model_error(edit("width: [1, 0.5]", "width: [1, -0.5]"), 6, "width", "> 0");
  expect_model_error(edit("  - [4, 5, 6]\n", ""), 8, "weights", "expected 2 rows");
  expect_model_error(edit("[4, 5, 6]", "[4, 5]"), 9, "weights[1]", "expected 3 numbers");
  expect_model_error(edit("[4, 5, 6]", "[4, x, 6]"), 9, "weights[1]", "expected a number");
  expect_model_error(edit("[4, 5, 6]", "[4, .nan, 6]"), 9, "weights[1]", "finite");
  expect_model_error(ok + "extra: 1\n", 10, "extra", "unknown key");
  expect_model_error(edit("centres: [2, 3]\n", "centres: [2, 3]\npad: [1, 0]\n"), 6, "pad", "from 0 to");
  expect_model_error("type: rbf\nweights: [\n", 3, "", "invalid YAML");
}

}  // namespace
