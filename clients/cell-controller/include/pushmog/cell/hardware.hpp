// The real devices behind the run's interfaces: the UR5 through drivers/ur's UrArm, the Robotiq
// gripper through drivers/robotiq, the camera through drivers/camera, the planning service
// through clients/cpp, and local perception for the object map and the final count. Each maps
// its driver's typed errors onto CellFault kinds. The simulated cell is driven by the very same
// adapters: it speaks the hardware's protocols.
#pragma once

#include <memory>

#include "pushmog/cell/cell_config.hpp"
#include "pushmog/cell/cell_devices.hpp"

namespace pushmog::cell {

// Connects RTDE and the Dashboard and starts the control program (CellFault on failure). The
// arm may only be used from the thread that made it.
std::unique_ptr<Arm> make_ur_arm(const CellConfig& config);
// Opens the link; activate() activates.
std::unique_ptr<Gripper> make_robotiq_gripper(const CellConfig& config);
std::unique_ptr<Camera> make_camera(const CellConfig& config);
std::unique_ptr<Planner> make_service_planner(const CellConfig& config);
std::unique_ptr<TableCounter> make_local_counter(const CellConfig& config);

}  // namespace pushmog::cell
