// Where physics did not do what the plan predicted, in words, for one executed step.
#pragma once

#include <string>
#include <vector>

#include "pushmog/bench/closed_loop.hpp"

namespace pushmog::bench {

// A push disagrees with its plan beyond these.
struct PushTolerance {
  double position = 0.002;  // m between the predicted and the real displacement
  double rotation = 0.0873; // rad (5 degrees) of turn the plan did not predict
  double tilt = 0.0873;     // rad from upright after the push
};

// Empty when the step did what was planned. `ids` names objects by world index.
std::vector<std::string> disagreements(const StepRecord& record, const std::vector<std::string>& ids,
                                       const PushTolerance& tolerance = {});

}  // namespace pushmog::bench
