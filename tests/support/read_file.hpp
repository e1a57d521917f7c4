// A test data file's bytes (empty when it cannot be read: the test's own checks then fail).
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace pushmog::testing {

inline std::string read_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace pushmog::testing
