"""When a failed attempt is tried again, and how long the client waits first: the C++ client's
policy (clients/cpp/include/pushmog/client/retry_policy.hpp)."""

from __future__ import annotations

import re

# A day: anything longer is no delay to wait for, and the cap applies anyway.
_MAX_RETRY_AFTER = 86400


def is_retryable_status(status: int) -> bool:
    """503 (deadline exceeded, or the replica shutting down) and 429 (overloaded) may succeed on
    another attempt; any other status would be answered the same again."""
    return status in (429, 503)


def parse_retry_after(value: str | None) -> int | None:
    """Retry-After as delay-seconds; None when absent, an HTTP date, or not a number of seconds."""
    if value is None:
        return None
    value = value.strip(" ")
    if not re.fullmatch("[0-9]+", value):
        return None
    return min(int(value), _MAX_RETRY_AFTER)


def retry_delay(retry: int, retry_after: int | None, backoff: float, max_backoff: float) -> float:
    """Seconds to wait before retry number `retry` (1 for the first): the answer's Retry-After
    when it had one, otherwise `backoff` doubled for each retry before this one; either capped at
    `max_backoff`."""
    if retry_after is not None:
        return min(float(retry_after), max_backoff)
    delay = backoff
    # Doubling stops at the cap, so that many retries cannot overflow a float.
    for _ in range(1, retry):
        if delay >= max_backoff:
            break
        delay *= 2
    return min(delay, max_backoff)
