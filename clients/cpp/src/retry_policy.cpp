#include "pushmog/client/retry_policy.hpp"

#include <algorithm>

namespace pushmog::client {

bool is_retryable_status(int status) { return status == 503 || status == 429; }

std::chrono::milliseconds retry_delay(const ClientOptions& options, int retry,
                                      std::optional<std::chrono::seconds> retry_after) {
  if (retry_after) return std::min<std::chrono::milliseconds>(*retry_after, options.max_backoff);
  std::chrono::milliseconds delay = options.backoff;
  // Doubling stops at the cap, so that many retries cannot overflow.
  for (int i = 1; i < retry && delay < options.max_backoff; ++i) delay *= 2;
  return std::min(delay, options.max_backoff);
}

}  // namespace pushmog::client
