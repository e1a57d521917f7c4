#include "pushmog/bench/disagreement.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace pushmog::bench {

namespace {

std::string names(const std::vector<std::size_t>& objects, const std::vector<std::string>& ids) {
  std::string out;
  for (const std::size_t i : objects) out += (out.empty() ? "" : ", ") + ids.at(i);
  return out.empty() ? "none" : out;
}

std::string moved(const std::vector<sim::ObjectMotion>& motions, const std::vector<std::string>& ids) {
  std::string out;
  char buffer[96];
  for (const sim::ObjectMotion& m : motions) {
    std::snprintf(buffer, sizeof buffer, "%s%s by %.1f mm, %.1f deg", out.empty() ? "" : "; ", ids.at(m.object).c_str(),
                  1e3 * m.displacement, m.rotation * 180.0 / std::numbers::pi);
    out += buffer;
  }
  return out;
}

}  // namespace

std::vector<std::string> disagreements(const StepRecord& record, const std::vector<std::string>& ids,
                                       const PushTolerance& tolerance) {
  std::vector<std::string> found;
  char buffer[160];
  if (const auto* push = std::get_if<sim::PushReport>(&record.outcome)) {
    const double error = planner::norm(push->displacement - push->predicted_displacement);
    if (error > tolerance.position) {
      std::snprintf(buffer, sizeof buffer, "push of %s: ended %.1f mm from the predicted pose (moved %.1f mm, predicted %.1f mm)",
                    ids.at(push->object).c_str(), 1e3 * error, 1e3 * planner::norm(push->displacement),
                    1e3 * planner::norm(push->predicted_displacement));
      found.emplace_back(buffer);
    }
    const double turn = planner::normalize_angle(push->rotation - push->predicted_rotation);
    if (std::abs(turn) > tolerance.rotation) {
      std::snprintf(buffer, sizeof buffer, "push of %s: turned %.1f deg (predicted %.1f deg)", ids.at(push->object).c_str(),
                    push->rotation * 180.0 / std::numbers::pi, push->predicted_rotation * 180.0 / std::numbers::pi);
      found.emplace_back(buffer);
    }
    if (push->tilt_after > tolerance.tilt) {
      std::snprintf(buffer, sizeof buffer, "push of %s: tipped %.1f deg from upright", ids.at(push->object).c_str(),
                    push->tilt_after * 180.0 / std::numbers::pi);
      found.emplace_back(buffer);
    }
    if (!push->disturbed.empty()) found.push_back("push moved other objects: " + moved(push->disturbed, ids));
    return found;
  }
  const auto& grasp = std::get<sim::GraspReport>(record.outcome);
  const int lifted = static_cast<int>(grasp.lifted.size());
  std::vector<std::size_t> missed, extra;
  std::set_difference(grasp.targets.begin(), grasp.targets.end(), grasp.lifted.begin(), grasp.lifted.end(),
                      std::back_inserter(missed));
  std::set_difference(grasp.lifted.begin(), grasp.lifted.end(), grasp.targets.begin(), grasp.targets.end(),
                      std::back_inserter(extra));
  if (lifted != grasp.expected_count || !missed.empty()) {
    std::snprintf(buffer, sizeof buffer, "grasp predicted to lift %d%s, lifted %d", grasp.expected_count,
                  grasp.feasible ? "" : " (planned infeasible)", lifted);
    std::string text = buffer;
    if (!missed.empty()) text += "; left behind: " + names(missed, ids);
    if (!extra.empty()) text += "; lifted unplanned: " + names(extra, ids);
    found.push_back(text);
  }
  if (!grasp.disturbed.empty()) found.push_back("grasp moved other objects: " + moved(grasp.disturbed, ids));
  return found;
}

}  // namespace pushmog::bench
