#include "pushmog/server/request_id.hpp"

#include <algorithm>
#include <array>

namespace pushmog::server {

bool is_valid_request_id(std::string_view id) {
  return !id.empty() && id.size() <= kMaxRequestIdLength &&
         std::all_of(id.begin(), id.end(), [](char c) { return c >= 0x21 && c <= 0x7e; });
}

RequestIdGenerator::RequestIdGenerator() {
  std::random_device entropy;
  std::seed_seq seed{entropy(), entropy(), entropy(), entropy(), entropy(), entropy(), entropy(), entropy()};
  engine_.seed(seed);
}

std::string RequestIdGenerator::next() {
  std::array<std::uint64_t, 2> words{};
  {
    const std::lock_guard lock(mutex_);
    words = {engine_(), engine_()};
  }
  constexpr std::string_view kHex = "0123456789abcdef";
  std::string id;
  id.reserve(32);
  for (const std::uint64_t word : words) {
    for (int shift = 60; shift >= 0; shift -= 4) id += kHex[(word >> shift) & 0xf];
  }
  return id;
}

}  // namespace pushmog::server
