// Admission to the planning and perception routes: at most `limit` requests are worked on at
// once, and a request beyond that is refused at once (429) rather than queued, so that a client
// learns of the overload while it can still go to another replica. Thread-safe.
#pragma once

#include <atomic>
#include <optional>

namespace pushmog::server {

class InflightLimit {
 public:
  // Holds one place for its life.
  class Slot {
   public:
    Slot(Slot&& other) noexcept : owner_(other.owner_) { other.owner_ = nullptr; }
    Slot& operator=(Slot&&) = delete;
    Slot(const Slot&) = delete;
    Slot& operator=(const Slot&) = delete;
    ~Slot() {
      if (owner_ != nullptr) owner_->taken_.fetch_sub(1, std::memory_order_release);
    }

   private:
    friend class InflightLimit;
    explicit Slot(InflightLimit& owner) : owner_(&owner) {}
    InflightLimit* owner_;
  };

  explicit InflightLimit(unsigned limit) : limit_(limit) {}

  // A place, or nullopt when all `limit` are taken. Never waits.
  std::optional<Slot> try_acquire();
  unsigned taken() const { return taken_.load(std::memory_order_acquire); }
  unsigned limit() const { return limit_; }

 private:
  const unsigned limit_;
  std::atomic<unsigned> taken_{0};
};

}  // namespace pushmog::server
