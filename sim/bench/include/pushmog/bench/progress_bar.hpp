// A one-line progress bar on a terminal stream, redrawn in place.
#pragma once

#include <ostream>
#include <string>

namespace pushmog::bench {

class ProgressBar {
 public:
  // `units` is how many equal parts the whole run has (episodes).
  ProgressBar(std::ostream& out, int units);
  // `unit` is the one under way (0-based), `fraction` how far it is, `label` what it is.
  void update(int unit, double fraction, const std::string& label);
  void finish();

 private:
  std::ostream& out_;
  int units_;
};

}  // namespace pushmog::bench
