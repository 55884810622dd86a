// 6DOF cascades with the sphere attitude error (fw_controllers.hpp).
#include "fw_controller_defs.hpp"

using namespace vtolkit;
using namespace vtolkit::fw;
VTOLKIT_FW_CASCADE6(VTOLKIT_FW_DEFINE_CASCADE6)
