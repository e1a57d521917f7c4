// The ids of a request's objects as sent, for the fields that name objects by id (a grasps
// request's clusters, a render request's plan): read from `objects` before the scene is
// validated, so that their problems are found even when some object is invalid and come in the
// same answer as the scene's.
#pragma once

#include <optional>
#include <string>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "problems.hpp"
#include "pushmog/api/limits.hpp"

namespace pushmog::api::detail {

class ObjectIds {
 public:
  ObjectIds(const nlohmann::json& request, const Limits& limits);

  // The index of the object `id` names, or nullopt with its problem added: not a string, too
  // long, unknown. When `objects` itself is unusable (its problem is the scene reader's), ids
  // cannot be told from unknown ones and none is reported.
  std::optional<int> index(const nlohmann::json& id, const std::string& pointer, Problems& problems) const;

 private:
  const Limits& limits_;
  bool known_ = false;
  // The first object with each id; a repeated id is the scene reader's problem.
  std::unordered_map<std::string, int> index_of_;
};

}  // namespace pushmog::api::detail
