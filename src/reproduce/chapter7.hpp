// `vtolkit reproduce chapter7`: the Chapter 7 robustness experiment (docs/chapter7.md section
// "Robustness"): full backstepping with dynamic extension against filter-based backstepping and the
// Chapter 6 cascade, under the plant's high-frequency CN error, paired.
#pragma once

#include "reproduce/reproduce.hpp"

namespace vtolkit::app {

ReproductionInfo chapter7_info();
ReproduceResult reproduce_chapter7(const ReproduceOptions& o);

}  // namespace vtolkit::app
