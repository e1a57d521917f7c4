// One pass over the text with nlohmann's own DOM builder, which refuses here to open a
// container deeper than the limit, so that nothing deep is ever built, copied or dumped.
// nlohmann's depth callback (json::parse(text, callback)) is not used: in 3.11.2 its builder
// rescans the parent container at every object end, which is quadratic in the length of an
// array of objects (160,000 `{}` take 14 s against 12 ms); the plain builder is linear.
#include "pushmog/api/json_text.hpp"

#include <optional>
#include <string>

#include "pushmog/api/errors.hpp"

namespace pushmog::api {
namespace {

using Json = nlohmann::json;

class DepthLimitedDom final : public nlohmann::detail::json_sax_dom_parser<Json> {
  using Dom = nlohmann::detail::json_sax_dom_parser<Json>;

 public:
  // The parser calls these by the static type, so hiding the base's members is enough.
  DepthLimitedDom(Json& target, std::size_t max_depth) : Dom(target, false), max_depth_(max_depth) {}

  bool start_object(std::size_t length) { return enter() && Dom::start_object(length); }
  bool end_object() {
    --depth_;
    return Dom::end_object();
  }
  bool start_array(std::size_t length) { return enter() && Dom::start_array(length); }
  bool end_array() {
    --depth_;
    return Dom::end_array();
  }
  template <class Exception>
  bool parse_error(std::size_t position, const std::string& last_token, const Exception& error) {
    syntax_error_.emplace(position, reason(error.what()));
    return Dom::parse_error(position, last_token, error);
  }

  bool too_deep() const { return too_deep_; }
  const std::optional<MalformedJson>& syntax_error() const { return syntax_error_; }

 private:
  bool enter() {
    too_deep_ = ++depth_ > max_depth_;
    return !too_deep_;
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
  Json root;
  DepthLimitedDom dom(root, limits.max_depth);
  if (!Json::sax_parse(text, &dom)) {
    if (dom.too_deep()) throw NestingTooDeep(limits.max_depth);
    if (dom.syntax_error()) throw *dom.syntax_error();
    throw MalformedJson(text.size(), "unreadable JSON");
  }
  return root;
}

}  // namespace pushmog::api
