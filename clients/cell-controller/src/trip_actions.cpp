#include "pushmog/cell/trip_actions.hpp"

#include <algorithm>

namespace pushmog::cell {

namespace {

CellAction move(std::string label, Point3 position, double yaw, double speed) {
  return {CellAction::Kind::move, std::move(label), position, yaw, speed, 0.0};
}

CellAction open_to(std::string label, double opening) {
  return {CellAction::Kind::open, std::move(label), {}, 0.0, 0.0, opening};
}

}  // namespace

const char* to_string(CellAction::Kind kind) {
  switch (kind) {
    case CellAction::Kind::move:
      return "move";
    case CellAction::Kind::open:
      return "open";
    case CellAction::Kind::close:
      return "close";
    case CellAction::Kind::release:
      return "release";
  }
  return "?";
}

double approach_height(const CellConfig& config, const PlanView& plan) {
  return std::max(config.heights.approach, plan.tallest() + config.heights.clearance);
}

std::vector<CellAction> push_actions(const CellConfig& config, const PushMove& push, double object_height,
                                     double approach_z, JawState& jaw) {
  const HeightConfig& h = config.heights;
  const SpeedConfig& v = config.speeds;
  jaw.yaw = nearest_jaw_yaw(push.jaw_axis, jaw.yaw);
  const double pad_tips = std::max(h.table_clearance, 0.5 * object_height - 0.5 * h.pad_height);
  return {
      open_to("push: 1 open", push.jaw_opening),
      move("push: 2 above start", {push.start.x, push.start.y, approach_z}, jaw.yaw, v.transit),
      move("push: 3 lower", {push.start.x, push.start.y, pad_tips}, jaw.yaw, v.approach),
      move("push: 4 push", {push.end.x, push.end.y, pad_tips}, jaw.yaw, v.push),
      move("push: 5 rise", {push.end.x, push.end.y, approach_z}, jaw.yaw, v.approach),
  };
}

std::vector<CellAction> grasp_actions(const CellConfig& config, const GraspMove& grasp, double approach_z,
                                      JawState& jaw) {
  const HeightConfig& h = config.heights;
  const SpeedConfig& v = config.speeds;
  jaw.yaw = nearest_jaw_yaw(grasp.jaw_axis, jaw.yaw);
  std::vector<CellAction> actions = {
      move("grasp: 1 above centre", {grasp.center.x, grasp.center.y, approach_z}, jaw.yaw, v.transit),
      open_to("grasp: 2 open", grasp.jaw_opening),
      move("grasp: 3 lower", {grasp.center.x, grasp.center.y, h.table_clearance}, jaw.yaw, v.approach),
      {CellAction::Kind::close, "grasp: 4 close", {}, 0.0, 0.0, 0.0},
  };
  for (CellAction& a : carry_actions(config, {grasp.center.x, grasp.center.y, h.table_clearance}, jaw)) {
    actions.push_back(std::move(a));
  }
  return actions;
}

std::vector<CellAction> carry_actions(const CellConfig& config, const Point3& from, JawState& jaw) {
  const HeightConfig& h = config.heights;
  const SpeedConfig& v = config.speeds;
  const planner::Vec2 bin = config.table.bin;
  return {
      move("grasp: 5 lift", {from[0], from[1], std::max(from[2], h.lift)}, jaw.yaw, v.approach),
      move("grasp: 6 carry to the bin", {bin.x, bin.y, h.carry}, jaw.yaw, v.transit),
      {CellAction::Kind::release, "grasp: 6 release", {}, 0.0, 0.0, config.gripper.open_opening},
  };
}

CellAction home_action(const CellConfig& config, JawState& jaw) {
  jaw.yaw = config.home.yaw;
  return move("home", config.home.position, jaw.yaw, config.speeds.transit);
}

std::vector<CellAction> plan_actions(const CellConfig& config, const PlanView& plan, JawState& jaw) {
  const double approach_z = approach_height(config, plan);
  std::vector<CellAction> actions;
  const auto append = [&](std::vector<CellAction> more) {
    for (CellAction& a : more) actions.push_back(std::move(a));
  };
  for (const PlanStep& step : plan.steps) {
    if (const auto* push = std::get_if<PushMove>(&step)) {
      append(push_actions(config, *push, plan.object(push->object).height, approach_z, jaw));
    } else {
      append(grasp_actions(config, std::get<GraspMove>(step), approach_z, jaw));
      actions.push_back(home_action(config, jaw));
    }
  }
  return actions;
}

nlohmann::ordered_json action_json(const CellAction& action, const TableFrame& frame) {
  nlohmann::ordered_json j;
  j["action"] = to_string(action.kind);
  j["label"] = action.label;
  if (action.kind == CellAction::Kind::move) {
    j["position"] = action.position;
    j["jaw_yaw"] = action.jaw_yaw;
    j["speed"] = action.speed;
    j["tcp_pose"] = frame.tool_pose(action.position, action.jaw_yaw);
  } else if (action.kind != CellAction::Kind::close) {
    j["opening"] = action.opening;
  }
  return j;
}

}  // namespace pushmog::cell
