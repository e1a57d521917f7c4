// What stands between the simulated fingers: the question the gripper model asks when a motion
// starts. The simple backend here holds a fixed object; issue 7 puts the MuJoCo world behind the
// same interface.
#pragma once

#include <optional>

namespace pushmog::sim::robotiq {

// One motion of the fingers, openings in metres between the pads.
struct FingerStroke {
  double from_opening_m = 0.0;
  double to_opening_m = 0.0;
  double speed_m_s = 0.0;
  double force_fraction = 0.0;  // rFR / 255

  bool closing() const noexcept { return to_opening_m < from_opening_m; }
};

class GripperBackend {
 public:
  virtual ~GripperBackend() = default;
  // The opening at which the fingers stop on contact during the stroke, or nullopt when they
  // reach its end. Fingers already touching at the start stop at from_opening_m. Called from the
  // simulator's transport threads, one call at a time.
  virtual std::optional<double> contact_opening(const FingerStroke& stroke) = 0;
  // Whether the fingers, stopped on an object while closing at `opening_m`, still hold it. When
  // it has slipped out, the fingers go on to the requested position and the gripper reports
  // gOBJ 3, as a 2F-85 that drops its object does. Asked at each status update while held.
  virtual bool still_holding(double opening_m) {
    (void)opening_m;
    return true;
  }
};

// Nothing between the fingers.
class EmptyBackend final : public GripperBackend {
 public:
  std::optional<double> contact_opening(const FingerStroke& stroke) override;
};

// A rigid object of a given width centred between the pads (closing stops on it) and/or a bore
// of a given width around them (opening stops on it, an inside grip).
class FixedObjectBackend final : public GripperBackend {
 public:
  // Throws std::invalid_argument for a width that is not positive and finite.
  explicit FixedObjectBackend(std::optional<double> object_width_m, std::optional<double> bore_width_m = {});
  std::optional<double> contact_opening(const FingerStroke& stroke) override;

 private:
  std::optional<double> object_width_m_;
  std::optional<double> bore_width_m_;
};

}  // namespace pushmog::sim::robotiq
