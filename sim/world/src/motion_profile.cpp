#include "pushmog/sim/motion_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pushmog::sim {

MotionProfile::MotionProfile(double distance, double max_speed, double acceleration)
    : distance_(distance), acceleration_(acceleration) {
  if (!(distance >= 0.0) || !std::isfinite(distance) || !(max_speed > 0.0) || !(acceleration > 0.0)) {
    throw std::invalid_argument("motion profile: needs distance >= 0 and positive speed and acceleration");
  }
  peak_speed_ = std::min(max_speed, std::sqrt(distance * acceleration));
  ramp_time_ = peak_speed_ / acceleration;
  const double cruise = peak_speed_ > 0.0 ? (distance - peak_speed_ * ramp_time_) / peak_speed_ : 0.0;
  duration_ = 2.0 * ramp_time_ + cruise;
}

Progress MotionProfile::at(double time) const {
  if (distance_ <= 0.0 || time >= duration_) return {1.0, 0.0};
  if (time <= 0.0) return {0.0, 0.0};
  double covered = 0.0, speed = 0.0;
  if (time < ramp_time_) {
    speed = acceleration_ * time;
    covered = 0.5 * acceleration_ * time * time;
  } else if (time < duration_ - ramp_time_) {
    speed = peak_speed_;
    covered = 0.5 * peak_speed_ * ramp_time_ + peak_speed_ * (time - ramp_time_);
  } else {
    const double left = duration_ - time;
    speed = acceleration_ * left;
    covered = distance_ - 0.5 * acceleration_ * left * left;
  }
  return {std::clamp(covered / distance_, 0.0, 1.0), speed / distance_};
}

}  // namespace pushmog::sim
