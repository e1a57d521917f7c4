#include "multipart.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <utility>

namespace pushmog::drivers::camera::detail {

namespace {

std::string lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return std::tolower(c); });
  return out;
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) text.remove_suffix(1);
  return text;
}

// The value of parameter `key` in a header value such as `form-data; name="depth"`.
std::optional<std::string> parameter(std::string_view value, std::string_view key) {
  std::size_t at = value.find(';');
  while (at != std::string_view::npos) {
    std::string_view rest = value.substr(at + 1);
    const std::size_t next = rest.find(';');
    std::string_view item = trim(rest.substr(0, next));
    const std::size_t equals = item.find('=');
    if (equals != std::string_view::npos && lower(trim(item.substr(0, equals))) == key) {
      std::string_view v = trim(item.substr(equals + 1));
      if (v.size() >= 2 && v.front() == '"' && v.back() == '"') v = v.substr(1, v.size() - 2);
      return std::string(v);
    }
    at = next == std::string_view::npos ? next : at + 1 + next;
  }
  return std::nullopt;
}

// Where a part's headers end and its content starts: after the first empty line (CRLF or,
// from lenient senders, a bare LF).
std::pair<std::size_t, std::size_t> header_block_end(std::string_view body, std::size_t headers_begin) {
  if (body.substr(headers_begin, 2) == "\r\n") return {headers_begin, headers_begin + 2};
  if (body.substr(headers_begin, 1) == "\n") return {headers_begin, headers_begin + 1};
  const std::size_t crlf = body.find("\r\n\r\n", headers_begin);
  const std::size_t lf = body.find("\n\n", headers_begin);
  if (lf < crlf) return {lf, lf + 2};
  return {crlf, crlf == std::string_view::npos ? crlf : crlf + 4};
}

void read_headers(std::string_view headers, BodyPart& part) {
  while (!headers.empty()) {
    const std::size_t eol = headers.find('\n');
    const std::string_view line = trim(headers.substr(0, eol));
    headers = eol == std::string_view::npos ? std::string_view() : headers.substr(eol + 1);
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) continue;
    const std::string key = lower(trim(line.substr(0, colon)));
    const std::string_view value = trim(line.substr(colon + 1));
    if (key == "content-type") part.content_type = std::string(value);
    if (key == "content-disposition") part.name = parameter(value, "name").value_or("");
  }
}

}  // namespace

std::optional<std::string> multipart_boundary(std::string_view content_type) {
  if (lower(trim(content_type.substr(0, content_type.find(';')))).rfind("multipart/", 0) != 0) return std::nullopt;
  std::optional<std::string> boundary = parameter(content_type, "boundary");
  // RFC 2046: 1 to 70 characters.
  if (!boundary || boundary->empty() || boundary->size() > 70) return std::nullopt;
  return boundary;
}

std::vector<BodyPart> split_multipart(std::string_view body, std::string_view boundary) {
  const std::string delimiter = "--" + std::string(boundary);
  const std::string inner_delimiter = "\n" + delimiter;  // every delimiter but a leading one ends a line
  std::size_t at = body.rfind(delimiter, 0) == 0 ? 0 : body.find(inner_delimiter);
  if (at == std::string_view::npos)
    throw std::invalid_argument("no multipart boundary '" + delimiter + "' in the body");
  if (body[at] == '\n') ++at;
  std::vector<BodyPart> parts;
  for (;;) {
    at += delimiter.size();
    if (body.substr(at, 2) == "--") return parts;
    const std::size_t line_end = body.find('\n', at);
    if (line_end == std::string_view::npos) break;
    const auto [headers_end, content_start] = header_block_end(body, line_end + 1);
    if (headers_end == std::string_view::npos) {
      throw std::invalid_argument("multipart part " + std::to_string(parts.size() + 1) + " has no end of headers");
    }
    const std::size_t next = body.find(inner_delimiter, content_start - 1);
    if (next == std::string_view::npos) break;
    std::size_t content_end = std::max(next, content_start);
    if (content_end > content_start && body[content_end - 1] == '\r') --content_end;
    BodyPart part;
    read_headers(body.substr(line_end + 1, headers_end - line_end - 1), part);
    part.body = body.substr(content_start, content_end - content_start);
    parts.push_back(std::move(part));
    at = next + 1;
  }
  throw std::invalid_argument("multipart body ends without its closing boundary '" + delimiter + "--'");
}

}  // namespace pushmog::drivers::camera::detail
