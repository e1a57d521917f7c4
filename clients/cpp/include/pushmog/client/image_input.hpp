// An image request: what /v1/perceive and /v1/plan take as multipart/form-data. Every member
// has an initializer, so that `ImageInput{.image = png}` builds cleanly with -Wextra.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace pushmog::client {

enum class ImageType { png, jpeg };

std::string_view media_type(ImageType type);

struct ImageInput {
  // The overhead colour image, as encoded bytes (the `image` part).
  std::string image;
  ImageType image_type = ImageType::png;
  // An aligned 16-bit single-channel PNG (the `depth` part).
  std::optional<std::string> depth = std::nullopt;
  // The JSON part (`request`): calibration, perception, workspace and planning options; every
  // field of a scene request but `objects`.
  std::optional<nlohmann::json> request = std::nullopt;
};

}  // namespace pushmog::client
