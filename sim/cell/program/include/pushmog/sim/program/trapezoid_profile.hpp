// A move's progress along its path as the controller plans movej/movel: accelerate at a, cruise
// at v, brake at a (a trapezoid), or accelerate and brake at once when the path is too short to
// reach v (a triangle). Pure, so that durations can be checked against the formula:
// T = D / v + v / a when D >= v^2 / a, else T = 2 sqrt(D / a).
#pragma once

namespace pushmog::sim::program {

class TrapezoidProfile {
 public:
  // A zero-length profile: done at t = 0.
  TrapezoidProfile() = default;
  // Throws std::invalid_argument unless distance >= 0 and speed, acceleration > 0, all finite.
  TrapezoidProfile(double distance, double speed, double acceleration);

  double distance() const { return distance_; }
  double duration() const { return duration_; }
  double peak_speed() const { return peak_speed_; }

  // Distance covered and speed at time t (clamped to [0, duration]).
  double position(double t) const;
  double speed(double t) const;

 private:
  double distance_ = 0.0;
  double acceleration_ = 1.0;
  double peak_speed_ = 0.0;
  double ramp_time_ = 0.0;  // accelerating, and again braking
  double duration_ = 0.0;
};

}  // namespace pushmog::sim::program
