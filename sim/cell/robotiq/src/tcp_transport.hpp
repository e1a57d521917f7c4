// Modbus TCP on a loopback port, as a serial gateway in front of the gripper would offer it. One
// master at a time; the next connection waits in the backlog until the current one closes.
#pragma once

#include <cstdint>

#include <modbus.h>

#include "link_control.hpp"
#include "modbus_responder.hpp"
#include "transport.hpp"
#include "unique_fd.hpp"

namespace pushmog::sim::robotiq {

class TcpTransport {
 public:
  // port 0: a free port chosen by the system. Throws std::system_error.
  TcpTransport(GripperModel& model, std::function<SimTime()> clock, LinkControl& control, int slave_id,
               std::uint16_t port);
  // The caller has requested the stop through LinkControl; this joins.
  ~TcpTransport();
  TcpTransport(const TcpTransport&) = delete;
  TcpTransport& operator=(const TcpTransport&) = delete;

  std::uint16_t port() const noexcept { return port_; }
  void rethrow_failure() const { thread_.rethrow_failure(); }

 private:
  void run();
  void serve_connection();

  LinkControl& control_;
  UniqueFd listener_;
  std::uint16_t port_ = 0;
  modbus_t* ctx_ = nullptr;
  ModbusResponder responder_;
  TransportThread thread_;
};

}  // namespace pushmog::sim::robotiq
