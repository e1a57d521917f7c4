#include "pushmog/cell/run_report.hpp"

#include <cmath>

namespace pushmog::cell {

RunReport::RunReport(std::ostream& out, std::chrono::steady_clock::time_point start) : out_(out), start_(start) {}

void RunReport::event(std::string_view name, const nlohmann::ordered_json& fields,
                      std::chrono::steady_clock::time_point now) {
  nlohmann::ordered_json line;
  line["t"] = std::round(std::chrono::duration<double>(now - start_).count() * 1e3) / 1e3;
  line["event"] = name;
  for (const auto& [key, value] : fields.items()) line[key] = value;
  out_ << line.dump() << '\n';
  out_.flush();
}

}  // namespace pushmog::cell
