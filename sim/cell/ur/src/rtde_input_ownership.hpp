// Which connection controls which input field. The guide's rule: only one RTDE client may
// control a field at a time; a different connection asking for it gets IN_USE, and so does
// everyone for the registers 0..23 and the standard outputs while a fieldbus adapter
// (EtherNet/IP, PROFINET, Modbus unit) is enabled. A connection may name its own fields in as
// many recipes as it likes (ur_rtde puts input_int_register_0 in twenty).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace pushmog::sim::ur {

bool rtde_fieldbus_owns(std::string_view input_field);

class RtdeInputOwnership {
 public:
  // Per name, whether `session` may not have it.
  std::vector<bool> in_use(std::span<const std::string> names, std::uint64_t session, bool fieldbus_enabled) const;
  void claim(std::span<const std::string> names, std::uint64_t session);
  void release(std::uint64_t session);

 private:
  std::unordered_map<std::string, std::uint64_t> owners_;
};

}  // namespace pushmog::sim::ur
