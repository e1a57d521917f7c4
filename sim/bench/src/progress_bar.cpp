#include "pushmog/bench/progress_bar.hpp"

#include <algorithm>
#include <cstdio>

namespace pushmog::bench {

namespace {
constexpr int kBarWidth = 30;
}

ProgressBar::ProgressBar(std::ostream& out, int units) : out_(out), units_(std::max(units, 1)) {}

void ProgressBar::update(int unit, double fraction, const std::string& label) {
  const double done = std::clamp((unit + std::clamp(fraction, 0.0, 1.0)) / units_, 0.0, 1.0);
  const int filled = static_cast<int>(done * kBarWidth);
  char line[160];
  // Trailing spaces overwrite a longer previous label.
  std::snprintf(line, sizeof line, "\r[%-*s] %3d%%  %-40s", kBarWidth, std::string(filled, '#').c_str(),
                static_cast<int>(done * 100.0), label.c_str());
  out_ << line << std::flush;
}

void ProgressBar::finish() { out_ << '\n' << std::flush; }

}  // namespace pushmog::bench
