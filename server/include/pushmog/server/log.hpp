// The service's log: one logfmt line per event on one stream (stderr in production), written
// whole under a lock so that lines of concurrent requests never interleave.
#pragma once

#include <initializer_list>
#include <mutex>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>

#include "pushmog/server/config.hpp"

namespace pushmog::server {

using LogField = std::pair<std::string_view, std::string_view>;

class Log {
 public:
  Log(LogLevel threshold, std::ostream& out) : threshold_(threshold), out_(out) {}

  bool enabled(LogLevel level) const { return level <= threshold_; }
  // `ts=... level=... msg=...` then the fields; values with spaces, quotes or bytes outside
  // visible ASCII are quoted and escaped, so a client's bytes cannot forge a line.
  void write(LogLevel level, std::string_view message, std::initializer_list<LogField> fields = {});

 private:
  LogLevel threshold_;
  std::mutex mutex_;
  std::ostream& out_;
};

}  // namespace pushmog::server
