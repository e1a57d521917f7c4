#include "object_ids.hpp"

namespace pushmog::api::detail {

ObjectIds::ObjectIds(const nlohmann::json& request, const Limits& limits) : limits_(limits) {
  const auto objects = request.find("objects");
  known_ = objects != request.end() && objects->is_array() && objects->size() <= limits.max_objects;
  if (!known_) return;
  for (std::size_t i = 0; i < objects->size(); ++i) {
    const nlohmann::json& object = (*objects)[i];
    const auto id = object.is_object() ? object.find("id") : object.end();
    if (id != object.end() && id->is_string()) index_of_.emplace(id->get<std::string>(), static_cast<int>(i));
  }
}

std::optional<int> ObjectIds::index(const nlohmann::json& id, const std::string& pointer, Problems& problems) const {
  if (!id.is_string()) {
    problems.add(pointer, "must be an object id (a string)");
    return std::nullopt;
  }
  const auto& text = id.get_ref<const std::string&>();
  // Long text is not echoed: a problem body stays small whatever the request holds.
  if (text.size() > limits_.max_id_length) {
    problems.add(pointer, "longer than " + std::to_string(limits_.max_id_length) + " bytes");
    return std::nullopt;
  }
  if (!known_) return std::nullopt;
  const auto found = index_of_.find(text);
  if (found == index_of_.end()) {
    problems.add(pointer, "unknown object id \"" + text + "\"");
    return std::nullopt;
  }
  return found->second;
}

}  // namespace pushmog::api::detail
