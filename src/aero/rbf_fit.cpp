#include "aero/rbf_fit.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <tuple>

namespace vtolkit::app {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

Eigen::MatrixXd design_matrix(const AppRbfNetwork& net, const std::vector<AeroSample>& data,
                              const std::vector<std::size_t>& rows) {
  Eigen::MatrixXd G(Eigen::Index(rows.size()), net.centres());
  std::vector<double> row(std::size_t(net.centres()));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const AeroSample& s = data[rows[r]];
    net.basis_row(s.re, std::sin(s.alpha), row.data());  // (2.68), x = [sin alpha, Re] (2.58)
    for (int c = 0; c < net.centres(); ++c) G(Eigen::Index(r), c) = row[std::size_t(c)];
  }
  return G;
}

struct Solution {
  Eigen::VectorXd w;
  Eigen::VectorXd sigma;  ///< singular values of G, descending
  int rank = 0;
};

/// min |y - G w|^2 + ridge |w|^2 by SVD (filter factors) or by column-pivoting Householder QR of
/// [G; sqrt(ridge) I]. Not (G^T G + ridge I)^-1 G^T y.
Solution solve(const Eigen::MatrixXd& G, const Eigen::VectorXd& y, double ridge, RbfSolver solver) {
  Solution s;
  const double eps = std::numeric_limits<double>::epsilon();
  const double dim = double(std::max(G.rows(), G.cols()));
  if (solver == RbfSolver::svd) {
    Eigen::BDCSVD<Eigen::MatrixXd> svd(G, Eigen::ComputeThinU | Eigen::ComputeThinV);
    s.sigma = svd.singularValues();
    const double tol = s.sigma.size() ? s.sigma(0) * dim * eps : 0.0;
    Eigen::VectorXd c = svd.matrixU().transpose() * y;
    for (Eigen::Index k = 0; k < c.size(); ++k) {
      const double sk = s.sigma(k);
      if (sk > tol) ++s.rank;
      c(k) = (sk > tol || ridge > 0) ? c(k) * sk / (sk * sk + ridge) : 0.0;
    }
    s.w = svd.matrixV() * c;
    return s;
  }
  Eigen::MatrixXd A = G;
  Eigen::VectorXd b = y;
  if (ridge > 0) {
    A.resize(G.rows() + G.cols(), G.cols());
    A << G, std::sqrt(ridge) * Eigen::MatrixXd::Identity(G.cols(), G.cols());
    b.resize(G.rows() + G.cols());
    b << y, Eigen::VectorXd::Zero(G.cols());
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  s.w = qr.solve(b);
  s.sigma = Eigen::BDCSVD<Eigen::MatrixXd>(G).singularValues();
  const double tol = s.sigma.size() ? s.sigma(0) * dim * eps : 0.0;
  for (Eigen::Index k = 0; k < s.sigma.size(); ++k) s.rank += s.sigma(k) > tol ? 1 : 0;
  return s;
}

FitErrors errors(const Eigen::MatrixXd& G, const Eigen::VectorXd& y, const Eigen::VectorXd& w) {
  FitErrors e;
  e.points = std::size_t(y.size());
  if (y.size() == 0) return e;
  const Eigen::VectorXd r = y - G * w;  // epsilon = Y - Y_hat
  e.rms = std::sqrt(r.squaredNorm() / double(r.size()));
  e.max = r.cwiseAbs().maxCoeff();
  return e;
}

}  // namespace

std::vector<bool> holdout_mask(std::size_t n, double fraction, std::uint64_t seed) {
  std::vector<bool> held(n, false);
  if (fraction <= 0) return held;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t h = splitmix64(splitmix64(seed) ^ std::uint64_t(i));
    held[i] = double(h >> 11) * 0x1.0p-53 < fraction;
  }
  return held;
}

FitErrors fit_errors(const AppRbfNetwork& network, const std::vector<AeroSample>& data) {
  FitErrors e;
  e.points = data.size();
  double sq = 0;
  for (const AeroSample& s : data) {
    const double r = s.cn - network.normal(s.re, std::sin(s.alpha));
    sq += r * r;
    e.max = std::max(e.max, std::abs(r));
  }
  e.rms = data.empty() ? 0.0 : std::sqrt(sq / double(data.size()));
  return e;
}

RbfFitResult fit_rbf(const std::vector<AeroSample>& data, const RbfFitOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.pad < 0) throw RbfFitError("the padding must be >= 0");
  if (o.n_sin < 2 + 2 * o.pad || o.n_re < 2 + 2 * o.pad)
    throw RbfFitError("need at least 2 + 2 x pad = " + std::to_string(2 + 2 * o.pad) +
                      " centres along each axis, got " + std::to_string(o.n_sin) + "x" +
                      std::to_string(o.n_re));
  if (o.n_sin > AppRbfNetwork::max_axis || o.n_re > AppRbfNetwork::max_axis ||
      o.n_sin * o.n_re > AppRbfNetwork::max_centres)
    throw RbfFitError("at most " + std::to_string(AppRbfNetwork::max_axis) + " centres per axis and " +
                      std::to_string(AppRbfNetwork::max_centres) + " in all, got " +
                      std::to_string(o.n_sin) + "x" + std::to_string(o.n_re));
  if (!(o.ridge >= 0) || !std::isfinite(o.ridge)) throw RbfFitError("the ridge must be a finite number >= 0");
  if (!(o.width_factor > 0) || !std::isfinite(o.width_factor))
    throw RbfFitError("the width factor must be a finite number > 0");
  if (!(o.holdout >= 0 && o.holdout < 1)) throw RbfFitError("the held-out fraction must be in [0, 1)");

  double lo = INFINITY, hi = -INFINITY;
  for (const AeroSample& s : data) {
    lo = std::min(lo, s.re);
    hi = std::max(hi, s.re);
  }
  if (o.re_range) std::tie(lo, hi) = *o.re_range;
  if (!(hi > lo))
    throw RbfFitError(o.re_range ? "the Re range must be increasing"
                                 : "all points have the same Re; the centres need a range of Re to span");
  if (o.re_scale == aero::ReynoldsScale::log && !(lo > 0))
    throw RbfFitError("the log Re scale needs Re > 0 over the whole range");

  const int n = o.n_sin * o.n_re;
  const std::vector<bool> held = holdout_mask(data.size(), o.holdout, o.seed);
  std::vector<std::size_t> all(data.size()), train, test;
  for (std::size_t i = 0; i < data.size(); ++i) {
    all[i] = i;
    (held[i] ? test : train).push_back(i);
  }
  if (data.size() < std::size_t(n))
    throw RbfFitError(std::to_string(data.size()) + " points for " + std::to_string(o.n_sin) + "x" +
                      std::to_string(o.n_re) + " = " + std::to_string(n) +
                      " centres; need at least as many points as centres (use fewer --centres or "
                      "more data)");
  if (train.size() < std::size_t(n))
    throw RbfFitError(std::to_string(train.size()) + " training points (" +
                      std::to_string(test.size()) + " of " + std::to_string(data.size()) +
                      " held out) for " + std::to_string(n) +
                      " centres; need at least as many as centres (use --holdout 0, fewer "
                      "--centres or more data)");

  RbfFitResult r;
  r.network = aero::make_rbf_grid<double, AppRbfNetwork::max_centres, AppRbfNetwork::max_axis>(
      o.n_sin, o.n_re, lo, hi, o.basis, o.re_scale, o.width_factor, o.pad);

  auto values = [&](const std::vector<std::size_t>& rows) {
    Eigen::VectorXd y(Eigen::Index(rows.size()));
    for (std::size_t i = 0; i < rows.size(); ++i) y(Eigen::Index(i)) = data[rows[i]].cn;  // (2.66)
    return y;
  };

  if (!test.empty()) {
    const Eigen::MatrixXd Gt = design_matrix(r.network, data, train);
    const Eigen::VectorXd yt = values(train);
    const Solution st = solve(Gt, yt, o.ridge, o.solver);
    r.training = errors(Gt, yt, st.w);
    r.holdout = errors(design_matrix(r.network, data, test), values(test), st.w);
  }
  const Eigen::MatrixXd G = design_matrix(r.network, data, all);  // (2.67)-(2.68)
  const Eigen::VectorXd y = values(all);
  const Solution s = solve(G, y, o.ridge, o.solver);
  r.all = errors(G, y, s.w);
  if (test.empty()) r.training = r.all;
  if (!s.w.allFinite() || !std::isfinite(r.all.rms) || !std::isfinite(r.all.max))
    throw RbfFitError("the least-squares fit gave non-finite weights or errors (|w| = " +
                      std::to_string(s.w.norm()) + "); scale CN or add a --ridge");
  for (int i = 0; i < n; ++i) r.network.weights[std::size_t(i)] = s.w(i);
  r.rows = std::size_t(G.rows());
  r.cols = std::size_t(G.cols());
  r.rank = s.rank;
  r.sigma_max = s.sigma.size() ? s.sigma(0) : 0.0;
  r.sigma_min = s.sigma.size() ? s.sigma(s.sigma.size() - 1) : 0.0;
  r.condition_number = r.sigma_min > 0 ? r.sigma_max / r.sigma_min : INFINITY;
  r.regularised_condition = std::sqrt((r.sigma_max * r.sigma_max + o.ridge) /
                                      (r.sigma_min * r.sigma_min + o.ridge));
  r.weight_norm = s.w.norm();
  {
    std::vector<double> res, sins;
    for (const AeroSample& d : data) {
      res.push_back(d.re);
      sins.push_back(std::sin(d.alpha));
    }
    auto distinct = [](std::vector<double>& v) {
      std::sort(v.begin(), v.end());
      return std::size_t(std::unique(v.begin(), v.end()) - v.begin());
    };
    r.distinct_re = distinct(res);
    r.distinct_sin = distinct(sins);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace vtolkit::app
