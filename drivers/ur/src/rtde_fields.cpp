#include "pushmog/drivers/ur/rtde_fields.hpp"

#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace pushmog::drivers::ur {
namespace {

using T = RtdeType;

void add_range(std::vector<RtdeFieldSpec>& fields, std::string_view prefix, std::size_t first, std::size_t last,
               RtdeType type) {
  for (std::size_t i = first; i <= last; ++i) fields.push_back({std::string(prefix) + std::to_string(i), type});
}

// The single bits 0..63 are served only as the two UINT32 words; the guide lists single BOOL
// bit registers for 64..127.
void add_register_image(std::vector<RtdeFieldSpec>& fields, std::string_view direction) {
  const std::string d(direction);
  fields.push_back({d + "_bit_registers0_to_31", T::Uint32});
  fields.push_back({d + "_bit_registers32_to_63", T::Uint32});
  add_range(fields, d + "_bit_register_", 64, 127, T::Bool);
  add_range(fields, d + "_int_register_", 0, kRtdeRegisterCount - 1, T::Int32);
  add_range(fields, d + "_double_register_", 0, kRtdeRegisterCount - 1, T::Double);
}

std::vector<RtdeFieldSpec> make_outputs() {
  std::vector<RtdeFieldSpec> fields{
      {"timestamp", T::Double},
      {"target_q", T::Vector6d},
      {"target_qd", T::Vector6d},
      {"target_qdd", T::Vector6d},
      {"target_current", T::Vector6d},
      {"target_moment", T::Vector6d},
      {"actual_q", T::Vector6d},
      {"actual_qd", T::Vector6d},
      {"actual_current", T::Vector6d},
      {"actual_current_window", T::Vector6d},
      {"joint_control_output", T::Vector6d},
      {"actual_TCP_pose", T::Vector6d},
      {"actual_TCP_speed", T::Vector6d},
      {"actual_TCP_force", T::Vector6d},
      {"target_TCP_pose", T::Vector6d},
      {"target_TCP_speed", T::Vector6d},
      {"actual_digital_input_bits", T::Uint64},
      {"joint_temperatures", T::Vector6d},
      {"actual_execution_time", T::Double},
      {"robot_mode", T::Int32},
      {"joint_mode", T::Vector6Int32},
      {"safety_mode", T::Int32},
      {"safety_status", T::Int32},
      {"actual_tool_accelerometer", T::Vector3d},
      {"speed_scaling", T::Double},
      {"target_speed_fraction", T::Double},
      {"actual_momentum", T::Double},
      {"actual_main_voltage", T::Double},
      {"actual_robot_voltage", T::Double},
      {"actual_robot_current", T::Double},
      {"actual_joint_voltage", T::Vector6d},
      {"actual_digital_output_bits", T::Uint64},
      {"runtime_state", T::Uint32},
      {"elbow_position", T::Vector3d},
      {"elbow_velocity", T::Vector3d},
      {"robot_status_bits", T::Uint32},
      {"safety_status_bits", T::Uint32},
      {"analog_io_types", T::Uint32},
      {"standard_analog_input0", T::Double},
      {"standard_analog_input1", T::Double},
      {"standard_analog_output0", T::Double},
      {"standard_analog_output1", T::Double},
      {"io_current", T::Double},
      {"euromap67_input_bits", T::Uint32},
      {"euromap67_output_bits", T::Uint32},
      {"euromap67_24V_voltage", T::Double},
      {"euromap67_24V_current", T::Double},
      {"tool_mode", T::Uint32},
      {"tool_analog_input_types", T::Uint32},
      {"tool_analog_input0", T::Double},
      {"tool_analog_input1", T::Double},
      {"tool_output_voltage", T::Int32},
      {"tool_output_current", T::Double},
      {"tool_temperature", T::Double},
      {"tcp_force_scalar", T::Double},
      {"tool_output_mode", T::Uint8},
      {"tool_digital_output0_mode", T::Uint8},
      {"tool_digital_output1_mode", T::Uint8},
      {"payload", T::Double},
      {"payload_cog", T::Vector3d},
      {"payload_inertia", T::Vector6d},
      {"script_control_line", T::Uint32},
      {"ft_raw_wrench", T::Vector6d},
      {"joint_position_deviation_ratio", T::Double},
      {"collision_detection_ratio", T::Double},
      {"tcp_offset", T::Vector6d},
  };
  add_register_image(fields, "output");
  add_register_image(fields, "input");
  return fields;
}

std::vector<RtdeFieldSpec> make_inputs() {
  std::vector<RtdeFieldSpec> fields{
      {"speed_slider_mask", T::Uint32},
      {"speed_slider_fraction", T::Double},
      {"standard_digital_output_mask", T::Uint8},
      {"standard_digital_output", T::Uint8},
      {"configurable_digital_output_mask", T::Uint8},
      {"configurable_digital_output", T::Uint8},
      {"tool_digital_output_mask", T::Uint8},
      {"tool_digital_output", T::Uint8},
      {"standard_analog_output_mask", T::Uint8},
      {"standard_analog_output_type", T::Uint8},
      {"standard_analog_output_0", T::Double},
      {"standard_analog_output_1", T::Double},
      {"external_force_torque", T::Vector6d},
  };
  add_register_image(fields, "input");
  return fields;
}

struct Catalogue {
  std::vector<RtdeFieldSpec> fields;
  std::unordered_map<std::string_view, RtdeType> index;

  explicit Catalogue(std::vector<RtdeFieldSpec> all) : fields(std::move(all)) {
    for (const auto& field : fields) index.emplace(field.name, field.type);
  }

  std::optional<RtdeType> find(std::string_view name) const {
    const auto found = index.find(name);
    if (found == index.end()) return std::nullopt;
    return found->second;
  }
};

const Catalogue& outputs() {
  static const Catalogue catalogue(make_outputs());
  return catalogue;
}

const Catalogue& inputs() {
  static const Catalogue catalogue(make_inputs());
  return catalogue;
}

std::string register_name(std::string_view prefix, std::size_t index) {
  if (index >= kRtdeRegisterCount)
    throw std::invalid_argument("RTDE register index " + std::to_string(index) + " is beyond 0.." +
                                std::to_string(kRtdeRegisterCount - 1));
  return std::string(prefix) + std::to_string(index);
}

}  // namespace

std::span<const RtdeFieldSpec> rtde_output_fields() { return outputs().fields; }
std::span<const RtdeFieldSpec> rtde_input_fields() { return inputs().fields; }
std::optional<RtdeType> rtde_output_field_type(std::string_view name) { return outputs().find(name); }
std::optional<RtdeType> rtde_input_field_type(std::string_view name) { return inputs().find(name); }

std::string input_int_register(std::size_t index) { return register_name("input_int_register_", index); }
std::string input_double_register(std::size_t index) { return register_name("input_double_register_", index); }
std::string output_int_register(std::size_t index) { return register_name("output_int_register_", index); }
std::string output_double_register(std::size_t index) { return register_name("output_double_register_", index); }

}  // namespace pushmog::drivers::ur
