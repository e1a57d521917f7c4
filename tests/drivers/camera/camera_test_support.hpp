// What the camera tests share: distinct small pictures, real files in a directory of the
// test's own (removed afterwards), and catching a CameraError to look at its reason.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pushmog/drivers/camera/camera.hpp"
#include "pushmog/planner/perception.hpp"

namespace pushmog::testing {

// A picture that differs from every other `seed`, so a replay's order shows in its pixels.
inline perception::ColourImage picture(int width, int height, int seed) {
  perception::ColourImage image{width, height, std::vector<std::uint8_t>(static_cast<std::size_t>(width * height * 3))};
  for (std::size_t i = 0; i < image.bgr.size(); ++i)
    image.bgr[i] = static_cast<std::uint8_t>((i * 7 + seed * 31) % 256);
  return image;
}

inline perception::DepthImage depth_map(int width, int height, int seed) {
  perception::DepthImage depth{width, height, std::vector<std::uint16_t>(static_cast<std::size_t>(width * height))};
  for (std::size_t i = 0; i < depth.depth.size(); ++i) depth.depth[i] = static_cast<std::uint16_t>(800 + i + seed);
  return depth;
}

// A fresh directory named after the running test, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("pushmog-" + std::string(test->test_suite_name()) + "-" + test->name() + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;  // a leftover temporary directory must not fail a passing test
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline void write_bytes(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  write_bytes(path, std::vector<std::uint8_t>(text.begin(), text.end()));
}

// The CameraError `action` throws; a test failure (and an unavailable placeholder) if none.
template <typename Action>
drivers::camera::CameraError camera_error(Action&& action) {
  try {
    action();
  } catch (const drivers::camera::CameraError& e) {
    return e;
  }
  ADD_FAILURE() << "no CameraError was thrown";
  return drivers::camera::CameraError(drivers::camera::CameraError::Reason::unavailable, "none", "none");
}

inline bool mentions(const std::exception& e, const std::string& text) {
  return std::string(e.what()).find(text) != std::string::npos;
}

}  // namespace pushmog::testing
