#include "pushmog/sim/robotiq/backend.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pushmog::sim::robotiq {

namespace {

// Openings computed from register positions carry rounding; fingers that rest on the object
// must count as touching it.
constexpr double kTouchToleranceM = 1e-9;

std::optional<double> checked_width(std::optional<double> width, const char* name) {
  if (width && (!std::isfinite(*width) || *width <= 0.0)) {
    throw std::invalid_argument(std::string("FixedObjectBackend: ") + name + " must be positive, got " +
                                std::to_string(*width));
  }
  return width;
}

}  // namespace

std::optional<double> EmptyBackend::contact_opening(const FingerStroke&) { return std::nullopt; }

FixedObjectBackend::FixedObjectBackend(std::optional<double> object_width_m, std::optional<double> bore_width_m)
    : object_width_m_(checked_width(object_width_m, "object_width_m")),
      bore_width_m_(checked_width(bore_width_m, "bore_width_m")) {}

std::optional<double> FixedObjectBackend::contact_opening(const FingerStroke& stroke) {
  if (stroke.closing()) {
    if (object_width_m_ && *object_width_m_ <= stroke.from_opening_m + kTouchToleranceM &&
        *object_width_m_ > stroke.to_opening_m) {
      return std::min(*object_width_m_, stroke.from_opening_m);
    }
    return std::nullopt;
  }
  if (bore_width_m_ && *bore_width_m_ >= stroke.from_opening_m - kTouchToleranceM &&
      *bore_width_m_ < stroke.to_opening_m) {
    return std::max(*bore_width_m_, stroke.from_opening_m);
  }
  return std::nullopt;
}

}  // namespace pushmog::sim::robotiq
