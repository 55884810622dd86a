// PVTOL cascades with the saturated virtual control (fw_controllers.hpp).
#include "fw_controller_defs.hpp"

using namespace vtolkit;
using namespace vtolkit::fw;
VTOLKIT_FW_PVTOL_SATURATED(VTOLKIT_FW_DEFINE_PVTOL)
