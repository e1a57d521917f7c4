// The RTDE field catalogue: the names a controller serves and their real type names (the
// guide's tables, as UR's own clients list them), so that a client can check a recipe before
// sending it and a simulator answers exactly what a controller would. Outputs include the
// read-back of the input registers; inputs are what a client may write.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "pushmog/drivers/ur/rtde_types.hpp"

namespace pushmog::drivers::ur {

struct RtdeFieldSpec {
  std::string name;
  RtdeType type;
};

// Integer and double registers 0..47: 0..23 belong to fieldbus/PLC interfaces, 24..47 (from
// 3.9 / 5.3 on) to RTDE clients. The project uses the upper range (ur_rtde's
// FLAG_UPPER_RANGE_REGISTERS).
inline constexpr std::size_t kRtdeRegisterCount = 48;
inline constexpr std::size_t kRtdeUpperRangeOffset = 24;

std::span<const RtdeFieldSpec> rtde_output_fields();
std::span<const RtdeFieldSpec> rtde_input_fields();
std::optional<RtdeType> rtde_output_field_type(std::string_view name);
std::optional<RtdeType> rtde_input_field_type(std::string_view name);

// "input_int_register_24" and so on; std::invalid_argument for an index beyond 47.
std::string input_int_register(std::size_t index);
std::string input_double_register(std::size_t index);
std::string output_int_register(std::size_t index);
std::string output_double_register(std::size_t index);

}  // namespace pushmog::drivers::ur
