#include "text_io.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

namespace pushmog::cli {
namespace {

std::string reason() { return errno != 0 ? std::strerror(errno) : "I/O error"; }

}  // namespace

std::string read_text(const std::string& path) {
  errno = 0;
  if (path == "-") {
    std::ostringstream text;
    text << std::cin.rdbuf();
    if (std::cin.bad()) throw IoError("cannot read stdin: " + reason());
    return text.str();
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) throw IoError("cannot open " + path + ": " + reason());
  std::string text{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
  if (file.bad()) throw IoError("cannot read " + path + ": " + reason());
  return text;
}

void write_text(const std::string& path, const std::string& text) {
  errno = 0;
  if (path.empty()) {
    std::cout << text << std::flush;
    if (!std::cout) throw IoError("cannot write stdout: " + reason());
    return;
  }
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw IoError("cannot open " + path + " for writing: " + reason());
  file << text;
  file.close();
  if (!file) throw IoError("cannot write " + path + ": " + reason());
}

}  // namespace pushmog::cli
