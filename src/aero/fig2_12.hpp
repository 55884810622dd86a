// `vtolkit reproduce fig2.12`: thesis Figs 2.11-2.12 for the cylinder of section 2.4.5 -- the
// cross-flow CN(Re) spline, the first-order surface CN(Re, alpha) = CN(Re, 0) cos^2 alpha (2.55)
// and RBF networks (2.61) fitted to samples of it, with their errors.
#pragma once

#include "reproduce/reproduce.hpp"

namespace vtolkit::app {

ReproductionInfo fig_2_12_info();

/// Writes under o.output_dir: fig2.11_cross_flow_cd.csv (the spline of both fits on a fine Re
/// grid), fig2.11_table.csv (the tabulated points), fig2.12_samples.csv (the fitting data, a
/// Re,alpha,CN file for `vtolkit aero fit`), fig2.12_surfaces.csv (first-order and both networks
/// on a 61 x 61 grid), fig2.12_rbf_thesis.yaml and fig2.12_rbf_cross_flow.yaml (the networks), and
/// with o.plot fig2.12.png (scripts/plot_aero.py).
ReproduceResult reproduce_fig_2_12(const ReproduceOptions& o);

}  // namespace vtolkit::app
