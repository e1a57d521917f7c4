// RFC 6901 JSON pointers, as every problem names its field: "~" and "/" inside a key are
// written "~0" and "~1".
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace pushmog::api {

inline std::string child_pointer(const std::string& pointer, std::string_view key) {
  std::string result = pointer + "/";
  for (const char c : key) {
    if (c == '~') {
      result += "~0";
    } else if (c == '/') {
      result += "~1";
    } else {
      result += c;
    }
  }
  return result;
}

inline std::string child_pointer(const std::string& pointer, std::size_t index) {
  return pointer + "/" + std::to_string(index);
}

}  // namespace pushmog::api
