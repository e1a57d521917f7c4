// A multipart response body (RFC 2046) split into its parts, so that a snapshot can carry the
// colour and the depth image taken together.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pushmog::drivers::camera::detail {

struct BodyPart {
  std::string name;  // the Content-Disposition name parameter, empty when it has none
  std::string content_type;
  std::string_view body;  // into the whole body given to split_multipart
};

// The boundary parameter of a multipart/* Content-Type (quoted or not); nullopt when the type
// is not multipart or has no usable boundary.
std::optional<std::string> multipart_boundary(std::string_view content_type);

// The parts between the boundary delimiters; a preamble and an epilogue are ignored. Throws
// std::invalid_argument saying what is wrong when the body is not well formed (no closing
// delimiter, a part without its blank line after the headers).
std::vector<BodyPart> split_multipart(std::string_view body, std::string_view boundary);

}  // namespace pushmog::drivers::camera::detail
