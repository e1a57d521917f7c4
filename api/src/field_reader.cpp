#include "field_reader.hpp"

#include <charconv>
#include <cmath>

namespace pushmog::api::detail {

std::string format_number(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

const FieldReader::Json* FieldReader::member(const Json& object, std::string_view name) {
  const auto found = object.find(name);
  return found == object.end() ? nullptr : &*found;
}

void FieldReader::reject_unknown(const Json& object, const std::string& pointer,
                                 std::initializer_list<std::string_view> known,
                                 std::initializer_list<std::string_view> also_known) {
  for (const auto& [key, value] : object.items()) {
    bool is_known = false;
    for (const std::string_view name : known) is_known = is_known || key == name;
    for (const std::string_view name : also_known) is_known = is_known || key == name;
    if (!is_known) problems_.add(child(pointer, key), "unknown field");
  }
}

bool FieldReader::expect_object(const Json& value, const std::string& pointer) {
  if (value.is_object()) return true;
  problems_.add(pointer, "must be an object");
  return false;
}

const FieldReader::Json* FieldReader::required(const Json& object, const std::string& pointer,
                                               std::string_view name) {
  const Json* value = member(object, name);
  if (value == nullptr) problems_.add(child(pointer, name), "required field missing");
  return value;
}

std::optional<double> FieldReader::number(const Json& value, const std::string& pointer) {
  if (!value.is_number()) {
    problems_.add(pointer, "must be a number");
    return std::nullopt;
  }
  const double number = value.get<double>();
  if (!std::isfinite(number)) {
    // JSON text cannot carry one (the parser refuses 1e400), but a value built in code can.
    problems_.add(pointer, "not a finite number");
    return std::nullopt;
  }
  return number;
}

std::optional<double> FieldReader::coordinate(const Json& value, const std::string& pointer) {
  const std::optional<double> x = number(value, pointer);
  if (x && std::abs(*x) > limits_.max_abs_coordinate) {
    const std::string bound = format_number(limits_.max_abs_coordinate);
    problems_.add(pointer, "must be between -" + bound + " and " + bound + " (metres)");
    return std::nullopt;
  }
  return x;
}

std::optional<planner::Vec2> FieldReader::point(const Json& value, const std::string& pointer) {
  const auto xy = numbers(value, pointer, 2, "an [x, y] pair",
                          [this](const Json& v, const std::string& p) { return coordinate(v, p); });
  if (!xy) return std::nullopt;
  return planner::Vec2{(*xy)[0], (*xy)[1]};
}

std::optional<double> FieldReader::positive_length(const Json& value, const std::string& pointer) {
  const std::optional<double> length = number(value, pointer);
  if (!length) return std::nullopt;
  if (*length <= 0) {
    problems_.add(pointer, "must be a positive number (metres)");
    return std::nullopt;
  }
  if (*length > limits_.max_abs_coordinate) {
    problems_.add(pointer, "must be at most " + format_number(limits_.max_abs_coordinate) + " (metres)");
    return std::nullopt;
  }
  return length;
}

}  // namespace pushmog::api::detail
