#include "pushmog/server/inflight_limit.hpp"

namespace pushmog::server {

std::optional<InflightLimit::Slot> InflightLimit::try_acquire() {
  // Compare-and-swap rather than increment-then-undo: the undo would let a request that
  // overshot refuse another that fitted.
  unsigned taken = taken_.load(std::memory_order_relaxed);
  do {
    if (taken >= limit_) return std::nullopt;
  } while (!taken_.compare_exchange_weak(taken, taken + 1, std::memory_order_acquire, std::memory_order_relaxed));
  return Slot(*this);
}

}  // namespace pushmog::server
