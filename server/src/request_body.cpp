#include "request_body.hpp"

#include <cctype>
#include <string_view>

namespace pushmog::server {
namespace {

constexpr std::string_view kJson = "application/json";

std::string lower(std::string_view text) {
  std::string result;
  for (const char c : text) result += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return result;
}

// "application/json", any case, with or without parameters ("; charset=utf-8").
bool is_json_media_type(std::string_view content_type) {
  std::string_view type = content_type.substr(0, content_type.find(';'));
  while (!type.empty() && (type.front() == ' ' || type.front() == '\t')) type.remove_prefix(1);
  while (!type.empty() && (type.back() == ' ' || type.back() == '\t')) type.remove_suffix(1);
  return lower(type) == kJson;
}

// What cpp-httplib decodes; it would pass any other coding through as if it were JSON text.
bool is_supported_encoding(std::string_view encoding) {
  const std::string coding = lower(encoding);
  return coding.empty() || coding == "identity" || coding == "gzip" || coding == "deflate" || coding == "br";
}

Problem wrong_media_type(const httplib::Request& req) {
  const std::string content_type = req.get_header_value("Content-Type");
  const std::string sent = content_type.empty() ? "no Content-Type" : "Content-Type \"" + content_type + "\"";
  return make_problem(ProblemKind::unsupported_media_type, "the body must be application/json",
                      {{"", "must be sent as application/json, not with " + sent}});
}

Problem wrong_encoding(const httplib::Request& req) {
  return make_problem(ProblemKind::unsupported_media_type, "the body's Content-Encoding is not supported",
                      {{"", "Content-Encoding \"" + req.get_header_value("Content-Encoding") +
                                "\" is not supported (gzip, deflate and br are)"}});
}

// cpp-httplib sets the answer's status to 413 when a Content-Length is over its own limit.
bool over_limit(bool counted_over, const httplib::Response& res) { return counted_over || res.status == 413; }

}  // namespace

Problem too_large_problem(std::size_t max_bytes) {
  const std::string limit = std::to_string(max_bytes);
  return make_problem(ProblemKind::payload_too_large, "the body is larger than " + limit + " bytes",
                      {{"", "larger than the limit of " + limit + " bytes"}});
}

std::optional<Problem> read_json_body(const httplib::Request& req, const httplib::Response& res,
                                      const httplib::ContentReader& reader, std::size_t max_bytes, std::string& body) {
  const bool json = is_json_media_type(req.get_header_value("Content-Type"));
  if (!json || !is_supported_encoding(req.get_header_value("Content-Encoding"))) {
    if (std::optional<Problem> problem = drop_body(req, res, reader, max_bytes)) return problem;
    return json ? wrong_encoding(req) : wrong_media_type(req);
  }
  bool counted_over = false;
  const bool read = reader([&](const char* data, std::size_t length) {
    counted_over = length > max_bytes - body.size();
    if (!counted_over) body.append(data, length);
    return !counted_over;
  });
  if (over_limit(counted_over, res)) return too_large_problem(max_bytes);
  if (!read) {
    return make_problem(ProblemKind::bad_request, "the body could not be read (truncated, or broken chunked framing)");
  }
  return std::nullopt;
}

std::optional<Problem> drop_body(const httplib::Request& req, const httplib::Response& res,
                                 const httplib::ContentReader& reader, std::size_t max_bytes) {
  std::size_t total = 0;
  bool counted_over = false;
  const auto count = [&](const char*, std::size_t length) {
    total += length;
    counted_over = total > max_bytes;
    return !counted_over;
  };
  // A multipart body goes through cpp-httplib's multipart parser, which calls the multipart
  // callbacks: the plain reader would leave them empty. Whether the body could be read does
  // not matter: it is not used.
  if (req.is_multipart_form_data()) {
    reader([](const httplib::MultipartFormData&) { return true; }, count);
  } else {
    reader(count);
  }
  if (over_limit(counted_over, res)) return too_large_problem(max_bytes);
  return std::nullopt;
}

}  // namespace pushmog::server
