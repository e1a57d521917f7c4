// Modbus RTU on a pseudo-terminal the simulator creates itself (no socat): the master side is
// the gripper's end of the RS-485 line, the slave side (path()) is what a client opens.
#pragma once

#include <string>

#include <modbus.h>

#include "link_control.hpp"
#include "modbus_responder.hpp"
#include "transport.hpp"
#include "unique_fd.hpp"

namespace pushmog::sim::robotiq {

class PtyTransport {
 public:
  // Throws std::system_error when the pseudo-terminal or the libmodbus context cannot be made.
  PtyTransport(GripperModel& model, std::function<SimTime()> clock, LinkControl& control, int slave_id);
  // The caller has requested the stop through LinkControl; this joins.
  ~PtyTransport();
  PtyTransport(const PtyTransport&) = delete;
  PtyTransport& operator=(const PtyTransport&) = delete;

  const std::string& path() const noexcept { return path_; }
  void rethrow_failure() const { thread_.rethrow_failure(); }

 private:
  void run();

  LinkControl& control_;
  UniqueFd master_;
  UniqueFd held_slave_;
  std::string path_;
  modbus_t* ctx_ = nullptr;
  ModbusResponder responder_;
  TransportThread thread_;
};

}  // namespace pushmog::sim::robotiq
