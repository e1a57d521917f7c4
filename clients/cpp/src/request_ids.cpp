#include "request_ids.hpp"

#include <cstdint>
#include <string_view>

namespace pushmog::client::detail {

RequestIds::RequestIds() {
  std::random_device entropy;
  std::seed_seq seed{entropy(), entropy(), entropy(), entropy(), entropy(), entropy(), entropy(), entropy()};
  engine_.seed(seed);
}

std::string RequestIds::next() {
  constexpr std::string_view kHex = "0123456789abcdef";
  std::string id;
  id.reserve(32);
  for (int word = 0; word < 2; ++word) {
    const std::uint64_t bits = engine_();
    for (int shift = 60; shift >= 0; shift -= 4) id += kHex[(bits >> shift) & 0xf];
  }
  return id;
}

}  // namespace pushmog::client::detail
