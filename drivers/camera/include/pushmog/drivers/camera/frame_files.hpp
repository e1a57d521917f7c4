// Which files make up a recorded sequence: every image of a directory in name order, or the
// files a printf-style pattern numbers. Each colour image may have a depth image (16-bit PNG)
// beside it, found the same way.
#pragma once

#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

namespace pushmog::drivers::camera {

struct FrameFiles {
  std::filesystem::path colour;
  std::optional<std::filesystem::path> depth;
};

// The images of `directory` (.png, .jpg, .jpeg in any case; everything else is skipped), sorted
// by file name, so zero-padded numbers replay in order. With `depth_directory`, each image's
// depth is the file of the same name there (keeping depth in its own directory is what keeps it
// from being replayed as colour). Throws CameraError(unavailable) naming the directory when it
// cannot be listed or holds no image, and naming the file when a depth image is missing.
std::vector<FrameFiles> frames_in_directory(const std::filesystem::path& directory,
                                            const std::optional<std::filesystem::path>& depth_directory = {});

// `pattern` holds one integer conversion, %d or with a width (%4d) or zero padding (%04d); %%
// is a percent sign. The files numbered start, start + 1, ... up to the first that does not
// exist; with `depth_pattern` (numbered the same way) each must have its depth file. Throws
// std::invalid_argument for a pattern without exactly one such conversion or a negative start,
// CameraError(unavailable) when the first file or a depth file is missing.
std::vector<FrameFiles> frames_of_pattern(std::string_view pattern, std::optional<std::string_view> depth_pattern,
                                          int start = 0);

}  // namespace pushmog::drivers::camera
