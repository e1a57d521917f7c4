// The Robotiq driver's error hierarchy for transport failures. Gripper-reported faults are in
// faults.hpp (GripperFault) and timeouts of waits in gripper.hpp (WaitTimeout); all derive from
// GripperError so that a caller can catch the gripper as a whole.
#pragma once

#include <stdexcept>
#include <string>

namespace pushmog::drivers::robotiq {

class GripperError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A Modbus request failed: the link could not be opened, a frame was refused or garbled, or the
// gripper did not answer. Carries libmodbus's errno and its text.
class CommunicationError : public GripperError {
 public:
  CommunicationError(std::string operation, int error_number);

  const std::string& operation() const noexcept { return operation_; }
  int error_number() const noexcept { return error_number_; }

 private:
  std::string operation_;
  int error_number_;
};

// The gripper did not answer within the response timeout (libmodbus ETIMEDOUT): unplugged,
// unpowered, wrong slave id or baud rate, or a device that stopped answering.
class ResponseTimeout : public CommunicationError {
 public:
  using CommunicationError::CommunicationError;
};

}  // namespace pushmog::drivers::robotiq
