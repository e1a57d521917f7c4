// One trip of Alg. 1 as the cell executes it: the paper's five steps of a fork push and six of a
// grasp, as TCP moves in the table frame and gripper commands. Pure: the same plan and
// configuration give the same actions, which --dry-run prints and the run executes.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pushmog/cell/cell_config.hpp"
#include "pushmog/cell/plan_view.hpp"
#include "pushmog/cell/table_frame.hpp"

namespace pushmog::cell {

struct CellAction {
  enum class Kind {
    move,     // moveL of the TCP to `position` with the jaw at `jaw_yaw`, at `speed`
    open,     // the fingers to `opening`
    close,    // the fingers closed with the configured force: the grasp
    release,  // the fingers fully open over the bin
  };
  Kind kind = Kind::move;
  std::string label;  // "push: 2 lower", what the report and the dry run call it
  Point3 position{};
  double jaw_yaw = 0.0;
  double speed = 0.0;
  double opening = 0.0;
};

const char* to_string(CellAction::Kind kind);

// Where the jaw points between actions: each action list starts from it and leaves it where
// its last move put the jaw, so that the wrist turns the short way (nearest_jaw_yaw).
struct JawState {
  double yaw = 0.0;
};

// The height of moves between steps: the configured approach height, or higher when an object
// seen on the table is taller than it less the clearance.
double approach_height(const CellConfig& config, const PlanView& plan);

// 1) open to the push opening, 2) above the start, 3) lower until the pads' centre is at the
// object's mid-height (the tips no lower than the table clearance), 4) along the push to its
// end at the push speed, 5) up to the approach height.
std::vector<CellAction> push_actions(const CellConfig& config, const PushMove& push, double object_height,
                                     double approach_z, JawState& jaw);
// 1) above the centre, 2) open to the plan's opening, 3) lower to the table clearance, 4) close,
// 5) lift, 6) carry over the bin at the carry height and release.
std::vector<CellAction> grasp_actions(const CellConfig& config, const GraspMove& grasp, double approach_z,
                                      JawState& jaw);
// Steps 5 and 6 alone: from wherever the grasp stopped, back up and on to the bin.
std::vector<CellAction> carry_actions(const CellConfig& config, const Point3& from, JawState& jaw);
CellAction home_action(const CellConfig& config, JawState& jaw);

// The actions of a whole plan, every cluster's in order and home after each trip: what a dry
// run prints.
std::vector<CellAction> plan_actions(const CellConfig& config, const PlanView& plan, JawState& jaw);

// One JSON object per action, with the base-frame TCP pose of a move.
nlohmann::ordered_json action_json(const CellAction& action, const TableFrame& frame);

}  // namespace pushmog::cell
