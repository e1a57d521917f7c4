// RTDE framing and packages, pure (no I/O). A package is `uint16 size` (the 3 header bytes
// included), `uint8 type`, then the payload, big-endian. The same type byte means a request
// client->controller and its reply controller->client, so there is one variant per direction.
// Protocol 1 differs from 2 in three places: SETUP_OUTPUTS carries no frequency and its reply
// no recipe id, output DATA_PACKAGEs carry no recipe id, and the controller's TEXT_MESSAGE is a
// type byte and the rest of the package.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "pushmog/drivers/ur/rtde_types.hpp"

namespace pushmog::drivers::ur {

inline constexpr std::uint16_t kRtdePort = 30004;
inline constexpr std::size_t kRtdeHeaderSize = 3;
inline constexpr std::size_t kRtdeMaxPackageSize = 0xFFFF;
// The guide's limit on the comma-separated names of one setup request.
inline constexpr std::size_t kRtdeMaxNamesLength = 2048;

enum class RtdePackageType : std::uint8_t {
  RequestProtocolVersion = 'V',
  GetUrcontrolVersion = 'v',
  TextMessage = 'M',
  DataPackage = 'U',
  SetupOutputs = 'O',
  SetupInputs = 'I',
  Start = 'S',
  Pause = 'P',
};

enum class RtdeProtocol : std::uint16_t { V1 = 1, V2 = 2 };

struct RtdeFrame {
  RtdePackageType type;
  std::vector<std::uint8_t> payload;
  bool operator==(const RtdeFrame&) const = default;
};

// Throws std::invalid_argument when the package would exceed 65535 bytes.
std::vector<std::uint8_t> encode_rtde_frame(RtdePackageType type, std::span<const std::uint8_t> payload);

// Exactly one whole package; RtdeMalformedPackage when truncated, followed by more bytes, sized
// below the header, or of an unknown type.
RtdeFrame decode_rtde_frame(std::span<const std::uint8_t> bytes);

// Splits a byte stream into packages: one recv() may hold several packages or part of one.
class RtdeFrameReader {
 public:
  void feed(std::span<const std::uint8_t> bytes);
  // The next whole package, or nothing until more bytes arrive. Throws RtdeMalformedPackage on
  // a size field below 3 or an unknown type; the stream cannot be resynchronised after that.
  std::optional<RtdeFrame> next();
  std::size_t buffered() const { return buffer_.size() - consumed_; }

 private:
  std::vector<std::uint8_t> buffer_;
  std::size_t consumed_ = 0;
};

struct RtdeRequestProtocolVersion {
  std::uint16_t version;
  bool operator==(const RtdeRequestProtocolVersion&) const = default;
};
struct RtdeProtocolVersionReply {
  bool accepted;
  bool operator==(const RtdeProtocolVersionReply&) const = default;
};

struct RtdeGetUrcontrolVersion {
  bool operator==(const RtdeGetUrcontrolVersion&) const = default;
};
// CB3 controllers report major 3, e-Series 5.
struct RtdeControllerVersion {
  std::uint32_t major;
  std::uint32_t minor;
  std::uint32_t bugfix;
  std::uint32_t build;
  bool operator==(const RtdeControllerVersion&) const = default;
};

// The level byte is kept as sent: the enum names the guide's four, other values pass through.
enum class RtdeTextLevel : std::uint8_t { Exception = 0, Error = 1, Warning = 2, Info = 3 };
// Under protocol 1 the controller's message carries only a type byte (kept as the level) and
// the text; its source is empty.
struct RtdeTextMessage {
  std::string message;
  std::string source;
  RtdeTextLevel level;
  bool operator==(const RtdeTextMessage&) const = default;
};

// `frequency` is not on the wire under protocol 1 (the controller then sends at its maximum).
struct RtdeSetupOutputs {
  double frequency;
  std::vector<std::string> names;
  bool operator==(const RtdeSetupOutputs&) const = default;
};
struct RtdeSetupInputs {
  std::vector<std::string> names;
  bool operator==(const RtdeSetupInputs&) const = default;
};

enum class RtdeFieldRefusal { NotFound, InUse };
// One entry of a setup reply, in the order of the names sent: the field's type or the refusal.
using RtdeSetupAnswer = std::variant<RtdeType, RtdeFieldRefusal>;

// `recipe_id` is absent under protocol 1; 0 means the recipe was refused.
struct RtdeSetupOutputsReply {
  std::optional<std::uint8_t> recipe_id;
  std::vector<RtdeSetupAnswer> answers;
  bool operator==(const RtdeSetupOutputsReply&) const = default;
};
struct RtdeSetupInputsReply {
  std::uint8_t recipe_id;
  std::vector<RtdeSetupAnswer> answers;
  bool operator==(const RtdeSetupInputsReply&) const = default;
};

struct RtdeStart {
  bool operator==(const RtdeStart&) const = default;
};
struct RtdeStartReply {
  bool accepted;
  bool operator==(const RtdeStartReply&) const = default;
};
struct RtdePause {
  bool operator==(const RtdePause&) const = default;
};
struct RtdePauseReply {
  bool accepted;
  bool operator==(const RtdePauseReply&) const = default;
};

// The values stay packed (see pack_rtde_values): their types are the recipe's, which the frame
// does not carry. `recipe_id` is absent only in protocol-1 output packages.
struct RtdeDataPackage {
  std::optional<std::uint8_t> recipe_id;
  std::vector<std::uint8_t> values;
  bool operator==(const RtdeDataPackage&) const = default;
};

using RtdeClientPackage = std::variant<RtdeRequestProtocolVersion, RtdeGetUrcontrolVersion, RtdeTextMessage,
                                       RtdeSetupOutputs, RtdeSetupInputs, RtdeStart, RtdePause, RtdeDataPackage>;
using RtdeControllerPackage =
    std::variant<RtdeProtocolVersionReply, RtdeControllerVersion, RtdeTextMessage, RtdeSetupOutputsReply,
                 RtdeSetupInputsReply, RtdeStartReply, RtdePauseReply, RtdeDataPackage>;

// Whole packages, header included. Encoding throws std::invalid_argument for what the protocol
// cannot carry: an empty name list, a name with a comma, names over 2048 bytes, a text field
// over 255 bytes, an input package without a recipe id.
std::vector<std::uint8_t> encode_client_package(const RtdeClientPackage& package, RtdeProtocol protocol);
std::vector<std::uint8_t> encode_controller_package(const RtdeControllerPackage& package, RtdeProtocol protocol);

// Throw RtdeMalformedPackage when the payload does not fit the type's layout.
RtdeClientPackage decode_client_package(const RtdeFrame& frame, RtdeProtocol protocol);
RtdeControllerPackage decode_controller_package(const RtdeFrame& frame, RtdeProtocol protocol);

}  // namespace pushmog::drivers::ur
