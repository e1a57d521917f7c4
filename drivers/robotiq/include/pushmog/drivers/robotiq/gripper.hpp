// RobotiqGripper: a Robotiq 2F-85 (or 2F-140, Hand-E: same registers) over Modbus RTU on a serial
// device, or over Modbus TCP through a gateway, with libmodbus.
//
// The shape follows ur_rtde's RobotiqGripper and the ROS drivers: activate(), an asynchronous
// move plus wait_for_motion() reporting object detection, blocking open()/close(), status().
// Every request waits at most the response timeout, every wait has its own timeout, and
// requests are spaced by at least the request interval (the manual's 200 Hz limit).
//
// One owner thread: the class is not safe for concurrent calls. Destruction only closes the
// link; it does not move the fingers, so a gripped object stays gripped.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "pushmog/drivers/robotiq/calibration.hpp"
#include "pushmog/drivers/robotiq/errors.hpp"
#include "pushmog/drivers/robotiq/registers.hpp"

namespace pushmog::drivers::robotiq {

class ModbusLink;

// The manual's link settings by default (8N1 at 115200 bit/s).
struct SerialLink {
  std::string device;
  int baud = 115200;
  char parity = 'N';
  int data_bits = 8;
  int stop_bits = 1;
};

// A Modbus TCP gateway in front of the gripper's RS-485 (the slave id travels as the unit id).
struct TcpLink {
  std::string host;
  int port = 502;
};

using GripperLink = std::variant<SerialLink, TcpLink>;

// Newer manuals read the status with FC04 (input registers), ros-industrial and older manuals
// with FC03 (holding registers); a 2F-85 answers both.
enum class StatusFunction : std::uint8_t { read_input_registers, read_holding_registers };

struct GripperOptions {
  int slave_id = kDefaultSlaveId;
  StatusFunction status_function = StatusFunction::read_input_registers;
  std::chrono::milliseconds response_timeout{200};
  // Start-to-start spacing of requests; below 5 ms the gripper may drop requests.
  std::chrono::milliseconds request_interval{5};
  // How often a wait polls the status.
  std::chrono::milliseconds poll_interval{10};
  OpeningCalibration calibration{};
};

// How a motion ended (gOBJ once the gripper has taken the command).
enum class MotionResult : std::uint8_t {
  reached,                 // at the requested position, nothing in the way (gOBJ 3)
  object_while_closing,    // stopped on an object between the fingers (gOBJ 2)
  object_while_opening,    // stopped on an object around the fingers (gOBJ 1)
};

struct MotionOutcome {
  MotionResult result = MotionResult::reached;
  GripperStatus status;
  double opening_m = 0.0;  // gPO through the calibration

  bool object_detected() const noexcept { return result != MotionResult::reached; }
};

// A wait ran out without the gripper reporting a fault: activation that never completes, a
// motion that never ends. Carries what was awaited and the last status read.
class WaitTimeout : public GripperError {
 public:
  WaitTimeout(std::string awaited, std::chrono::milliseconds timeout, const GripperStatus& last_status);

  const std::string& awaited() const noexcept { return awaited_; }
  const GripperStatus& last_status() const noexcept { return last_status_; }

 private:
  std::string awaited_;
  GripperStatus last_status_;
};

class RobotiqGripper {
 public:
  // Opens the link (throws CommunicationError naming the device or host). Sends nothing.
  explicit RobotiqGripper(GripperLink link, GripperOptions options = {});
  ~RobotiqGripper();
  // A moved-from gripper may only be destroyed or assigned to.
  RobotiqGripper(RobotiqGripper&&) noexcept;
  RobotiqGripper& operator=(RobotiqGripper&&) noexcept;
  RobotiqGripper(const RobotiqGripper&) = delete;
  RobotiqGripper& operator=(const RobotiqGripper&) = delete;

  // Reset (rACT 0, which also clears faults), wait for the reset to show, then rACT 1 and wait
  // for gSTA 3. The fingers move during activation. Throws GripperFault when the gripper reports
  // a fault, WaitTimeout when activation does not complete in time.
  void activate(std::chrono::milliseconds timeout = std::chrono::seconds(5));

  // Start a motion and return at once; wait_for_motion() tells how it ended. Speed and force are
  // the register values (0 slowest/weakest .. 255).
  void move_to_position(std::uint8_t position, std::uint8_t speed = 255, std::uint8_t force = 255);
  // The same with the opening in metres through the calibration (std::invalid_argument outside
  // the calibrated stroke).
  void move_to_opening(double opening_m, std::uint8_t speed = 255, std::uint8_t force = 255);

  // Wait until the gripper has taken the last move (gPR echoes rPR) and stopped (gOBJ != 0).
  // A fault ends the wait with GripperFault, except "action delayed" (0x05), which the gripper
  // resolves itself once activation completes; a fault still shown when time runs out is
  // raised instead of WaitTimeout. std::logic_error if no move was requested.
  MotionOutcome wait_for_motion(std::chrono::milliseconds timeout = std::chrono::seconds(5));

  // Blocking full open (rPR 0) and full close (rPR 255).
  MotionOutcome open(std::uint8_t speed = 255, std::uint8_t force = 255,
                     std::chrono::milliseconds timeout = std::chrono::seconds(5));
  MotionOutcome close(std::uint8_t speed = 255, std::uint8_t force = 255,
                      std::chrono::milliseconds timeout = std::chrono::seconds(5));

  // Emergency release (rATR): the fingers move slowly to the end of their travel in the given
  // direction, ignoring objects, until the gripper reports "automatic release completed"
  // (0x0F). The gripper then needs activate().
  void automatic_release(ReleaseDirection direction, std::chrono::milliseconds timeout = std::chrono::seconds(10));

  // One read of the three status words. Faults are reported in the status, not raised.
  GripperStatus status();
  bool object_detected();
  // gPO through the calibration.
  double opening();

  const OpeningCalibration& calibration() const noexcept { return options_.calibration; }

 private:
  GripperState read_state();
  void write_command(const GripperCommand& command);
  GripperState wait_for_state(bool (*done)(const GripperState&), std::chrono::steady_clock::time_point deadline,
                              const char* awaited, std::chrono::milliseconds timeout);
  [[noreturn]] void fail_wait(const char* awaited, std::chrono::milliseconds timeout);

  GripperOptions options_;
  std::unique_ptr<ModbusLink> link_;
  std::optional<GripperCommand> last_move_;
};

}  // namespace pushmog::drivers::robotiq
