// When a failed attempt is tried again, and how long the client waits first.
#pragma once

#include <chrono>
#include <optional>

#include "pushmog/client/client_options.hpp"

namespace pushmog::client {

// 503 (deadline exceeded, or the replica is shutting down) and 429 (overloaded) may succeed on
// another attempt; any other status would be answered the same again.
bool is_retryable_status(int status);

// The wait before retry number `retry` (1 for the first): the answer's Retry-After when it had
// one, otherwise options.backoff doubled for each retry before this one; either capped at
// options.max_backoff.
std::chrono::milliseconds retry_delay(const ClientOptions& options, int retry,
                                      std::optional<std::chrono::seconds> retry_after);

}  // namespace pushmog::client
