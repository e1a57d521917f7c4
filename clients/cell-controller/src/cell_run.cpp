#include "pushmog/cell/cell_run.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "pushmog/cell/group_fusion.hpp"

namespace pushmog::cell {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start, Clock::time_point now) {
  return std::chrono::duration<double>(now - start).count();
}

double distance(const Point3& a, const Point3& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

constexpr int kMaxFaultsInARow = 5;

bool recoverable_later(FaultKind kind) { return kind == FaultKind::camera || kind == FaultKind::planner; }

}  // namespace

nlohmann::ordered_json summary_json(const RunSummary& s) {
  return {{"end", to_string(s.end)},
          {"reason", s.reason},
          {"trips", s.trips},
          {"objects_initial", s.objects_initial},
          {"transported", s.transported},
          {"on_table", s.on_table},
          {"lost", s.lost},
          {"in_gripper", s.in_gripper},
          {"unaccounted", s.unaccounted},
          {"opt", s.opt()},
          {"expected_transported", s.expected_transported},
          {"pushes", s.pushes},
          {"empty_grasps", s.empty_grasps},
          {"reobservations", s.reobservations},
          {"replans", s.replans},
          {"not_found", s.not_found},
          {"faults", s.faults},
          {"seconds",
           {{"motion", s.motion_seconds},
            {"capture", s.capture_seconds},
            {"planning", s.planning_seconds},
            {"waiting", s.waiting_seconds}}}};
}

const char* to_string(RunEnd end) {
  switch (end) {
    case RunEnd::cleared:
      return "cleared";
    case RunEnd::trip_limit:
      return "trip_limit";
    case RunEnd::stopped:
      return "stopped";
  }
  return "?";
}

CellRun::CellRun(const CellConfig& config, CellDevices devices, RunReport& report,
                 const std::atomic<bool>* stop_requested)
    : config_(config),
      devices_(devices),
      report_(report),
      stop_requested_(stop_requested),
      frame_(config.table.to_robot) {
  jaw_.yaw = config.home.yaw;
  approach_z_ = config.heights.approach;
}

int CellRun::current_trip() const { return summary_.trips + (pending_ && pending_->trip == 0 ? 1 : 0); }

void CellRun::report(std::string_view event, const nlohmann::ordered_json& fields) {
  report_.event(event, fields, devices_.clock.now());
}

void CellRun::report_fault(const CellFault& fault, std::string_view resolution) {
  ++summary_.faults;
  report("fault", {{"kind", to_string(fault.kind())},
                   {"message", fault.what()},
                   {"during", current_action_},
                   {"trip", current_trip()},
                   {"resolution", resolution}});
}

RunSummary CellRun::run() {
  report("start", {{"planner", config_.planner.url},
                   {"policy", config_.planner.policy},
                   {"input", config_.planner.input == PlanInput::image ? "image" : "object-map"},
                   {"reobserve", config_.run.reobserve},
                   {"robot", config_.robot.host},
                   {"gripper", config_.gripper.device},
                   {"camera", config_.camera.source}});
  int trip_limit = config_.run.max_trips;
  bool activated = false;
  int faults_in_a_row = 0;
  for (;;) {
    try {
      if (!activated) {
        current_action_ = "activate gripper";
        devices_.gripper.activate();
        activated = true;
        execute({CellAction::Kind::open, "open", {}, 0.0, 0.0, config_.gripper.open_opening});
        execute(home_action(config_, jaw_));
      }
      const PlannedTable table = look();
      PlanView plan;
      try {
        plan = read_plan(table.plan, table.objects);
      } catch (const PlanFormatError& e) {
        throw CellFault(FaultKind::planner_refused, std::string("unreadable plan: ") + e.what());
      }
      const int count = static_cast<int>(plan.objects.size());
      settle(count);
      if (!seen_table_) {
        seen_table_ = true;
        summary_.objects_initial = count;
        if (trip_limit == 0) trip_limit = 3 * count;
      }
      report("plan", {{"trip", summary_.trips + 1},
                      {"objects", count},
                      {"clusters", plan.clusters},
                      {"expected_opt", plan.expected_opt},
                      {"planning_ms", plan.planning_ms},
                      {"perceived_by", table.perceived_by_service ? "service" : "controller"},
                      {"request_id", table.request_id}});
      if (count == 0) return finish(RunEnd::cleared, "");
      if (summary_.trips >= trip_limit) return finish(RunEnd::trip_limit, "");
      execute_trip(plan);
      faults_in_a_row = 0;
    } catch (const CellFault& fault) {
      // A fault that comes back after every recovery would loop for ever without a trip.
      if (++faults_in_a_row > kMaxFaultsInARow) {
        report_fault(fault, "stop: too many faults in a row");
        return finish(RunEnd::stopped, std::string(to_string(fault.kind())) + ": " + fault.what());
      }
      if (!recover(fault)) return finish(RunEnd::stopped, std::string(to_string(fault.kind())) + ": " + fault.what());
    } catch (const std::exception& e) {
      // Not a fault of the cell's but a defect here: the arm is stopped all the same.
      const CellFault fault(FaultKind::internal, e.what());
      report_fault(fault, "stop");
      return finish(RunEnd::stopped, std::string("internal: ") + e.what());
    }
  }
}

template <typename Attempt>
auto CellRun::retried(Attempt&& attempt) -> decltype(attempt()) {
  int camera_retries = 0;
  int planner_retries = 0;
  for (;;) {
    if (stop_requested_ != nullptr && stop_requested_->load()) throw CellFault(FaultKind::interrupted, "stop requested");
    try {
      return attempt();
    } catch (const CellFault& fault) {
      // Each retry takes a new picture: a frame the service could not use may be followed by a
      // good one, and the table does not change while the arm is home.
      if (fault.kind() == FaultKind::camera && camera_retries < config_.camera.retries) {
        report_fault(fault, "retry");
        devices_.clock.sleep_for(config_.camera.retry_delay);
        ++camera_retries;
      } else if (fault.kind() == FaultKind::planner && planner_retries < config_.planner.retries) {
        report_fault(fault, "retry");
        devices_.clock.sleep_for(config_.planner.retry_delay * (1 << std::min(planner_retries, 4)));
        ++planner_retries;
      } else {
        throw;
      }
    }
  }
}

drivers::camera::Frame CellRun::capture() {
  current_action_ = "capture";
  const auto start = devices_.clock.now();
  drivers::camera::Frame frame = devices_.camera.capture();
  summary_.capture_seconds += seconds_since(start, devices_.clock.now());
  return frame;
}

PlannedTable CellRun::look() {
  return retried([&] {
    const drivers::camera::Frame frame = capture();
    current_action_ = "plan";
    const auto start = devices_.clock.now();
    PlannedTable table = devices_.planner.plan(frame);
    summary_.planning_seconds += seconds_since(start, devices_.clock.now());
    return table;
  });
}

void CellRun::settle(int on_table_now, bool in_gripper) {
  summary_.on_table = on_table_now;
  if (!pending_) return;
  const PendingTrip trip = *pending_;
  pending_.reset();
  const int removed = std::max(trip.before - on_table_now, 0);
  if (in_gripper) {
    summary_.in_gripper += removed;
    report("in_gripper", {{"trip", trip.trip}, {"objects", removed}});
    return;
  }
  const int transported = trip.held ? removed : 0;
  summary_.transported += transported;
  summary_.lost += removed - transported;
  if (trip.trip == 0) {
    if (removed > 0) {
      report("lost", {{"objects", removed}, {"during", trip.replanned ? "the pushes of a re-planned trip" : "interrupted trip"}});
    }
    return;
  }
  if (transported == 0) ++summary_.empty_grasps;
  report("trip", {{"trip", trip.trip},
                  {"expected_count", trip.expected},
                  {"held_at_bin", trip.held},
                  {"removed", removed},
                  {"transported", transported},
                  {"lost", removed - transported},
                  {"on_table", on_table_now}});
}

void CellRun::execute_trip(const PlanView& plan) {
  approach_z_ = approach_height(config_, plan);
  pending_ = PendingTrip{0, static_cast<int>(plan.objects.size()), 0, false, false};
  std::map<std::string, PredictedObject> pushed_to;  // where the plan has each pushed object now
  for (const PlanStep& step : plan.first_trip()) {
    const auto start = devices_.clock.now();
    if (const auto* push = std::get_if<PushMove>(&step)) {
      for (const CellAction& a : push_actions(config_, *push, plan.object(push->object).height, approach_z_, jaw_)) {
        execute(a);
      }
      ++summary_.pushes;
      pushed_to[push->object] = {push->object, push->predicted_position, push->end - push->start};
      report("push", {{"trip", current_trip()},
                      {"object", push->object},
                      {"start", {push->start.x, push->start.y}},
                      {"end", {push->end.x, push->end.y}},
                      {"predicted_position", {push->predicted_position.x, push->predicted_position.y}},
                      {"seconds", seconds_since(start, devices_.clock.now())}});
      continue;
    }
    const auto& grasp = std::get<GraspMove>(step);
    TripGrasp trip_grasp{grasp, false};
    if (!pushed_to.empty() && config_.run.reobserve) {
      std::vector<PredictedObject> group;
      for (const std::string& id : grasp.objects) {
        const auto moved = pushed_to.find(id);
        group.push_back(moved != pushed_to.end() ? moved->second : PredictedObject{id, plan.object(id).centroid, {}});
      }
      const std::optional<TripGrasp> seen = grasp_as_seen(grasp, group);
      if (!seen) {
        pending_->replanned = true;
        may_replan_ = false;
        return;  // home already, where the next plan's image is taken
      }
      trip_grasp = *seen;
    }
    make_grasp(trip_grasp);
    report("carried", {{"trip", summary_.trips},
                       {"held_at_bin", pending_->held},
                       {"seconds", seconds_since(start, devices_.clock.now())}});
    break;
  }
  may_replan_ = true;
  execute(home_action(config_, jaw_));
}

std::optional<CellRun::TripGrasp> CellRun::grasp_as_seen(const GraspMove& planned,
                                                         const std::vector<PredictedObject>& group) {
  // Out of the camera's view (the paper's robot images the table from home).
  execute(home_action(config_, jaw_));
  struct Seen {
    SeenTable table;
    GroupMatch match;
    GroupFusion fusion;
    std::optional<PlannedTable> grasps;
  };
  const Seen seen = retried([&] {
    const drivers::camera::Frame frame = capture();
    current_action_ = "re-observe";
    auto start = devices_.clock.now();
    Seen out{devices_.planner.perceive(frame), {}, {}, std::nullopt};
    try {
      out.match = match_group(group, read_objects(out.table.objects), config_.run.match_tolerance);
      out.fusion = fuse_group(out.table.objects, out.match, group,
                              {config_.run.camera_sigma, config_.run.fusion_gate}, config_.run.prediction_sigma);
    } catch (const PlanFormatError& e) {
      throw CellFault(FaultKind::planner_refused, std::string("unreadable objects seen again: ") + e.what());
    }
    if (!out.match.found.empty()) {
      current_action_ = "plan the grasp as seen";
      std::vector<std::string> ids;
      for (const FoundObject& f : out.match.found) ids.push_back(f.seen_id);
      out.grasps = devices_.planner.grasps(out.table.objects, {ids});
    }
    summary_.planning_seconds += seconds_since(start, devices_.clock.now());
    return out;
  });
  std::optional<GraspMove> as_seen;
  double planning_ms = 0.0;
  if (seen.grasps) {
    try {
      const PlanView view = read_plan(seen.grasps->plan, seen.grasps->objects);
      planning_ms = view.planning_ms;
      for (const PlanStep& step : view.steps) {
        if (const auto* g = std::get_if<GraspMove>(&step)) {
          as_seen = *g;
          break;
        }
      }
    } catch (const PlanFormatError& e) {
      throw CellFault(FaultKind::planner_refused, std::string("unreadable grasps: ") + e.what());
    }
  }
  ++summary_.reobservations;
  summary_.not_found += static_cast<int>(seen.match.missing.size());
  nlohmann::ordered_json found = nlohmann::ordered_json::array();
  for (const FoundObject& f : seen.match.found) {
    found.push_back({{"object", f.id}, {"seen", f.seen_id}, {"distance", f.distance}});
  }
  const int seen_expected = as_seen ? as_seen->expected_count : 0;
  report("reobserved", {{"trip", current_trip()},
                        {"objects", seen.table.objects.size()},
                        {"found", found},
                        {"missing", seen.match.missing},
                        {"tolerance", config_.run.match_tolerance},
                        {"fused", seen.fusion.fused},
                        {"drifted", seen.fusion.drifted},
                        {"fusion_kept_as_seen", seen.fusion.kept_as_seen},
                        {"planned_expected", planned.expected_count},
                        {"seen_expected", seen_expected},
                        {"grasp", as_seen ? nlohmann::ordered_json(as_seen->objects) : nlohmann::ordered_json()},
                        {"planning_ms", planning_ms},
                        {"perceived_by", seen.table.perceived_by_service ? "service" : "controller"},
                        {"request_id", seen.table.request_id},
                        {"grasps_request_id", seen.grasps ? seen.grasps->request_id : ""}});
  if (seen_expected < planned.expected_count && may_replan_) {
    ++summary_.replans;
    report("replan", {{"trip", current_trip()},
                      {"reason", seen.match.missing.empty() ? "the grasp as seen takes fewer than the plan's"
                                                            : "objects of the group not found"},
                      {"planned_expected", planned.expected_count},
                      {"seen_expected", seen_expected},
                      {"objects_on_table", seen.table.objects.size()}});
    return std::nullopt;
  }
  // Nothing of the group found and the fresh plan already used: the plan's grasp, as the bench
  // makes it when none of its targets is seen.
  if (!as_seen) return TripGrasp{planned, false};
  return TripGrasp{*as_seen, true};
}

void CellRun::make_grasp(const TripGrasp& trip_grasp) {
  const GraspMove& grasp = trip_grasp.grasp;
  pending_->expected = grasp.expected_count;
  GripOutcome closed;
  for (const CellAction& a : grasp_actions(config_, grasp, approach_z_, jaw_)) {
    if (a.kind == CellAction::Kind::close) {
      pending_->trip = ++summary_.trips;
      summary_.expected_transported += grasp.expected_count;
      closed = execute(a);
      report("grasp", {{"trip", summary_.trips},
                       {"objects", grasp.objects},
                       {"expected_count", grasp.expected_count},
                       {"as_seen", trip_grasp.as_seen},
                       {"object_detected", closed.object},
                       {"opening", closed.opening}});
      if (!closed.object) break;
      continue;
    }
    if (a.kind == CellAction::Kind::release) pending_->held = devices_.gripper.holding();
    execute(a);
  }
  if (!closed.object) {
    execute({CellAction::Kind::open, "grasp: empty, open", {}, 0.0, 0.0, config_.gripper.open_opening});
    execute({CellAction::Kind::move, "grasp: empty, rise", {grasp.center.x, grasp.center.y, approach_z_}, jaw_.yaw,
             config_.speeds.approach, 0.0});
  }
}

GripOutcome CellRun::execute(const CellAction& action) {
  if (stop_requested_ != nullptr && stop_requested_->load()) {
    throw CellFault(FaultKind::interrupted, "stop requested before " + action.label);
  }
  current_action_ = action.label;
  nlohmann::ordered_json line = action_json(action, frame_);
  line["trip"] = current_trip();
  report("action", line);
  const auto start = devices_.clock.now();
  GripOutcome outcome;
  switch (action.kind) {
    case CellAction::Kind::move: {
      const Point3 target = frame_.to_base(action.position);
      if (!box_contains(config_.safety.box, target)) {
        throw CellFault(FaultKind::unsafe_target, action.label + ": target (" + std::to_string(target[0]) + ", " +
                                                      std::to_string(target[1]) + ", " + std::to_string(target[2]) +
                                                      ") in the base frame is outside the safety box; not sent");
      }
      const drivers::ur::Vector6d here = devices_.arm.tcp_pose();
      const double way = distance({here[0], here[1], here[2]}, target);
      const double expected = way / action.speed + action.speed / config_.speeds.acceleration + 0.5;
      const auto timeout = std::chrono::milliseconds(std::llround(expected * 1e3)) + config_.run.motion_timeout_margin;
      devices_.arm.move_l(frame_.tool_pose(action.position, action.jaw_yaw), action.speed,
                          config_.speeds.acceleration, timeout);
      break;
    }
    case CellAction::Kind::open:
    case CellAction::Kind::release:
      outcome = devices_.gripper.move_to(action.opening);
      break;
    case CellAction::Kind::close:
      outcome = devices_.gripper.close();
      break;
  }
  summary_.motion_seconds += seconds_since(start, devices_.clock.now());
  return outcome;
}

bool CellRun::wait_for_operator(FaultKind kind) {
  const auto start = devices_.clock.now();
  const auto deadline = start + config_.safety.operator_timeout;
  bool told = false;
  for (;;) {
    try {
      const ArmSafety safety = devices_.arm.safety();
      if (safety == ArmSafety::normal) break;
      if (kind == FaultKind::protective_stop && safety == ArmSafety::protective_stop && config_.safety.auto_unlock) {
        devices_.arm.unlock_protective_stop();
        continue;
      }
    } catch (const CellFault& refused) {
      // The controller refuses to unlock within its hold after the stop, or cannot be asked
      // right now: keep waiting until the deadline.
      if (!told) report("waiting", {{"for", "the operator"}, {"message", refused.what()}});
      told = true;
    }
    if (devices_.clock.now() >= deadline) {
      summary_.waiting_seconds += seconds_since(start, devices_.clock.now());
      return false;
    }
    devices_.clock.sleep_for(config_.safety.poll_interval);
  }
  summary_.waiting_seconds += seconds_since(start, devices_.clock.now());
  report("resumed", {{"after", to_string(kind)}, {"waited_s", seconds_since(start, devices_.clock.now())}});
  return true;
}

bool CellRun::recover(const CellFault& fault) {
  const FaultKind kind = fault.kind();
  if (kind == FaultKind::protective_stop || kind == FaultKind::emergency_stop) {
    if (config_.safety.on_safety_stop == SafetyStopPolicy::stop) {
      report_fault(fault, "stop");
      return false;
    }
    report_fault(fault, "wait for the operator");
    if (!wait_for_operator(kind)) {
      report("gave_up", {{"after", to_string(kind)}, {"reason", "the stop was not cleared in time"}});
      return false;
    }
  } else if (kind == FaultKind::arm_connection) {
    report_fault(fault, "reconnect");
    bool back = false;
    for (int attempt = 1; attempt <= config_.run.arm_reconnects && !back; ++attempt) {
      devices_.clock.sleep_for(config_.run.reconnect_delay);
      try {
        devices_.arm.reconnect();
        back = true;
      } catch (const CellFault& again) {
        report("reconnect_failed", {{"attempt", attempt}, {"message", again.what()}});
      }
    }
    if (!back) return false;
  } else if (kind == FaultKind::arm_program) {
    report_fault(fault, "restart the program");
  } else {
    report_fault(fault, recoverable_later(kind) ? "stop: retries exhausted" : "stop");
    return false;
  }
  try {
    devices_.arm.restart_program();
    retreat();
  } catch (const CellFault& during) {
    report_fault(during, "stop: fault while recovering");
    return false;
  }
  return true;
}

void CellRun::retreat() {
  const ToolInTable here = frame_.to_table(devices_.arm.tcp_pose());
  if (here.position[2] < approach_z_) {
    execute({CellAction::Kind::move, "recover: rise", {here.position[0], here.position[1], approach_z_}, jaw_.yaw,
             config_.speeds.approach, 0.0});
  }
  if (devices_.gripper.holding()) {
    for (const CellAction& a : carry_actions(config_, frame_.to_table(devices_.arm.tcp_pose()).position, jaw_)) {
      if (a.kind == CellAction::Kind::release && pending_) pending_->held = devices_.gripper.holding();
      execute(a);
    }
  } else {
    execute({CellAction::Kind::open, "recover: open", {}, 0.0, 0.0, config_.gripper.open_opening});
  }
  execute(home_action(config_, jaw_));
}

void CellRun::final_count() {
  if (!pending_) return;
  current_action_ = "final count";
  bool holding = false;
  try {
    holding = devices_.gripper.holding();
  } catch (const CellFault& e) {
    report("gripper_unknown", {{"message", e.what()}, {"assumed", "holding nothing"}});
  }
  try {
    settle(static_cast<int>(devices_.counter.count(devices_.camera.capture())), holding);
  } catch (const std::exception& e) {
    // Which of the objects the trip started with are still on the table no image can say.
    report("unaccounted", {{"trip", pending_->trip}, {"objects", pending_->before}, {"reason", e.what()}});
    summary_.unaccounted = pending_->before;
    summary_.on_table = 0;
    pending_.reset();
  }
}

RunSummary CellRun::finish(RunEnd end, std::string reason) {
  if (end == RunEnd::stopped) {
    devices_.arm.stop();
    final_count();
  }
  summary_.end = end;
  summary_.reason = std::move(reason);
  report("summary", summary_json(summary_));
  return summary_;
}

}  // namespace pushmog::cell
