#include "pushmog/drivers/ur/rtde_errors.hpp"

#include <utility>

namespace pushmog::drivers::ur {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& name : names) {
    if (!text.empty()) text += ", ";
    text += name;
  }
  return text;
}

}  // namespace

RtdeFieldsRefused::RtdeFieldsRefused(const std::string& what, std::vector<std::string> fields)
    : RtdeError(what), fields_(std::move(fields)) {}

RtdeFieldNotFound::RtdeFieldNotFound(std::vector<std::string> fields)
    : RtdeFieldsRefused("RTDE: the controller does not know these fields (NOT_FOUND): " + joined(fields),
                        fields) {}

RtdeFieldInUse::RtdeFieldInUse(std::vector<std::string> fields)
    : RtdeFieldsRefused("RTDE: these inputs are controlled by another RTDE client or an enabled fieldbus "
                        "adapter (IN_USE): " +
                            joined(fields) +
                            "; registers 24..47 are reserved for RTDE clients, 0..23 for fieldbus/PLC interfaces",
                        fields) {}

}  // namespace pushmog::drivers::ur
