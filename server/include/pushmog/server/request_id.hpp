// X-Request-ID: a client's id is kept when it is one a log line can carry safely; otherwise the
// server makes one.
#pragma once

#include <cstdint>
#include <mutex>
#include <random>
#include <string>
#include <string_view>

namespace pushmog::server {

inline constexpr std::size_t kMaxRequestIdLength = 128;

// 1 to 128 visible ASCII characters (0x21 to 0x7e): no spaces or control characters that could
// forge or split a log line.
bool is_valid_request_id(std::string_view id);

// Random 128-bit ids as 32 lowercase hex digits. The generator is seeded once, from the system's
// entropy, when the server starts: ids then differ across replicas and restarts without a
// system call per request. Thread-safe.
class RequestIdGenerator {
 public:
  RequestIdGenerator();
  std::string next();

 private:
  std::mutex mutex_;
  std::mt19937_64 engine_;
};

}  // namespace pushmog::server
