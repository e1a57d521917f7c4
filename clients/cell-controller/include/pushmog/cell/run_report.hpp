// The run report: one JSON object per line, one line per action, fault and trip, and a summary
// last. Each line is written whole and flushed, so that a run that dies leaves a readable report
// of everything up to its last event.
#pragma once

#include <chrono>
#include <ostream>
#include <string_view>

#include <nlohmann/json.hpp>

namespace pushmog::cell {

class RunReport {
 public:
  RunReport(std::ostream& out, std::chrono::steady_clock::time_point start);
  // {"t": seconds since start, "event": name, ...fields}
  void event(std::string_view name, const nlohmann::ordered_json& fields,
             std::chrono::steady_clock::time_point now);

 private:
  std::ostream& out_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace pushmog::cell
