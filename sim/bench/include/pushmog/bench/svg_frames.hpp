// A top-down picture per executed step (SVG), so that a person can see what happened: the
// table after the step, where the plan expected the objects before it (dashed), the jaw's planned path or pose,
// and the step's disagreements with its plan.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

#include "pushmog/bench/closed_loop.hpp"
#include "pushmog/planner/gripper.hpp"

namespace pushmog::bench {

class FrameError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes <directory>/<policy>-scene<k>-step<nnn>.svg; creates the directory. Throws FrameError.
class FrameWriter {
 public:
  FrameWriter(std::filesystem::path directory, planner::Policy policy, int scene, planner::Gripper gripper);
  void write(const StepView& view);

 private:
  std::filesystem::path directory_;
  std::string prefix_;
  planner::Gripper gripper_;
  int frame_ = 0;
};

}  // namespace pushmog::bench
