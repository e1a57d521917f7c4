// Whole files in and out, "-" meaning stdin.
#pragma once

#include <stdexcept>
#include <string>

namespace pushmog::cli {

// A file could not be read or written: exit code 1, unlike a bad request (2).
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string read_text(const std::string& path);
// Writes to stdout when `path` is empty.
void write_text(const std::string& path, const std::string& text);

}  // namespace pushmog::cli
