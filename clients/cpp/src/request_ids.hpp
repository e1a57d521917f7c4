// X-Request-ID values for the calls of one client.
#pragma once

#include <random>
#include <string>

namespace pushmog::client::detail {

// Random 128-bit ids as 32 lowercase hex digits, an id the service keeps as it is. Seeded once
// from the system's entropy, so that clients of different processes do not collide. Not
// thread-safe, like the client that owns it.
class RequestIds {
 public:
  RequestIds();
  std::string next();

 private:
  std::mt19937_64 engine_;
};

}  // namespace pushmog::client::detail
