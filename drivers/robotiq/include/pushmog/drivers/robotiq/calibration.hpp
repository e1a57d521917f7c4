// Finger opening (metres between the pads) <-> position register value (gPO / rPR).
//
// The map is linear between two calibrated points. The default points are the manual's: a
// 2F-85 reports about 3 when fully open (85 mm) and about 230 when the fingers touch (0 mm);
// 0 and 255 are reached only without fingers. The real linkage is not linear (the fingers
// follow circular arcs), so expect errors of a few millimetres mid-stroke with the defaults;
// calibrate a unit by measuring a few openings, or fit the two points to the range that matters.
#pragma once

#include <cstdint>

namespace pushmog::drivers::robotiq {

class OpeningCalibration {
 public:
  // The manual's nominal 2F-85 calibration.
  OpeningCalibration() noexcept = default;
  // Throws std::invalid_argument unless open_position < closed_position and
  // open_opening_m > closed_opening_m >= 0 (both finite).
  OpeningCalibration(std::uint8_t open_position, double open_opening_m, std::uint8_t closed_position,
                     double closed_opening_m);

  // The nearest register value for an opening. Throws std::invalid_argument outside the
  // calibrated stroke (with 0.1 mm of slack for rounding in the caller's arithmetic).
  std::uint8_t position_for(double opening_m) const;
  // The same, unrounded: fractional register units, for a simulated finger.
  double exact_position_for(double opening_m) const;
  // The opening at a register value; positions beyond the calibrated ones are the fingers' end
  // stops, so the result is clamped to the calibrated stroke.
  double opening_at(double position) const noexcept;

  std::uint8_t open_position() const noexcept { return open_position_; }
  std::uint8_t closed_position() const noexcept { return closed_position_; }
  double open_opening_m() const noexcept { return open_opening_m_; }
  double closed_opening_m() const noexcept { return closed_opening_m_; }
  double metres_per_step() const noexcept;

 private:
  std::uint8_t open_position_ = 3;
  std::uint8_t closed_position_ = 230;
  double open_opening_m_ = 0.085;
  double closed_opening_m_ = 0.0;
};

}  // namespace pushmog::drivers::robotiq
