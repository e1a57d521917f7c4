// The field checks every request reader shares (numbers, coordinates, points, lengths, unknown
// fields), each adding its problem under the field's pointer, so that the scene request and the
// JSON part of an image request say the same thing about the same mistake.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "problems.hpp"
#include "pushmog/api/limits.hpp"
#include "pushmog/planner/geometry.hpp"

namespace pushmog::api::detail {

// Shortest text that reads back as the same double.
std::string format_number(double value);

class FieldReader {
 public:
  using Json = nlohmann::json;

  FieldReader(const Limits& limits, Problems& problems) : limits_(limits), problems_(problems) {}

  static const Json* member(const Json& object, std::string_view name);

  void reject_unknown(const Json& object, const std::string& pointer, std::initializer_list<std::string_view> known,
                      std::initializer_list<std::string_view> also_known = {});
  bool expect_object(const Json& value, const std::string& pointer);
  // The member, or a "required field missing" problem.
  const Json* required(const Json& object, const std::string& pointer, std::string_view name);

  std::optional<double> number(const Json& value, const std::string& pointer);
  // A number within +-`limits.max_abs_coordinate` (metres).
  std::optional<double> coordinate(const Json& value, const std::string& pointer);
  std::optional<planner::Vec2> point(const Json& value, const std::string& pointer);
  // In (0, `limits.max_abs_coordinate`] (metres).
  std::optional<double> positive_length(const Json& value, const std::string& pointer);
  // An array of exactly `size` numbers, each checked by `element`; nullopt (and the problems)
  // when any is bad.
  template <typename Element>
  std::optional<std::vector<double>> numbers(const Json& value, const std::string& pointer, std::size_t size,
                                             std::string_view shape, Element&& element) {
    if (!value.is_array() || value.size() != size) {
      problems_.add(pointer, "must be " + std::string(shape));
      return std::nullopt;
    }
    std::vector<double> read;
    for (std::size_t k = 0; k < size; ++k) {
      if (const std::optional<double> x = element(value[k], child(pointer, k))) read.push_back(*x);
    }
    if (read.size() != size) return std::nullopt;
    return read;
  }

  const Limits& limits() const { return limits_; }
  Problems& problems() { return problems_; }

 private:
  const Limits& limits_;
  Problems& problems_;
};

}  // namespace pushmog::api::detail
