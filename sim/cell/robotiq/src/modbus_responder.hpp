// Answers one received Modbus request as the 2F-85 does: FC03/FC04 on the status block,
// FC06/FC16 on the command block, for its own slave id only, and silence for anything else
// (the device sends no exception frames). Shared by the RTU and TCP transports; one per
// transport thread, since the libmodbus mapping it replies from is not shared.
#pragma once

#include <cstdint>
#include <functional>

#include <modbus.h>

#include "link_control.hpp"
#include "pushmog/sim/robotiq/gripper_model.hpp"

namespace pushmog::sim::robotiq {

class ModbusResponder {
 public:
  ModbusResponder(GripperModel& model, std::function<SimTime()> clock, LinkControl& control, int slave_id);
  ~ModbusResponder();
  ModbusResponder(const ModbusResponder&) = delete;
  ModbusResponder& operator=(const ModbusResponder&) = delete;

  // `request` and `length` as modbus_receive() gave them. Returns what modbus_reply() returned
  // (-1 with errno when the reply could not be sent), or 0 when the device stays silent.
  int serve(modbus_t* ctx, const std::uint8_t* request, int length);

 private:
  GripperModel& model_;
  std::function<SimTime()> clock_;
  LinkControl& control_;
  int slave_id_;
  modbus_mapping_t* mapping_;
};

}  // namespace pushmog::sim::robotiq
