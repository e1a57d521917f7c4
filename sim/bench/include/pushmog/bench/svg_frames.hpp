// A top-down picture per executed step, so that a person can see what happened: the step drawn
// as the service draws a plan (drawing::draw_plan) over the footprints it was planned against,
// where physics left the objects after it, and the step's disagreements with its plan.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

#include "pushmog/bench/closed_loop.hpp"
#include "pushmog/drawing/figure.hpp"
#include "pushmog/planner/gripper.hpp"

namespace pushmog::bench {

class FrameError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class FrameFormat { svg, png };

// The step's plan drawn by drawing::draw_plan over the footprints it was planned against (its
// cluster, and the step alone), then a group "world": where physics left every object still on
// the table. The caption and the step's disagreements are the drawing's notes.
drawing::Figure frame_figure(const StepView& view, planner::Policy policy, int scene, const planner::Gripper& gripper);

// Writes <directory>/<policy>-scene<k>-step<nnn>.svg (or .png); creates the directory. Throws
// FrameError, also for a PNG larger than the raster limits (objects knocked far off the table).
class FrameWriter {
 public:
  FrameWriter(std::filesystem::path directory, planner::Policy policy, int scene, planner::Gripper gripper,
              FrameFormat format = FrameFormat::svg);
  void write(const StepView& view);

 private:
  std::filesystem::path directory_;
  planner::Policy policy_;
  int scene_;
  std::string prefix_;
  planner::Gripper gripper_;
  FrameFormat format_;
  int frame_ = 0;
};

}  // namespace pushmog::bench
