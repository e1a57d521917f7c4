#include "pushmog/drivers/robotiq/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pushmog::drivers::robotiq {

namespace {

constexpr double kOpeningSlackM = 1e-4;

}  // namespace

OpeningCalibration::OpeningCalibration(std::uint8_t open_position, double open_opening_m,
                                       std::uint8_t closed_position, double closed_opening_m)
    : open_position_(open_position),
      closed_position_(closed_position),
      open_opening_m_(open_opening_m),
      closed_opening_m_(closed_opening_m) {
  if (open_position >= closed_position) {
    throw std::invalid_argument("OpeningCalibration: open_position (" + std::to_string(open_position) +
                                ") must be below closed_position (" + std::to_string(closed_position) + ")");
  }
  if (!std::isfinite(open_opening_m) || !std::isfinite(closed_opening_m) || closed_opening_m < 0.0 ||
      open_opening_m <= closed_opening_m) {
    throw std::invalid_argument("OpeningCalibration: need open_opening_m > closed_opening_m >= 0, got " +
                                std::to_string(open_opening_m) + " and " + std::to_string(closed_opening_m));
  }
}

double OpeningCalibration::metres_per_step() const noexcept {
  return (open_opening_m_ - closed_opening_m_) / static_cast<double>(closed_position_ - open_position_);
}

double OpeningCalibration::exact_position_for(double opening_m) const {
  if (!std::isfinite(opening_m) || opening_m > open_opening_m_ + kOpeningSlackM ||
      opening_m < closed_opening_m_ - kOpeningSlackM) {
    throw std::invalid_argument("opening " + std::to_string(opening_m) + " m is outside the calibrated stroke [" +
                                std::to_string(closed_opening_m_) + ", " + std::to_string(open_opening_m_) + "] m");
  }
  const double clamped = std::clamp(opening_m, closed_opening_m_, open_opening_m_);
  return open_position_ + (open_opening_m_ - clamped) / metres_per_step();
}

std::uint8_t OpeningCalibration::position_for(double opening_m) const {
  return static_cast<std::uint8_t>(std::lround(exact_position_for(opening_m)));
}

double OpeningCalibration::opening_at(double position) const noexcept {
  const double opening = open_opening_m_ - (position - open_position_) * metres_per_step();
  return std::clamp(opening, closed_opening_m_, open_opening_m_);
}

}  // namespace pushmog::drivers::robotiq
