#include "pushmog/drivers/robotiq/errors.hpp"

#include <modbus.h>

#include <utility>

namespace pushmog::drivers::robotiq {

CommunicationError::CommunicationError(std::string operation, int error_number)
    : GripperError("Robotiq gripper: " + operation + ": " + modbus_strerror(error_number)),
      operation_(std::move(operation)),
      error_number_(error_number) {}

}  // namespace pushmog::drivers::robotiq
