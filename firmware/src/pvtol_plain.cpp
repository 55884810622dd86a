// PVTOL cascades with the plain virtual control (fw_controllers.hpp).
#include "fw_controller_defs.hpp"

using namespace vtolkit;
using namespace vtolkit::fw;
VTOLKIT_FW_PVTOL_PLAIN(VTOLKIT_FW_DEFINE_PVTOL)
