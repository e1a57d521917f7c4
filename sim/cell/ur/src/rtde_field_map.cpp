#include "rtde_field_map.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "pushmog/drivers/ur/rtde_fields.hpp"
#include "rtde_field_index.hpp"

namespace pushmog::sim::ur {
namespace {

using drivers::ur::RtdeType;
using drivers::ur::RtdeValue;
using drivers::ur::Vector3d;
using drivers::ur::Vector6Int32;

// The field's value when the simulation has nothing better: nominal supply voltages and warm
// joints, so that a dashboard reading them sees a healthy robot; zero otherwise.
RtdeValue nominal(const drivers::ur::RtdeFieldSpec& field) {
  constexpr double kSupply = 48.0;
  constexpr double kWarm = 30.0;
  constexpr std::int32_t kJointRunning = 253;
  if (field.name == "actual_main_voltage" || field.name == "actual_robot_voltage") return kSupply;
  if (field.name == "actual_joint_voltage") return Vector6d{kSupply, kSupply, kSupply, kSupply, kSupply, kSupply};
  if (field.name == "joint_temperatures") return Vector6d{kWarm, kWarm, kWarm, kWarm, kWarm, kWarm};
  if (field.name == "tool_temperature") return kWarm;
  if (field.name == "joint_mode")
    return Vector6Int32{kJointRunning, kJointRunning, kJointRunning, kJointRunning, kJointRunning, kJointRunning};
  switch (field.type) {
    case RtdeType::Bool: return false;
    case RtdeType::Uint8: return std::uint8_t{0};
    case RtdeType::Uint32: return std::uint32_t{0};
    case RtdeType::Uint64: return std::uint64_t{0};
    case RtdeType::Int32: return std::int32_t{0};
    case RtdeType::Double: return 0.0;
    case RtdeType::Vector3d: return Vector3d{};
    case RtdeType::Vector6d: return Vector6d{};
    case RtdeType::Vector6Int32: return Vector6Int32{};
    case RtdeType::Vector6Uint32: return drivers::ur::Vector6Uint32{};
  }
  return 0.0;
}

std::uint32_t word(const std::bitset<128>& bits, std::size_t first) {
  std::uint32_t value = 0;
  for (std::size_t i = 0; i < 32; ++i)
    if (bits[first + i]) value |= 1u << i;
  return value;
}

void set_word(std::bitset<128>& bits, std::size_t first, std::uint32_t value) {
  for (std::size_t i = 0; i < 32; ++i) bits[first + i] = ((value >> i) & 1u) != 0;
}

// The registers of one direction, served as outputs (both directions read back).
std::optional<OutputReader> register_reader(std::string_view name, std::string_view direction,
                                            RegisterImage ControllerSnapshot::*image) {
  const std::string d(direction);
  if (name == d + "_bit_registers0_to_31")
    return [image](const ControllerSnapshot& s) -> RtdeValue { return word((s.*image).bits, 0); };
  if (name == d + "_bit_registers32_to_63")
    return [image](const ControllerSnapshot& s) -> RtdeValue { return word((s.*image).bits, 32); };
  if (const auto i = rtde_field_index(name, d + "_bit_register_"))
    return [image, i = *i](const ControllerSnapshot& s) -> RtdeValue { return bool((s.*image).bits[i]); };
  if (const auto i = rtde_field_index(name, d + "_int_register_"))
    return [image, i = *i](const ControllerSnapshot& s) -> RtdeValue { return (s.*image).int_registers[i]; };
  if (const auto i = rtde_field_index(name, d + "_double_register_"))
    return [image, i = *i](const ControllerSnapshot& s) -> RtdeValue { return (s.*image).double_registers[i]; };
  return std::nullopt;
}

template <class T>
OutputReader member(T ControllerSnapshot::*field) {
  return [field](const ControllerSnapshot& s) -> RtdeValue { return s.*field; };
}

std::optional<OutputReader> modelled_output(std::string_view name) {
  using S = ControllerSnapshot;
  static const std::unordered_map<std::string_view, OutputReader> readers{
      {"timestamp", member(&S::timestamp)},
      {"target_q", member(&S::target_q)},
      {"actual_q", member(&S::actual_q)},
      {"target_qd", member(&S::target_qd)},
      {"actual_qd", member(&S::actual_qd)},
      {"target_qdd", member(&S::target_qdd)},
      {"target_TCP_pose", member(&S::target_tcp_pose)},
      {"actual_TCP_pose", member(&S::actual_tcp_pose)},
      {"target_TCP_speed", member(&S::target_tcp_speed)},
      {"actual_TCP_speed", member(&S::actual_tcp_speed)},
      {"actual_TCP_force", member(&S::actual_tcp_force)},
      {"speed_scaling", member(&S::speed_scaling)},
      {"target_speed_fraction", member(&S::target_speed_fraction)},
      {"script_control_line", member(&S::script_control_line)},
      {"actual_digital_input_bits", member(&S::actual_digital_input_bits)},
      {"actual_digital_output_bits", member(&S::actual_digital_output_bits)},
      {"robot_status_bits", member(&S::robot_status_bits)},
      {"safety_status_bits", member(&S::safety_status_bits)},
      {"robot_mode", [](const S& s) -> RtdeValue { return static_cast<std::int32_t>(s.robot_mode); }},
      {"safety_mode", [](const S& s) -> RtdeValue { return static_cast<std::int32_t>(s.safety_mode); }},
      {"safety_status", [](const S& s) -> RtdeValue { return static_cast<std::int32_t>(s.safety_status); }},
      {"runtime_state", [](const S& s) -> RtdeValue { return static_cast<std::uint32_t>(s.runtime_state); }},
      {"standard_analog_output0", [](const S& s) -> RtdeValue { return s.standard_analog_outputs[0]; }},
      {"standard_analog_output1", [](const S& s) -> RtdeValue { return s.standard_analog_outputs[1]; }},
  };
  if (const auto found = readers.find(name); found != readers.end()) return found->second;
  if (auto reader = register_reader(name, "output", &S::output_registers)) return reader;
  return register_reader(name, "input", &S::input_registers);
}

template <class T>
const T& as(const RtdeValue& value) {
  // The server unpacks every input package with the catalogue's types, which are the ones
  // these writers are made for.
  return std::get<T>(value);
}

template <class T>
InputWriter standard(T StandardInputs::*field) {
  return [field](ControllerSnapshot& s, const RtdeValue& v) { s.standard_inputs.*field = as<T>(v); };
}

std::optional<InputWriter> make_input_writer(std::string_view name) {
  using I = StandardInputs;
  static const std::unordered_map<std::string_view, InputWriter> writers{
      {"speed_slider_mask", standard(&I::speed_slider_mask)},
      {"speed_slider_fraction", standard(&I::speed_slider_fraction)},
      {"standard_digital_output_mask", standard(&I::standard_digital_output_mask)},
      {"standard_digital_output", standard(&I::standard_digital_output)},
      {"configurable_digital_output_mask", standard(&I::configurable_digital_output_mask)},
      {"configurable_digital_output", standard(&I::configurable_digital_output)},
      {"tool_digital_output_mask", standard(&I::tool_digital_output_mask)},
      {"tool_digital_output", standard(&I::tool_digital_output)},
      {"standard_analog_output_mask", standard(&I::standard_analog_output_mask)},
      {"standard_analog_output_type", standard(&I::standard_analog_output_type)},
      {"standard_analog_output_0", standard(&I::standard_analog_output_0)},
      {"standard_analog_output_1", standard(&I::standard_analog_output_1)},
      {"external_force_torque", standard(&I::external_force_torque)},
      {"input_bit_registers0_to_31",
       [](ControllerSnapshot& s, const RtdeValue& v) { set_word(s.input_registers.bits, 0, as<std::uint32_t>(v)); }},
      {"input_bit_registers32_to_63",
       [](ControllerSnapshot& s, const RtdeValue& v) { set_word(s.input_registers.bits, 32, as<std::uint32_t>(v)); }},
  };
  if (const auto found = writers.find(name); found != writers.end()) return found->second;
  if (const auto i = rtde_field_index(name, "input_bit_register_"))
    return [i = *i](ControllerSnapshot& s, const RtdeValue& v) { s.input_registers.bits[i] = as<bool>(v); };
  if (const auto i = rtde_field_index(name, "input_int_register_"))
    return [i = *i](ControllerSnapshot& s, const RtdeValue& v) {
      s.input_registers.int_registers[i] = as<std::int32_t>(v);
      ++s.input_int_register_writes[i];
    };
  if (const auto i = rtde_field_index(name, "input_double_register_"))
    return [i = *i](ControllerSnapshot& s, const RtdeValue& v) {
      s.input_registers.double_registers[i] = as<double>(v);
    };
  return std::nullopt;
}

// Built once from the catalogue, so that exactly its names are served, with its types.
template <class Value, class Make>
std::unordered_map<std::string, Value> table(std::span<const drivers::ur::RtdeFieldSpec> fields, Make make) {
  std::unordered_map<std::string, Value> entries;
  for (const auto& field : fields) entries.emplace(field.name, make(field));
  return entries;
}

void apply_masked(std::uint64_t& bits, std::size_t first, std::size_t count, std::uint8_t mask, std::uint8_t value) {
  for (std::size_t i = 0; i < count; ++i) {
    if (((mask >> i) & 1u) == 0) continue;
    const std::uint64_t bit = std::uint64_t{1} << (first + i);
    bits = ((value >> i) & 1u) != 0 ? bits | bit : bits & ~bit;
  }
}

}  // namespace

const OutputReader* rtde_output_reader(std::string_view name) {
  static const auto readers = table<OutputReader>(drivers::ur::rtde_output_fields(), [](const auto& field) {
    if (auto reader = modelled_output(field.name)) return *reader;
    return OutputReader([value = nominal(field)](const ControllerSnapshot&) { return value; });
  });
  const auto found = readers.find(std::string(name));
  return found == readers.end() ? nullptr : &found->second;
}

const InputWriter* rtde_input_writer(std::string_view name) {
  static const auto writers = table<InputWriter>(drivers::ur::rtde_input_fields(), [](const auto& field) {
    if (auto writer = make_input_writer(field.name)) return *writer;
    throw std::logic_error("simulated RTDE controller: no writer for the input field " + field.name);
  });
  const auto found = writers.find(std::string(name));
  return found == writers.end() ? nullptr : &found->second;
}

void apply_standard_inputs(ControllerSnapshot& state) {
  const auto& in = state.standard_inputs;
  if ((in.speed_slider_mask & 1u) != 0) state.target_speed_fraction = std::clamp(in.speed_slider_fraction, 0.0, 1.0);
  apply_masked(state.actual_digital_output_bits, 0, 8, in.standard_digital_output_mask, in.standard_digital_output);
  apply_masked(state.actual_digital_output_bits, 8, 8, in.configurable_digital_output_mask,
               in.configurable_digital_output);
  apply_masked(state.actual_digital_output_bits, 16, 2, in.tool_digital_output_mask, in.tool_digital_output);
  if ((in.standard_analog_output_mask & 1u) != 0) state.standard_analog_outputs[0] = in.standard_analog_output_0;
  if ((in.standard_analog_output_mask & 2u) != 0) state.standard_analog_outputs[1] = in.standard_analog_output_1;
}

}  // namespace pushmog::sim::ur
