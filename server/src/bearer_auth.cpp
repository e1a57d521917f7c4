#include "pushmog/server/bearer_auth.hpp"

#include <algorithm>
#include <cctype>
#include <cstddef>

namespace pushmog::server {

bool constant_time_equal(std::string_view presented, std::string_view expected) {
  // Differences are accumulated, never branched on; volatile keeps the compiler from turning
  // the loop back into an early exit.
  volatile unsigned difference = presented.size() == expected.size() ? 0u : 1u;
  const std::size_t expected_size = std::max<std::size_t>(expected.size(), 1);
  for (std::size_t k = 0; k < presented.size(); ++k) {
    // Wrapped around the expected value so that a longer guess still compares every byte.
    const unsigned char want = expected.empty() ? 0 : static_cast<unsigned char>(expected[k % expected_size]);
    difference = difference | (static_cast<unsigned char>(presented[k]) ^ want);
  }
  return difference == 0;
}

bool bearer_matches(std::string_view authorization, std::string_view token) {
  constexpr std::string_view kScheme = "bearer";
  if (authorization.size() <= kScheme.size()) return false;
  for (std::size_t k = 0; k < kScheme.size(); ++k) {
    if (std::tolower(static_cast<unsigned char>(authorization[k])) != kScheme[k]) return false;
  }
  std::string_view credentials = authorization.substr(kScheme.size());
  if (credentials.front() != ' ') return false;
  credentials.remove_prefix(std::min(credentials.find_first_not_of(' '), credentials.size()));
  return constant_time_equal(credentials, token);
}

}  // namespace pushmog::server
