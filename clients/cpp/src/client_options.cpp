#include "pushmog/client/client_options.hpp"

#include <algorithm>
#include <charconv>
#include <stdexcept>

namespace pushmog::client {
namespace {

constexpr std::string_view kScheme = "http://";
// The service's own range for deadline_ms.
constexpr std::chrono::milliseconds kMaxDeadline{600000};

[[noreturn]] void refuse(std::string_view url, const std::string& why) {
  throw std::invalid_argument("base URL \"" + std::string(url) + "\": " + why);
}

bool is_host_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '-';
}

void require_positive(std::chrono::milliseconds value, const char* name) {
  if (value <= std::chrono::milliseconds::zero()) throw std::invalid_argument(std::string(name) + " must be positive");
}

}  // namespace

BaseUrl parse_base_url(std::string_view url) {
  if (!url.starts_with(kScheme)) {
    refuse(url, url.find("://") == std::string_view::npos ? "must start with http://" : "only http:// is supported");
  }
  std::string_view rest = url.substr(kScheme.size());
  if (rest.ends_with('/')) rest.remove_suffix(1);
  if (const auto bad = rest.find_first_of("/?#@"); bad != std::string_view::npos) {
    refuse(url, rest[bad] == '@' ? "user names are not supported" : "must have no path, query or fragment");
  }
  BaseUrl parsed;
  const auto colon = rest.find(':');
  const std::string_view host = rest.substr(0, colon);
  if (host.empty()) refuse(url, "the host is empty");
  if (!std::all_of(host.begin(), host.end(), is_host_char)) {
    refuse(url, "the host may hold only letters, digits, '.' and '-'");
  }
  parsed.host = std::string(host);
  if (colon != std::string_view::npos) {
    const std::string_view port = rest.substr(colon + 1);
    const auto [end, error] = std::from_chars(port.data(), port.data() + port.size(), parsed.port);
    if (port.empty() || error != std::errc() || end != port.data() + port.size() || parsed.port < 1 ||
        parsed.port > 65535) {
      refuse(url, "the port must be a number from 1 to 65535");
    }
  }
  return parsed;
}

void validate(const ClientOptions& options) {
  parse_base_url(options.base_url);
  require_positive(options.connect_timeout, "connect_timeout");
  require_positive(options.read_timeout, "read_timeout");
  require_positive(options.write_timeout, "write_timeout");
  if (options.retries < 0) throw std::invalid_argument("retries must not be negative");
  if (options.backoff < std::chrono::milliseconds::zero()) throw std::invalid_argument("backoff must not be negative");
  if (options.max_backoff < options.backoff) throw std::invalid_argument("max_backoff must not be below backoff");
  if (options.deadline && (*options.deadline < std::chrono::milliseconds(1) || *options.deadline > kMaxDeadline)) {
    throw std::invalid_argument("deadline must be from 1 ms to 600 s (the service's range for deadline_ms)");
  }
  if (options.bearer_token) {
    const std::string& token = *options.bearer_token;
    if (token.empty()) throw std::invalid_argument("bearer_token is empty");
    // A control character would end the Authorization header and start another.
    if (std::any_of(token.begin(), token.end(), [](char c) { return c < 0x21 || c > 0x7e; })) {
      throw std::invalid_argument("bearer_token may hold only visible ASCII characters");
    }
  }
}

}  // namespace pushmog::client
