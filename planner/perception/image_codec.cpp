// Image bytes in and out. The dimensions are read from the PNG or JPEG header before OpenCV
// decodes anything, so that a small file declaring a huge image is refused without the huge
// allocation, and a truncated file is told apart from one that is not an image at all.
#include <algorithm>
#include <cstring>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "pushmog/planner/perception.hpp"

namespace pushmog::perception {
namespace {

enum class Format { png, jpeg };

struct Header {
  Format format;
  std::int64_t width = 0;
  std::int64_t height = 0;
};

constexpr std::uint8_t png_signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

using Reason = PerceptionError::Reason;

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}
std::uint32_t be16(const std::uint8_t* p) { return (std::uint32_t{p[0]} << 8) | std::uint32_t{p[1]}; }

Header png_header(std::span<const std::uint8_t> bytes, const std::string& part) {
  // Signature, then the IHDR chunk: length, "IHDR", width, height.
  if (bytes.size() < 24 || std::memcmp(bytes.data() + 12, "IHDR", 4) != 0) {
    throw PerceptionError(part, Reason::unreadable, "PNG is truncated before its IHDR header");
  }
  return {Format::png, be32(bytes.data() + 16), be32(bytes.data() + 20)};
}

// A PNG is complete when its chunks run, each length within the bytes, to the IEND chunk.
// Checked before decoding: libpng reports a truncated file on stderr as well as failing.
void check_png_complete(std::span<const std::uint8_t> bytes, const std::string& part) {
  std::size_t at = 8;
  while (at + 12 <= bytes.size()) {
    const std::uint64_t length = be32(bytes.data() + at);
    if (std::memcmp(bytes.data() + at + 4, "IEND", 4) == 0) return;
    at += 12 + length;  // length, type, data, CRC
  }
  throw PerceptionError(part, Reason::unreadable, "PNG is truncated (its chunks end before IEND)");
}

// A JPEG is complete when it ends with the end-of-image marker (some writers pad after it).
void check_jpeg_complete(std::span<const std::uint8_t> bytes, const std::string& part) {
  constexpr std::size_t kPadding = 1024;
  const std::size_t from = bytes.size() > kPadding ? bytes.size() - kPadding : 0;
  for (std::size_t at = bytes.size() - 1; at > from; --at) {
    if (bytes[at - 1] == 0xFF && bytes[at] == 0xD9) return;
  }
  throw PerceptionError(part, Reason::unreadable, "JPEG is truncated (no end-of-image marker)");
}

// Walks the JPEG markers to the first start-of-frame, which holds the dimensions.
Header jpeg_header(std::span<const std::uint8_t> bytes, const std::string& part) {
  std::size_t at = 2;
  while (at + 4 <= bytes.size()) {
    if (bytes[at] != 0xFF)
      throw PerceptionError(part, Reason::unreadable,
                            "JPEG is corrupt: a marker was expected at byte " + std::to_string(at));
    const std::uint8_t marker = bytes[at + 1];
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (marker == 0xD8 || (marker >= 0xD0 && marker <= 0xD7) || marker == 0x01) {
      at += 2;
      continue;
    }
    const std::uint32_t length = be16(bytes.data() + at + 2);
    const bool start_of_frame = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (start_of_frame) {
      if (at + 9 > bytes.size()) break;
      return {Format::jpeg, be16(bytes.data() + at + 7), be16(bytes.data() + at + 5)};
    }
    if (marker == 0xD9 || marker == 0xDA) break;  // end of image or scan data before any frame
    at += 2 + length;
  }
  throw PerceptionError(part, Reason::unreadable, "JPEG is truncated before its frame header");
}

Header read_header(std::span<const std::uint8_t> bytes, const std::string& part, const ImageLimits& limits) {
  if (bytes.empty()) throw PerceptionError(part, Reason::unreadable, "image is empty (0 bytes)");
  Header header{};
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), png_signature, 8) == 0) {
    header = png_header(bytes, part);
  } else if (bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF) {
    header = jpeg_header(bytes, part);
  } else {
    throw PerceptionError(part, Reason::unreadable, "not a PNG or JPEG image");
  }
  if (header.width <= 0 || header.height <= 0) {
    throw PerceptionError(
        part, Reason::unreadable,
        "image has zero size (" + std::to_string(header.width) + "x" + std::to_string(header.height) + ")");
  }
  if (header.width > limits.max_side || header.height > limits.max_side ||
      header.width * header.height > limits.max_pixels) {
    throw PerceptionError(part, Reason::too_large,
                          "image is " + std::to_string(header.width) + "x" + std::to_string(header.height) +
                              ", over the limit of " + std::to_string(limits.max_side) + " pixels a side and " +
                              std::to_string(limits.max_pixels) + " pixels in all");
  }
  if (header.format == Format::png) {
    check_png_complete(bytes, part);
  } else {
    check_jpeg_complete(bytes, part);
  }
  return header;
}

cv::Mat decode(std::span<const std::uint8_t> bytes, int flags, const std::string& part, const Header& header) {
  // imdecode takes a non-const Mat but does not write to it.
  const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8U, const_cast<std::uint8_t*>(bytes.data()));
  cv::Mat image;
  try {
    image = cv::imdecode(buffer, flags);
  } catch (const cv::Exception& e) {
    throw PerceptionError(part, Reason::unreadable, std::string("image cannot be decoded: ") + e.err);
  }
  if (image.empty()) {
    throw PerceptionError(
        part, Reason::unreadable,
        std::string(header.format == Format::png ? "PNG" : "JPEG") + " cannot be decoded (truncated or corrupt)");
  }
  return image;
}

}  // namespace

PerceptionError::PerceptionError(std::string part, Reason reason, const std::string& message)
    : std::invalid_argument(message), part_(std::move(part)), reason_(reason) {}

ColourImage decode_colour_image(std::span<const std::uint8_t> bytes, const ImageLimits& limits) {
  const Header header = read_header(bytes, "image", limits);
  const cv::Mat decoded = decode(bytes, cv::IMREAD_COLOR, "image", header);
  ColourImage image{decoded.cols, decoded.rows, {}};
  image.bgr.assign(decoded.datastart, decoded.dataend);  // imdecode's result is continuous
  return image;
}

DepthImage decode_depth_image(std::span<const std::uint8_t> bytes, const ImageLimits& limits) {
  const Header header = read_header(bytes, "depth", limits);
  if (header.format != Format::png)
    throw PerceptionError("depth", Reason::unusable, "depth must be a 16-bit PNG, not a JPEG");
  const cv::Mat decoded = decode(bytes, cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE, "depth", header);
  if (decoded.depth() != CV_16U || decoded.channels() != 1) {
    throw PerceptionError("depth", Reason::unusable, "depth must be a 16-bit single-channel PNG");
  }
  DepthImage image{decoded.cols, decoded.rows, {}};
  image.depth.resize(static_cast<std::size_t>(decoded.cols) * static_cast<std::size_t>(decoded.rows));
  for (int r = 0; r < decoded.rows; ++r) {
    const auto* row = decoded.ptr<std::uint16_t>(r);
    std::copy(row, row + decoded.cols, image.depth.begin() + static_cast<std::ptrdiff_t>(r) * decoded.cols);
  }
  return image;
}

namespace {

std::vector<std::uint8_t> encode(const cv::Mat& image, const std::string& extension, const std::vector<int>& params) {
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(extension, image, bytes, params)) throw std::runtime_error("cannot encode " + extension);
  return bytes;
}

void check_size(std::size_t have, int width, int height, int channels) {
  if (width <= 0 || height <= 0 ||
      have != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * static_cast<std::size_t>(channels)) {
    throw std::invalid_argument("image buffer does not match its dimensions");
  }
}

}  // namespace

std::vector<std::uint8_t> encode_png(const ColourImage& image) {
  check_size(image.bgr.size(), image.width, image.height, 3);
  const cv::Mat mat(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.bgr.data()));
  return encode(mat, ".png", {cv::IMWRITE_PNG_COMPRESSION, 3});
}

std::vector<std::uint8_t> encode_png(const DepthImage& image) {
  check_size(image.depth.size(), image.width, image.height, 1);
  const cv::Mat mat(image.height, image.width, CV_16UC1, const_cast<std::uint16_t*>(image.depth.data()));
  return encode(mat, ".png", {cv::IMWRITE_PNG_COMPRESSION, 3});
}

std::vector<std::uint8_t> encode_jpeg(const ColourImage& image, int quality) {
  check_size(image.bgr.size(), image.width, image.height, 3);
  const cv::Mat mat(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.bgr.data()));
  return encode(mat, ".jpg", {cv::IMWRITE_JPEG_QUALITY, std::clamp(quality, 1, 100)});
}

}  // namespace pushmog::perception
