// What the request readers share: pointers and the capped list of problems found, so that every
// reader reports in the same words and a client fixes its request in one round trip.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "pushmog/api/errors.hpp"
#include "pushmog/api/json_pointer.hpp"

namespace pushmog::api::detail {

inline std::string child(const std::string& pointer, std::string_view key) { return child_pointer(pointer, key); }
inline std::string child(const std::string& pointer, std::size_t index) { return child_pointer(pointer, index); }

class Problems {
 public:
  explicit Problems(std::size_t cap) : cap_(cap) {}

  void add(std::string pointer, std::string message) {
    if (errors_.size() < cap_) {
      errors_.push_back({std::move(pointer), std::move(message)});
    } else {
      ++omitted_;
    }
  }
  std::size_t count() const { return errors_.size() + omitted_; }
  void throw_if_any() {
    if (count() > 0) throw ValidationError(std::move(errors_), omitted_);
  }

 private:
  std::size_t cap_;
  std::vector<FieldError> errors_;
  std::size_t omitted_ = 0;
};

}  // namespace pushmog::api::detail
