#include "pushmog/sim/cell/world_summary.hpp"

namespace pushmog::sim::cell {

std::string_view fate_name(ObjectFate fate) {
  switch (fate) {
    case ObjectFate::on_table:
      return "on_table";
    case ObjectFate::in_hand:
      return "in_hand";
    case ObjectFate::in_bin:
      return "in_bin";
    case ObjectFate::dropped:
      return "dropped";
  }
  return "unknown";
}

std::array<int, kObjectFates> WorldSummary::counts() const {
  std::array<int, kObjectFates> out{};
  for (const ObjectReport& o : objects) ++out[static_cast<std::size_t>(o.fate)];
  return out;
}

nlohmann::json summary_json(const WorldSummary& summary) {
  nlohmann::json counts = nlohmann::json::object();
  const std::array<int, kObjectFates> n = summary.counts();
  for (std::size_t f = 0; f < kObjectFates; ++f) counts[std::string(fate_name(static_cast<ObjectFate>(f)))] = n[f];
  nlohmann::json objects = nlohmann::json::object();
  for (const ObjectReport& o : summary.objects) {
    objects[o.id] = {{"fate", std::string(fate_name(o.fate))}, {"position", {o.position.x, o.position.y, o.position.z}}};
  }
  return {{"time", summary.time}, {"steps", summary.steps}, {"counts", counts}, {"objects", objects}};
}

}  // namespace pushmog::sim::cell
