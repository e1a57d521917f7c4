#include "pushmog/drivers/ur/rtde_packages.hpp"

#include <stdexcept>
#include <string_view>
#include <type_traits>

#include "pushmog/drivers/ur/rtde_errors.hpp"
#include "rtde_bytes.hpp"

namespace pushmog::drivers::ur {
namespace {

using detail::ByteReader;
using detail::put_be;

constexpr std::string_view kNotFound = "NOT_FOUND";
constexpr std::string_view kInUse = "IN_USE";

bool known_type(std::uint8_t byte) {
  switch (static_cast<RtdePackageType>(byte)) {
    case RtdePackageType::RequestProtocolVersion:
    case RtdePackageType::GetUrcontrolVersion:
    case RtdePackageType::TextMessage:
    case RtdePackageType::DataPackage:
    case RtdePackageType::SetupOutputs:
    case RtdePackageType::SetupInputs:
    case RtdePackageType::Start:
    case RtdePackageType::Pause:
      return true;
  }
  return false;
}

std::string type_label(RtdePackageType type) { return std::string(1, static_cast<char>(type)); }

void put_text(std::vector<std::uint8_t>& out, std::string_view text) {
  out.insert(out.end(), text.begin(), text.end());
}

// A uint8 length then the bytes, as TEXT_MESSAGE carries its message and source.
void put_short_text(std::vector<std::uint8_t>& out, std::string_view text, std::string_view what) {
  if (text.size() > 0xFF)
    throw std::invalid_argument("RTDE text message: " + std::string(what) + " is " + std::to_string(text.size()) +
                                " bytes, at most 255 fit");
  out.push_back(static_cast<std::uint8_t>(text.size()));
  put_text(out, text);
}

std::string joined_names(const std::vector<std::string>& names) {
  if (names.empty()) throw std::invalid_argument("RTDE setup: the recipe names no field");
  std::string text;
  for (const auto& name : names) {
    if (name.empty() || name.find(',') != std::string::npos)
      throw std::invalid_argument("RTDE setup: bad field name \"" + name + "\"");
    if (!text.empty()) text += ',';
    text += name;
  }
  if (text.size() > kRtdeMaxNamesLength)
    throw std::invalid_argument("RTDE setup: the names take " + std::to_string(text.size()) + " bytes, at most " +
                                std::to_string(kRtdeMaxNamesLength) + " are allowed");
  return text;
}

// Splits on commas and drops one empty trailing entry: ur_rtde always ends its lists with a
// comma ("a,b,c,") and real controllers accept that.
std::vector<std::string> split_list(std::string_view text) {
  std::vector<std::string> items;
  if (text.empty()) return items;
  std::size_t begin = 0;
  while (true) {
    const auto comma = text.find(',', begin);
    if (comma == std::string_view::npos) {
      if (begin < text.size()) items.emplace_back(text.substr(begin));
      return items;
    }
    items.emplace_back(text.substr(begin, comma - begin));
    begin = comma + 1;
  }
}

std::string answers_text(const std::vector<RtdeSetupAnswer>& answers) {
  std::string text;
  for (const auto& answer : answers) {
    if (!text.empty()) text += ',';
    if (const auto* type = std::get_if<RtdeType>(&answer))
      text += rtde_type_name(*type);
    else
      text += std::get<RtdeFieldRefusal>(answer) == RtdeFieldRefusal::NotFound ? kNotFound : kInUse;
  }
  return text;
}

std::vector<RtdeSetupAnswer> parse_answers(std::string_view text) {
  std::vector<RtdeSetupAnswer> answers;
  for (const auto& item : split_list(text)) {
    if (item == kNotFound) {
      answers.emplace_back(RtdeFieldRefusal::NotFound);
    } else if (item == kInUse) {
      answers.emplace_back(RtdeFieldRefusal::InUse);
    } else if (const auto type = parse_rtde_type(item)) {
      answers.emplace_back(*type);
    } else {
      throw RtdeMalformedPackage("RTDE setup reply: unknown type name \"" + item + "\"");
    }
  }
  return answers;
}

std::vector<std::uint8_t> framed(RtdePackageType type, const std::vector<std::uint8_t>& payload) {
  return encode_rtde_frame(type, payload);
}

// Protocol 2 in both directions, and protocol 1 from the client.
void put_full_text_message(std::vector<std::uint8_t>& out, const RtdeTextMessage& message) {
  put_short_text(out, message.message, "message");
  put_short_text(out, message.source, "source");
  out.push_back(static_cast<std::uint8_t>(message.level));
}

RtdeTextMessage take_full_text_message(ByteReader& reader) {
  RtdeTextMessage message;
  message.message = reader.text(reader.get<std::uint8_t>("message length"), "message");
  message.source = reader.text(reader.get<std::uint8_t>("source length"), "source");
  message.level = static_cast<RtdeTextLevel>(reader.get<std::uint8_t>("warning level"));
  reader.expect_end("TEXT_MESSAGE");
  return message;
}

bool take_accepted(ByteReader& reader, std::string_view package) {
  const bool accepted = reader.get<std::uint8_t>("accepted flag") != 0;
  reader.expect_end(package);
  return accepted;
}

}  // namespace

std::vector<std::uint8_t> encode_rtde_frame(RtdePackageType type, std::span<const std::uint8_t> payload) {
  const std::size_t size = kRtdeHeaderSize + payload.size();
  if (size > kRtdeMaxPackageSize)
    throw std::invalid_argument("RTDE package " + type_label(type) + " would be " + std::to_string(size) +
                                " bytes, at most 65535 fit");
  std::vector<std::uint8_t> out;
  out.reserve(size);
  put_be(out, static_cast<std::uint16_t>(size));
  out.push_back(static_cast<std::uint8_t>(type));
  out.insert(out.end(), payload.begin(), payload.end());
  return out;
}

RtdeFrame decode_rtde_frame(std::span<const std::uint8_t> bytes) {
  RtdeFrameReader reader;
  reader.feed(bytes);
  auto frame = reader.next();
  if (!frame)
    throw RtdeMalformedPackage("RTDE: truncated package (" + std::to_string(bytes.size()) +
                               " bytes, fewer than its size field says)");
  if (reader.buffered() != 0)
    throw RtdeMalformedPackage("RTDE: " + std::to_string(reader.buffered()) + " bytes beyond the package's size field");
  return std::move(*frame);
}

void RtdeFrameReader::feed(std::span<const std::uint8_t> bytes) {
  // Compact only when the consumed prefix dominates, so that a burst costs O(bytes).
  if (consumed_ > 0 && consumed_ >= buffer_.size() / 2) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(consumed_));
    consumed_ = 0;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
}

std::optional<RtdeFrame> RtdeFrameReader::next() {
  if (buffered() < kRtdeHeaderSize) return std::nullopt;
  const auto* head = buffer_.data() + consumed_;
  const std::size_t size = (std::size_t{head[0]} << 8) | head[1];
  if (size < kRtdeHeaderSize)
    throw RtdeMalformedPackage("RTDE: package size field " + std::to_string(size) +
                               " is smaller than the 3-byte header it includes");
  if (!known_type(head[2]))
    throw RtdeMalformedPackage("RTDE: unknown package type " + std::to_string(head[2]));
  if (buffered() < size) return std::nullopt;
  RtdeFrame frame{static_cast<RtdePackageType>(head[2]),
                  std::vector<std::uint8_t>(head + kRtdeHeaderSize, head + size)};
  consumed_ += size;
  return frame;
}

std::vector<std::uint8_t> encode_client_package(const RtdeClientPackage& package, RtdeProtocol protocol) {
  std::vector<std::uint8_t> payload;
  return std::visit(
      [&](const auto& p) -> std::vector<std::uint8_t> {
        using P = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<P, RtdeRequestProtocolVersion>) {
          put_be(payload, p.version);
          return framed(RtdePackageType::RequestProtocolVersion, payload);
        } else if constexpr (std::is_same_v<P, RtdeGetUrcontrolVersion>) {
          return framed(RtdePackageType::GetUrcontrolVersion, payload);
        } else if constexpr (std::is_same_v<P, RtdeTextMessage>) {
          put_full_text_message(payload, p);
          return framed(RtdePackageType::TextMessage, payload);
        } else if constexpr (std::is_same_v<P, RtdeSetupOutputs>) {
          if (protocol == RtdeProtocol::V2) put_be(payload, p.frequency);
          put_text(payload, joined_names(p.names));
          return framed(RtdePackageType::SetupOutputs, payload);
        } else if constexpr (std::is_same_v<P, RtdeSetupInputs>) {
          put_text(payload, joined_names(p.names));
          return framed(RtdePackageType::SetupInputs, payload);
        } else if constexpr (std::is_same_v<P, RtdeStart>) {
          return framed(RtdePackageType::Start, payload);
        } else if constexpr (std::is_same_v<P, RtdePause>) {
          return framed(RtdePackageType::Pause, payload);
        } else {
          static_assert(std::is_same_v<P, RtdeDataPackage>);
          // Input packages carry the recipe id under both protocols.
          if (!p.recipe_id) throw std::invalid_argument("RTDE input data package without a recipe id");
          payload.push_back(*p.recipe_id);
          payload.insert(payload.end(), p.values.begin(), p.values.end());
          return framed(RtdePackageType::DataPackage, payload);
        }
      },
      package);
}

std::vector<std::uint8_t> encode_controller_package(const RtdeControllerPackage& package, RtdeProtocol protocol) {
  std::vector<std::uint8_t> payload;
  const bool v2 = protocol == RtdeProtocol::V2;
  return std::visit(
      [&](const auto& p) -> std::vector<std::uint8_t> {
        using P = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<P, RtdeProtocolVersionReply>) {
          payload.push_back(p.accepted ? 1 : 0);
          return framed(RtdePackageType::RequestProtocolVersion, payload);
        } else if constexpr (std::is_same_v<P, RtdeControllerVersion>) {
          put_be(payload, p.major);
          put_be(payload, p.minor);
          put_be(payload, p.bugfix);
          put_be(payload, p.build);
          return framed(RtdePackageType::GetUrcontrolVersion, payload);
        } else if constexpr (std::is_same_v<P, RtdeTextMessage>) {
          if (v2) {
            put_full_text_message(payload, p);
          } else {
            payload.push_back(static_cast<std::uint8_t>(p.level));
            put_text(payload, p.message);
          }
          return framed(RtdePackageType::TextMessage, payload);
        } else if constexpr (std::is_same_v<P, RtdeSetupOutputsReply>) {
          if (v2) {
            if (!p.recipe_id) throw std::invalid_argument("RTDE protocol 2 SETUP_OUTPUTS reply without a recipe id");
            payload.push_back(*p.recipe_id);
          }
          put_text(payload, answers_text(p.answers));
          return framed(RtdePackageType::SetupOutputs, payload);
        } else if constexpr (std::is_same_v<P, RtdeSetupInputsReply>) {
          payload.push_back(p.recipe_id);
          put_text(payload, answers_text(p.answers));
          return framed(RtdePackageType::SetupInputs, payload);
        } else if constexpr (std::is_same_v<P, RtdeStartReply>) {
          payload.push_back(p.accepted ? 1 : 0);
          return framed(RtdePackageType::Start, payload);
        } else if constexpr (std::is_same_v<P, RtdePauseReply>) {
          payload.push_back(p.accepted ? 1 : 0);
          return framed(RtdePackageType::Pause, payload);
        } else {
          static_assert(std::is_same_v<P, RtdeDataPackage>);
          if (v2) {
            if (!p.recipe_id) throw std::invalid_argument("RTDE protocol 2 output data package without a recipe id");
            payload.push_back(*p.recipe_id);
          }
          payload.insert(payload.end(), p.values.begin(), p.values.end());
          return framed(RtdePackageType::DataPackage, payload);
        }
      },
      package);
}

RtdeClientPackage decode_client_package(const RtdeFrame& frame, RtdeProtocol protocol) {
  ByteReader reader(frame.payload);
  switch (frame.type) {
    case RtdePackageType::RequestProtocolVersion: {
      const auto version = reader.get<std::uint16_t>("protocol version");
      reader.expect_end("REQUEST_PROTOCOL_VERSION");
      return RtdeRequestProtocolVersion{version};
    }
    case RtdePackageType::GetUrcontrolVersion:
      reader.expect_end("GET_URCONTROL_VERSION request");
      return RtdeGetUrcontrolVersion{};
    case RtdePackageType::TextMessage:
      return take_full_text_message(reader);
    case RtdePackageType::SetupOutputs: {
      RtdeSetupOutputs setup{0.0, {}};
      if (protocol == RtdeProtocol::V2) setup.frequency = reader.get<double>("output frequency");
      setup.names = split_list(reader.rest());
      return setup;
    }
    case RtdePackageType::SetupInputs:
      return RtdeSetupInputs{split_list(reader.rest())};
    case RtdePackageType::Start:
      reader.expect_end("CONTROL_PACKAGE_START request");
      return RtdeStart{};
    case RtdePackageType::Pause:
      reader.expect_end("CONTROL_PACKAGE_PAUSE request");
      return RtdePause{};
    case RtdePackageType::DataPackage: {
      RtdeDataPackage data;
      data.recipe_id = reader.get<std::uint8_t>("recipe id");
      data.values.assign(frame.payload.begin() + 1, frame.payload.end());
      return data;
    }
  }
  throw RtdeMalformedPackage("RTDE: unknown package type");
}

RtdeControllerPackage decode_controller_package(const RtdeFrame& frame, RtdeProtocol protocol) {
  ByteReader reader(frame.payload);
  const bool v2 = protocol == RtdeProtocol::V2;
  switch (frame.type) {
    case RtdePackageType::RequestProtocolVersion:
      return RtdeProtocolVersionReply{take_accepted(reader, "REQUEST_PROTOCOL_VERSION reply")};
    case RtdePackageType::GetUrcontrolVersion: {
      RtdeControllerVersion version{};
      version.major = reader.get<std::uint32_t>("major version");
      version.minor = reader.get<std::uint32_t>("minor version");
      version.bugfix = reader.get<std::uint32_t>("bugfix version");
      version.build = reader.get<std::uint32_t>("build number");
      reader.expect_end("GET_URCONTROL_VERSION reply");
      return version;
    }
    case RtdePackageType::TextMessage: {
      if (v2) return take_full_text_message(reader);
      RtdeTextMessage message;
      message.level = static_cast<RtdeTextLevel>(reader.get<std::uint8_t>("message type"));
      message.message = reader.rest();
      return message;
    }
    case RtdePackageType::SetupOutputs: {
      RtdeSetupOutputsReply reply;
      if (v2) reply.recipe_id = reader.get<std::uint8_t>("output recipe id");
      reply.answers = parse_answers(reader.rest());
      return reply;
    }
    case RtdePackageType::SetupInputs: {
      RtdeSetupInputsReply reply{};
      reply.recipe_id = reader.get<std::uint8_t>("input recipe id");
      reply.answers = parse_answers(reader.rest());
      return reply;
    }
    case RtdePackageType::Start:
      return RtdeStartReply{take_accepted(reader, "CONTROL_PACKAGE_START reply")};
    case RtdePackageType::Pause:
      return RtdePauseReply{take_accepted(reader, "CONTROL_PACKAGE_PAUSE reply")};
    case RtdePackageType::DataPackage: {
      RtdeDataPackage data;
      std::size_t offset = 0;
      if (v2) {
        data.recipe_id = reader.get<std::uint8_t>("recipe id");
        offset = 1;
      }
      data.values.assign(frame.payload.begin() + static_cast<std::ptrdiff_t>(offset), frame.payload.end());
      return data;
    }
  }
  throw RtdeMalformedPackage("RTDE: unknown package type");
}

}  // namespace pushmog::drivers::ur
