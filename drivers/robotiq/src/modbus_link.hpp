// The client's Modbus transport: one libmodbus context (RTU or TCP), request pacing, and the
// translation of libmodbus failures into typed errors. Private to the driver.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include <modbus.h>

#include "pushmog/drivers/robotiq/gripper.hpp"

namespace pushmog::drivers::robotiq {

class ModbusLink {
 public:
  ModbusLink(const GripperLink& link, int slave_id, std::chrono::milliseconds response_timeout,
             std::chrono::milliseconds request_interval);
  ~ModbusLink();
  ModbusLink(const ModbusLink&) = delete;
  ModbusLink& operator=(const ModbusLink&) = delete;

  // FC16.
  void write_registers(std::uint16_t address, std::span<const std::uint16_t> words);
  // FC04 or FC03.
  void read_registers(StatusFunction function, std::uint16_t address, std::span<std::uint16_t> words);

 private:
  void before_request();
  [[noreturn]] void fail(const std::string& operation, int error_number);

  modbus_t* ctx_ = nullptr;
  std::string peer_;
  std::chrono::milliseconds request_interval_;
  std::optional<std::chrono::steady_clock::time_point> last_request_;
  bool flush_pending_ = false;
};

}  // namespace pushmog::drivers::robotiq
