// Two passes over the text. The first is a SAX pass that builds nothing: it checks the syntax
// and the depth, so that nothing deep is ever built, copied or dumped. The second builds the
// value with the plain parser. nlohmann's depth callback (json::parse(text, callback)) is not
// used: in 3.11.2 its DOM builder rescans the parent container at every object end, which is
// quadratic in the length of an array of objects (160,000 `{}` take 14 s against 12 ms).
#include "pushmog/api/json_text.hpp"

#include <optional>
#include <string>

#include "pushmog/api/errors.hpp"

namespace pushmog::api {
namespace {

using Json = nlohmann::json;

class DepthCheck final : public nlohmann::json_sax<Json> {
 public:
  explicit DepthCheck(std::size_t max_depth) : max_depth_(max_depth) {}

  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool key(string_t&) override { return true; }
  bool start_object(std::size_t) override { return enter(); }
  bool end_object() override { return leave(); }
  bool start_array(std::size_t) override { return enter(); }
  bool end_array() override { return leave(); }
  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::detail::exception& error) override {
    syntax_error_.emplace(position, reason(error.what()));
    return false;
  }

  bool too_deep() const { return too_deep_; }
  const std::optional<MalformedJson>& syntax_error() const { return syntax_error_; }

 private:
  bool enter() {
    too_deep_ = ++depth_ > max_depth_;
    return !too_deep_;
  }
  bool leave() {
    --depth_;
    return true;
  }
  // nlohmann's messages start with "[json.exception.parse_error.101] ": an internal id, not
  // something to show a client.
  static std::string reason(const std::string& what) {
    const auto end_of_id = what.find("] ");
    return end_of_id == std::string::npos ? what : what.substr(end_of_id + 2);
  }

  std::size_t max_depth_;
  std::size_t depth_ = 0;
  bool too_deep_ = false;
  std::optional<MalformedJson> syntax_error_;
};

}  // namespace

Json parse_json_text(std::string_view text, const Limits& limits) {
  DepthCheck check(limits.max_depth);
  if (!Json::sax_parse(text, &check)) {
    if (check.too_deep()) throw NestingTooDeep(limits.max_depth);
    if (check.syntax_error()) throw *check.syntax_error();
  }
  return Json::parse(text);
}

}  // namespace pushmog::api
