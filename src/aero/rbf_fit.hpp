// Fitting the RBF network (thesis (2.66)-(2.69)) to measured CN(Re, alpha): the weights that
// minimise J = 1/2 |Y - G w|^2 + 1/2 lambda |w|^2 (lambda = 0 is the thesis's cost), computed with
// an orthogonal factorisation of G -- never the normal equations (2.69), whose matrix G^T G has the
// squared condition number of G (Gaussian bases with kappa ~ spacing give cond(G) of 1e3-1e6, so
// cond(G^T G) of 1e6-1e12).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "aero/aero_samples.hpp"
#include "vtolkit/aero/rbf_network.hpp"

namespace vtolkit::app {

/// The application's network type: up to 64 x 64 = 4096 centres (32 KB of weights).
using AppRbfNetwork = aero::RbfNetwork<double, 4096, 64>;

enum class RbfSolver { svd, qr };

struct RbfFitOptions {
  int n_sin = 8;   ///< centres along sin alpha
  int n_re = 12;   ///< centres along Re
  aero::RbfBasis basis = aero::RbfBasis::cross_flow;
  aero::ReynoldsScale re_scale = aero::ReynoldsScale::log;
  int pad = 1;                ///< centres beyond each end of the data range, per axis (of n_sin, n_re)
  double width_factor = 1.0;  ///< kappa = factor x grid spacing (per axis)
  double ridge = 0.0;         ///< lambda >= 0
  double holdout = 0.2;       ///< fraction of points held out to estimate the error, in [0, 1)
  std::uint64_t seed = 1;     ///< selects the held-out points (deterministic, portable)
  RbfSolver solver = RbfSolver::svd;
  std::optional<std::pair<double, double>> re_range;  ///< centre span; default: the data's
};

struct FitErrors {
  std::size_t points = 0;
  double rms = 0;  ///< sqrt(mean squared error)
  double max = 0;  ///< max |error|
};

struct RbfFitResult {
  AppRbfNetwork network;     ///< fitted to all points (the model to write)
  FitErrors all;             ///< that network on all points
  FitErrors training;        ///< the network fitted to the training part, on it
  FitErrors holdout;         ///< ... and on the held-out part (points = 0 if holdout = 0)
  double sigma_max = 0, sigma_min = 0;  ///< extreme singular values of G (all points)
  double condition_number = 0;          ///< sigma_max / sigma_min of G (inf if rank deficient)
  double regularised_condition = 0;     ///< of [G; sqrt(lambda) I]
  int rank = 0;                          ///< numerical rank of G
  std::size_t rows = 0, cols = 0;        ///< size of G
  double weight_norm = 0;                ///< |w|
  std::size_t distinct_re = 0, distinct_sin = 0;  ///< distinct data values along each axis
  double seconds = 0;
};

/// Thrown for data that cannot determine the centres (the command adds the file position).
struct RbfFitError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The points held out for the error estimate (deterministic in seed and index).
std::vector<bool> holdout_mask(std::size_t n, double fraction, std::uint64_t seed);

/// Fit. Requires valid options (n >= 2 + 2 pad per axis, within capacity, ridge >= 0, width > 0,
/// holdout in [0, 1)) and at least as many training points as centres; throws RbfFitError
/// otherwise.
RbfFitResult fit_rbf(const std::vector<AeroSample>& data, const RbfFitOptions& options);

/// Errors of a network on samples.
FitErrors fit_errors(const AppRbfNetwork& network, const std::vector<AeroSample>& data);

}  // namespace vtolkit::app
