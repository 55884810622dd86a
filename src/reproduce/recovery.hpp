// `vtolkit reproduce recovery`: the global-recovery benchmark (docs/recovery.md). Not a thesis
// figure: every controller of the registry that fits a plant, from starts over the whole attitude
// sphere (circle for the PVTOL) with high body rates, measured by the plant's recovery metrics.
#pragma once

#include "reproduce/reproduce.hpp"

namespace vtolkit::app {

ReproductionInfo recovery_info();
ReproduceResult reproduce_recovery(const ReproduceOptions& o);

}  // namespace vtolkit::app
