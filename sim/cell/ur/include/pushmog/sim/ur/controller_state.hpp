// The simulated UR controller's state, shared by everything that plays a part of the
// controller: the RTDE server reads it for every output package and writes the inputs clients
// send; the emulated control script, the kinematic arm and fault injection read and write the
// rest. One lock guards the whole image, so a reader never sees half of an update and a
// read-modify-write through update() is atomic against every other writer.
#pragma once

#include <array>
#include <bitset>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>

#include "pushmog/drivers/ur/rtde_fields.hpp"
#include "pushmog/drivers/ur/rtde_robot_status.hpp"
#include "pushmog/drivers/ur/rtde_types.hpp"

namespace pushmog::sim::ur {

using drivers::ur::kRtdeRegisterCount;
using drivers::ur::RobotMode;
using drivers::ur::RuntimeState;
using drivers::ur::SafetyMode;
using drivers::ur::Vector6d;

// One direction's general-purpose registers: RTDE's input_* (written by clients, read by the
// program) or output_* (written by the program, read by clients).
struct RegisterImage {
  std::array<std::int32_t, kRtdeRegisterCount> int_registers{};
  std::array<double, kRtdeRegisterCount> double_registers{};
  // Bits 0..63 travel as the two UINT32 words *_bit_registers0_to_31 / 32_to_63, bits
  // 64..127 one by one as *_bit_register_N.
  std::bitset<128> bits;
};

// The non-register inputs as clients last wrote them. A mask says which outputs a package
// sets; the controller applies them to the physical outputs (see actual_digital_output_bits).
struct StandardInputs {
  std::uint32_t speed_slider_mask = 0;
  double speed_slider_fraction = 0.0;
  std::uint8_t standard_digital_output_mask = 0;
  std::uint8_t standard_digital_output = 0;
  std::uint8_t configurable_digital_output_mask = 0;
  std::uint8_t configurable_digital_output = 0;
  std::uint8_t tool_digital_output_mask = 0;
  std::uint8_t tool_digital_output = 0;
  std::uint8_t standard_analog_output_mask = 0;
  std::uint8_t standard_analog_output_type = 0;
  double standard_analog_output_0 = 0.0;
  double standard_analog_output_1 = 0.0;
  Vector6d external_force_torque{};
};

struct ControllerSnapshot {
  // Seconds since the controller started; snapshot() fills it, a written value is ignored.
  double timestamp = 0.0;

  RobotMode robot_mode = RobotMode::Running;
  SafetyMode safety_mode = SafetyMode::Normal;
  SafetyMode safety_status = SafetyMode::Normal;
  std::uint32_t safety_status_bits = drivers::ur::safety_status_bits::kNormalMode;
  std::uint32_t robot_status_bits = drivers::ur::robot_status_bits::kPowerOn;
  RuntimeState runtime_state = RuntimeState::Stopped;

  // Joints [rad, rad/s, rad/s^2]; TCP poses x, y, z [m] and a rotation vector [rad].
  Vector6d target_q{};
  Vector6d actual_q{};
  Vector6d target_qd{};
  Vector6d actual_qd{};
  Vector6d target_qdd{};
  Vector6d target_tcp_pose{};
  Vector6d actual_tcp_pose{};
  Vector6d target_tcp_speed{};
  Vector6d actual_tcp_speed{};
  Vector6d actual_tcp_force{};
  double speed_scaling = 1.0;
  double target_speed_fraction = 1.0;
  std::uint32_t script_control_line = 0;

  std::uint64_t actual_digital_input_bits = 0;
  std::uint64_t actual_digital_output_bits = 0;
  std::array<double, 2> standard_analog_outputs{};
  StandardInputs standard_inputs;

  RegisterImage input_registers;
  RegisterImage output_registers;

  // Input packages applied, and per integer input register the packages that carried it: a
  // control script's rtde_set_watchdog watches arrivals, not changes of value.
  std::uint64_t input_packages = 0;
  std::array<std::uint64_t, kRtdeRegisterCount> input_int_register_writes{};
};

class ControllerState {
 public:
  using Clock = std::chrono::steady_clock;

  explicit ControllerState(ControllerSnapshot initial = {});

  ControllerSnapshot snapshot() const;

  // Runs `change` under the lock and wakes wait_for_update(). `change` must not call back into
  // this object.
  void update(const std::function<void(ControllerSnapshot&)>& change);

  // Updates so far.
  std::uint64_t generation() const;

  // The generation once it is beyond `after`, or nothing when the timeout passes first.
  std::optional<std::uint64_t> wait_for_update(std::uint64_t after, std::chrono::milliseconds timeout) const;

 private:
  const Clock::time_point started_;
  mutable std::mutex mutex_;
  mutable std::condition_variable updated_;
  ControllerSnapshot state_;
  std::uint64_t generation_ = 0;
};

}  // namespace pushmog::sim::ur
