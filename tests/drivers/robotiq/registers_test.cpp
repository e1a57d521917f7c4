// The pure parts of the driver: register codec against the reference frames' payloads, fault
// decoding, the opening calibration. Also checks the reference frames' CRCs independently.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "frames.hpp"
#include "pushmog/drivers/robotiq/calibration.hpp"
#include "pushmog/drivers/robotiq/faults.hpp"
#include "pushmog/drivers/robotiq/registers.hpp"

namespace rq = pushmog::drivers::robotiq;
namespace t = pushmog::test::robotiq;

namespace {

// The payload words of a read reply (after slave id, function code and byte count).
rq::RegisterWords reply_words(const t::Bytes& frame) {
  rq::RegisterWords words{};
  for (std::size_t i = 0; i < words.size(); ++i) {
    words[i] = static_cast<std::uint16_t>((frame[3 + 2 * i] << 8) | frame[4 + 2 * i]);
  }
  return words;
}

// The payload words of an FC16 request (after address, count and byte count).
rq::RegisterWords request_words(const t::Bytes& frame) {
  rq::RegisterWords words{};
  for (std::size_t i = 0; i < words.size(); ++i) {
    words[i] = static_cast<std::uint16_t>((frame[7 + 2 * i] << 8) | frame[8 + 2 * i]);
  }
  return words;
}

}  // namespace

TEST(RobotiqFrames, EveryReferenceFrameCarriesAValidCrc) {
  for (const auto& frame : t::vectors::kAll) EXPECT_TRUE(t::crc_ok(frame)) << t::to_hex(frame);
  // The check value of CRC-16/Modbus over "123456789".
  const std::string check = "123456789";
  EXPECT_EQ(t::crc16_modbus(std::span(reinterpret_cast<const std::uint8_t*>(check.data()), check.size())), 0x4B37);
}

TEST(RobotiqCodec, CommandsEncodeToTheManualsWords) {
  EXPECT_EQ(rq::encode_command({}), request_words(t::vectors::kResetRequest));
  rq::GripperCommand activate;
  activate.activate = true;
  EXPECT_EQ(rq::encode_command(activate), request_words(t::vectors::kActivateRequest));
  rq::GripperCommand close{true, true, false, rq::ReleaseDirection::closing, 0xFF, 0xFF, 0xFF};
  EXPECT_EQ(rq::encode_command(close), request_words(t::vectors::kCloseRequest));
  rq::GripperCommand open = close;
  open.position = 0x00;
  EXPECT_EQ(rq::encode_command(open), request_words(t::vectors::kOpenRequest));
}

TEST(RobotiqCodec, ActionBitsSitWhereTheManualPutsThem) {
  rq::GripperCommand release;
  release.activate = true;
  release.automatic_release = true;
  release.release_direction = rq::ReleaseDirection::opening;
  EXPECT_EQ(rq::encode_command(release)[0], 0x3100);  // rACT bit 0, rATR bit 4, rARD bit 5
  rq::GripperCommand partial;
  partial.position = 0x12;
  partial.speed = 0x34;
  partial.force = 0x56;
  EXPECT_EQ(rq::encode_command(partial), (rq::RegisterWords{0x0000, 0x0012, 0x3456}));
}

TEST(RobotiqCodec, CommandsRoundTrip) {
  for (unsigned action = 0; action < 64; ++action) {
    rq::GripperCommand command;
    command.activate = (action & 1u) != 0;
    command.go_to = (action & 2u) != 0;
    command.automatic_release = (action & 4u) != 0;
    command.release_direction = (action & 8u) != 0 ? rq::ReleaseDirection::opening : rq::ReleaseDirection::closing;
    command.position = static_cast<std::uint8_t>(action * 4);
    command.speed = static_cast<std::uint8_t>(255 - action);
    command.force = static_cast<std::uint8_t>(action * 3);
    EXPECT_EQ(rq::decode_command(rq::encode_command(command)), command);
  }
}

TEST(RobotiqCodec, StatusRepliesDecodeAsTheManualSays) {
  const rq::GripperState activating = rq::decode_state(0x1100);
  EXPECT_TRUE(activating.activated);
  EXPECT_FALSE(activating.going);
  EXPECT_EQ(activating.activation, rq::ActivationStatus::activating);

  const rq::GripperState activated = rq::decode_state(0x3100);
  EXPECT_EQ(activated.activation, rq::ActivationStatus::active);

  const rq::GripperStatus moving = rq::decode_status(reply_words(t::vectors::kMovingFc03));
  EXPECT_TRUE(moving.state.activated);
  EXPECT_TRUE(moving.state.going);
  EXPECT_EQ(moving.state.activation, rq::ActivationStatus::active);
  EXPECT_EQ(moving.state.object, rq::ObjectStatus::moving);
  EXPECT_EQ(moving.fault, rq::FaultCode::none);
  EXPECT_EQ(moving.position_echo, 0xFF);
  EXPECT_EQ(moving.position, 0x0E);
  EXPECT_EQ(moving.current, 0x0A);
  EXPECT_DOUBLE_EQ(moving.current_a(), 0.1);

  const rq::GripperStatus gripped = rq::decode_status(reply_words(t::vectors::kGrippedFc03));
  EXPECT_EQ(gripped.state.object, rq::ObjectStatus::contact_while_closing);
  EXPECT_EQ(gripped.position, 0xBD);

  const rq::GripperStatus opened = rq::decode_status(reply_words(t::vectors::kOpenedFc04));
  EXPECT_EQ(opened.state.object, rq::ObjectStatus::at_position);
  EXPECT_EQ(opened.position_echo, 0x00);
  EXPECT_EQ(opened.position, 0x0D);
}

TEST(RobotiqCodec, FaultByteSplitsIntoGfltAndKflt) {
  const rq::GripperStatus s = rq::decode_status({0x3100, 0xA580, 0x0000});
  EXPECT_EQ(s.fault, rq::FaultCode::action_delayed);
  EXPECT_EQ(s.controller_fault, 0x0A);
  EXPECT_EQ(s.position_echo, 0x80);
  EXPECT_EQ(rq::encode_status(s), (rq::RegisterWords{0x3100, 0xA580, 0x0000}));
}

TEST(RobotiqCodec, StatusRoundTrips) {
  for (unsigned byte = 0; byte < 256; ++byte) {
    for (unsigned fault = 0; fault < 256; fault += 17) {
      const rq::RegisterWords words{static_cast<std::uint16_t>(byte << 8 & 0xF900),
                                    static_cast<std::uint16_t>(fault << 8 | byte),
                                    static_cast<std::uint16_t>(byte << 8 | (255 - byte))};
      EXPECT_EQ(rq::encode_status(rq::decode_status(words)), words);
    }
  }
}

struct FaultCase {
  unsigned code;
  rq::FaultClass fault_class;
  const char* manual_text;
};

TEST(RobotiqFaults, EveryCodeDecodesIntoTheManualsFault) {
  const FaultCase cases[] = {
      {0x05, rq::FaultClass::priority, "Action delayed"},
      {0x07, rq::FaultClass::priority, "activation bit must be set"},
      {0x08, rq::FaultClass::minor, "Maximum operating temperature exceeded"},
      {0x09, rq::FaultClass::minor, "No communication during at least 1 second"},
      {0x0A, rq::FaultClass::major, "Under minimum operating voltage"},
      {0x0B, rq::FaultClass::major, "Automatic release in progress"},
      {0x0C, rq::FaultClass::major, "Internal fault"},
      {0x0D, rq::FaultClass::major, "Activation fault"},
      {0x0E, rq::FaultClass::major, "Overcurrent triggered"},
      {0x0F, rq::FaultClass::major, "Automatic release completed"},
  };
  for (const FaultCase& c : cases) {
    const rq::GripperStatus s = rq::decode_status({0x3100, static_cast<std::uint16_t>(c.code << 8), 0});
    const rq::GripperFault fault(s.fault, s.controller_fault);
    EXPECT_EQ(static_cast<unsigned>(fault.code()), c.code);
    EXPECT_EQ(fault.fault_class(), c.fault_class);
    EXPECT_EQ(fault.needs_reset(), c.fault_class == rq::FaultClass::major);
    const std::string what = fault.what();
    EXPECT_NE(what.find(c.manual_text), std::string::npos) << what;
    EXPECT_NE(what.find(std::string(rq::fault_class_name(c.fault_class))), std::string::npos) << what;
  }
  EXPECT_EQ(rq::fault_class(rq::FaultCode::none), rq::FaultClass::none);
  const rq::GripperFault reserved(static_cast<rq::FaultCode>(0x03), 0);
  EXPECT_EQ(reserved.fault_class(), rq::FaultClass::priority);
  EXPECT_NE(std::string(reserved.what()).find("0x03: Reserved fault code"), std::string::npos) << reserved.what();
  EXPECT_NE(std::string(rq::GripperFault(rq::FaultCode::over_current, 0).what()).find("0x0E"), std::string::npos);
}

TEST(RobotiqCalibration, DefaultIsTheManualsNominalStroke) {
  const rq::OpeningCalibration c;
  EXPECT_EQ(c.position_for(0.085), 3);
  EXPECT_EQ(c.position_for(0.0), 230);
  EXPECT_DOUBLE_EQ(c.opening_at(3), 0.085);
  EXPECT_DOUBLE_EQ(c.opening_at(230), 0.0);
  EXPECT_NEAR(c.opening_at(116.5), 0.0425, 1e-12);
  // Beyond the calibrated positions the fingers are at their end stops.
  EXPECT_DOUBLE_EQ(c.opening_at(0), 0.085);
  EXPECT_DOUBLE_EQ(c.opening_at(255), 0.0);
}

TEST(RobotiqCalibration, RoundTripsWithinHalfAStep) {
  const rq::OpeningCalibration c(10, 0.080, 220, 0.002);
  for (double opening = 0.002; opening <= 0.080; opening += 0.0005) {
    EXPECT_NEAR(c.opening_at(c.position_for(opening)), opening, c.metres_per_step() / 2 + 1e-12);
    EXPECT_NEAR(c.opening_at(c.exact_position_for(opening)), opening, 1e-12);
  }
  for (int p = 10; p <= 220; ++p) EXPECT_EQ(c.position_for(c.opening_at(p)), p);
}

TEST(RobotiqCalibration, RefusesWhatIsOutsideTheStrokeOrInconsistent) {
  const rq::OpeningCalibration c;
  EXPECT_THROW(c.position_for(0.0852), std::invalid_argument);
  EXPECT_THROW(c.position_for(-0.001), std::invalid_argument);
  EXPECT_THROW(c.position_for(std::nan("")), std::invalid_argument);
  EXPECT_EQ(c.position_for(0.08505), 3);  // rounding slack
  EXPECT_THROW(rq::OpeningCalibration(230, 0.085, 3, 0.0), std::invalid_argument);
  EXPECT_THROW(rq::OpeningCalibration(3, 0.0, 230, 0.085), std::invalid_argument);
  EXPECT_THROW(rq::OpeningCalibration(3, 0.085, 230, -0.001), std::invalid_argument);
}
