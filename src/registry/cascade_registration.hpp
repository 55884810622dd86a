// The PVTOL cascade of a scenario with every stage chosen at run time (AnyVirtualControl,
// AnyThrustLaw): the object tests and benchmarks use when they need one type for every virtual
// control. The registry's runner dispatches the virtual control statically instead
// (cascade_registration.cpp); both are built from the same parameters.
#pragma once

#include "scenario/scenario.hpp"
#include "vtolkit/control/any_thrust_law.hpp"
#include "vtolkit/control/any_virtual_control.hpp"
#include "vtolkit/control/cascade_controller.hpp"

namespace vtolkit::app {

using PvtolCascade = CascadeController<double, AnyVirtualControl<double>, AnyThrustLaw<double>>;

/// The PVTOL cascade of a scenario (controller.type cascade on model.type pvtol).
PvtolCascade make_pvtol_cascade(const Scenario& s);

}  // namespace vtolkit::app
