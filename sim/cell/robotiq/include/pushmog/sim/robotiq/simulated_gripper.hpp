// A simulated Robotiq 2F-85 that speaks the device's exact protocol: Modbus RTU on a
// pseudo-terminal it creates (open pty_path() as the serial device, 115200 8N1, slave 9) and
// Modbus TCP on a loopback port (a serial gateway's view), both served by one GripperModel.
// Faults of the device and of its link can be injected while it runs.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "pushmog/sim/robotiq/backend.hpp"
#include "pushmog/sim/robotiq/gripper_model.hpp"

namespace pushmog::sim::robotiq {

class LinkControl;
class PtyTransport;
class TcpTransport;

using SimClock = std::function<SimTime()>;

struct SimulatedGripperOptions {
  GripperModelOptions model{};
  std::shared_ptr<GripperBackend> backend;  // null: nothing between the fingers
  // The device's time; tests may drive it by hand. Default: std::chrono::steady_clock.
  SimClock clock;
  int slave_id = drivers::robotiq::kDefaultSlaveId;
  bool serve_rtu = true;
  bool serve_tcp = true;
  std::uint16_t tcp_port = 0;  // 0: a free port chosen by the system
};

class SimulatedGripper {
 public:
  // Creates the endpoints and starts one thread per transport. Throws std::system_error when
  // an endpoint cannot be made, std::invalid_argument for bad model options.
  explicit SimulatedGripper(SimulatedGripperOptions options = {});
  // stop().
  ~SimulatedGripper();
  SimulatedGripper(const SimulatedGripper&) = delete;
  SimulatedGripper& operator=(const SimulatedGripper&) = delete;

  // The serial device a client opens (empty when RTU is not served).
  const std::string& pty_path() const noexcept { return pty_path_; }
  // 0 when TCP is not served.
  std::uint16_t tcp_port() const noexcept { return tcp_port_; }

  void set_backend(std::shared_ptr<GripperBackend> backend);
  // See GripperModel::inject_fault: any gFLT code; major faults stay latched until a reset.
  void inject_fault(FaultCode code);
  void clear_fault();
  // Over-temperature (0x08) from 85 C, cleared below 80 C.
  void set_temperature(double celsius);
  // false: the device receives nothing and answers nothing (a cut cable, a powered-off unit).
  void set_responding(bool responding);
  // Every answer leaves this much later (a slow gateway, a loaded bus).
  void set_response_delay(std::chrono::milliseconds delay);

  // The device's state now (not sampled at 200 Hz as a master sees it).
  GripperStatus status();
  double opening_m();

  // Rethrows the failure that ended a transport thread, if one did.
  void check_transports() const;
  // Stops both transports; returns within about 0.1 s plus any response delay in progress.
  // Idempotent.
  void stop();

 private:
  SimClock clock_;
  GripperModel model_;
  std::unique_ptr<LinkControl> control_;
  std::unique_ptr<PtyTransport> pty_;
  std::unique_ptr<TcpTransport> tcp_;
  std::string pty_path_;
  std::uint16_t tcp_port_ = 0;
};

}  // namespace pushmog::sim::robotiq
