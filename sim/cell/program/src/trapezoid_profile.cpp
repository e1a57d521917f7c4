#include "pushmog/sim/program/trapezoid_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pushmog::sim::program {

TrapezoidProfile::TrapezoidProfile(double distance, double speed, double acceleration) {
  if (!(std::isfinite(distance) && distance >= 0.0)) throw std::invalid_argument("profile distance must be >= 0");
  if (!(std::isfinite(speed) && speed > 0.0)) throw std::invalid_argument("profile speed must be > 0");
  if (!(std::isfinite(acceleration) && acceleration > 0.0)) {
    throw std::invalid_argument("profile acceleration must be > 0");
  }
  distance_ = distance;
  acceleration_ = acceleration;
  if (distance >= speed * speed / acceleration) {
    peak_speed_ = speed;
    ramp_time_ = speed / acceleration;
    duration_ = distance / speed + ramp_time_;
  } else {
    peak_speed_ = std::sqrt(distance * acceleration);
    ramp_time_ = peak_speed_ / acceleration;
    duration_ = 2.0 * ramp_time_;
  }
}

double TrapezoidProfile::position(double t) const {
  if (t <= 0.0) return 0.0;
  if (t >= duration_) return distance_;
  if (t < ramp_time_) return 0.5 * acceleration_ * t * t;
  const double braking_from = duration_ - ramp_time_;
  if (t <= braking_from) return 0.5 * acceleration_ * ramp_time_ * ramp_time_ + peak_speed_ * (t - ramp_time_);
  const double left = duration_ - t;
  return std::min(distance_, distance_ - 0.5 * acceleration_ * left * left);
}

double TrapezoidProfile::speed(double t) const {
  if (t <= 0.0 || t >= duration_) return 0.0;
  if (t < ramp_time_) return acceleration_ * t;
  const double braking_from = duration_ - ramp_time_;
  if (t <= braking_from) return peak_speed_;
  return acceleration_ * (duration_ - t);
}

}  // namespace pushmog::sim::program
