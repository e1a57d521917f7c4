// Progress along a straight move: a trapezoidal speed profile (accelerate, cruise, brake), or a
// triangular one when the move is too short to reach the cruise speed.
#pragma once

namespace pushmog::sim {

struct Progress {
  double fraction = 0.0;  // of the move covered, in [0, 1]
  double rate = 0.0;      // d(fraction)/dt, 1/s
};

class MotionProfile {
 public:
  // Throws std::invalid_argument unless distance >= 0 and speed, acceleration > 0.
  MotionProfile(double distance, double max_speed, double acceleration);
  double duration() const { return duration_; }
  Progress at(double time) const;

 private:
  double distance_;
  double acceleration_;
  double peak_speed_;
  double ramp_time_;  // accelerating, and again braking
  double duration_;
};

}  // namespace pushmog::sim
