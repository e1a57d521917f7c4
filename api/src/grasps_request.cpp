// `clusters` names objects by id, so it is read against the ids of the request's objects as
// sent: its problems are found even when some object is invalid, and come in the same answer
// as the scene's.
#include "pushmog/api/grasps_request.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <unordered_map>

#include "problems.hpp"
#include "pushmog/api/json_text.hpp"
#include "scene_reader.hpp"

namespace pushmog::api {
namespace {

using Json = nlohmann::json;
using detail::child;
using detail::Problems;

class ClustersReader {
 public:
  ClustersReader(const Json& request, const Limits& limits, Problems& problems)
      : limits_(limits), problems_(problems) {
    const auto objects = request.find("objects");
    ids_known_ = objects != request.end() && objects->is_array() && objects->size() <= limits.max_objects;
    if (!ids_known_) return;
    for (std::size_t i = 0; i < objects->size(); ++i) {
      const Json& object = (*objects)[i];
      const auto id = object.is_object() ? object.find("id") : object.end();
      if (id != object.end() && id->is_string()) index_of_.emplace(id->get<std::string>(), static_cast<int>(i));
    }
  }

  std::vector<std::vector<int>> read(const Json& request) {
    const auto clusters = request.find("clusters");
    if (clusters == request.end()) {
      problems_.add("/clusters", "required field missing");
      return {};
    }
    if (!clusters->is_array()) {
      problems_.add("/clusters", "must be an array of arrays of object ids");
      return {};
    }
    std::vector<std::vector<int>> result;
    result.reserve(clusters->size());
    for (std::size_t k = 0; k < clusters->size(); ++k) {
      result.push_back(read_cluster((*clusters)[k], child("/clusters", k)));
    }
    return result;
  }

 private:
  std::vector<int> read_cluster(const Json& cluster, const std::string& pointer) {
    if (!cluster.is_array()) {
      problems_.add(pointer, "must be an array of object ids");
      return {};
    }
    if (cluster.empty()) {
      problems_.add(pointer, "must name at least one object");
      return {};
    }
    std::vector<int> members;
    members.reserve(cluster.size());
    for (std::size_t j = 0; j < cluster.size(); ++j) {
      const std::string member_pointer = child(pointer, j);
      if (const auto index = object_index(cluster[j], member_pointer)) {
        const auto [first, inserted] = first_at_.emplace(*index, member_pointer);
        if (inserted) {
          members.push_back(*index);
        } else {
          problems_.add(member_pointer, "object \"" + cluster[j].get<std::string>() + "\" is already at " +
                                            first->second);
        }
      }
    }
    return members;
  }

  std::optional<int> object_index(const Json& id, const std::string& pointer) {
    if (!id.is_string()) {
      problems_.add(pointer, "must be an object id (a string)");
      return std::nullopt;
    }
    const auto& text = id.get_ref<const std::string&>();
    // Long text is not echoed: a problem body stays small whatever the request holds.
    if (text.size() > limits_.max_id_length) {
      problems_.add(pointer, "longer than " + std::to_string(limits_.max_id_length) + " bytes");
      return std::nullopt;
    }
    if (!ids_known_) return std::nullopt;
    const auto found = index_of_.find(text);
    if (found == index_of_.end()) {
      problems_.add(pointer, "unknown object id \"" + text + "\"");
      return std::nullopt;
    }
    return found->second;
  }

  const Limits& limits_;
  Problems& problems_;
  // False when `objects` is unusable: its problem is reported already, and ids cannot be told
  // from unknown ones.
  bool ids_known_ = false;
  // The first object with each id; a repeated id is the scene reader's problem.
  std::unordered_map<std::string, int> index_of_;
  std::unordered_map<int, std::string> first_at_;
};

}  // namespace

GraspsRequest parse_grasps_request(const Json& request, const Limits& limits) {
  Problems problems(limits.max_problems);
  GraspsRequest result;
  result.scene = detail::read_scene_request(request, limits, problems, {"clusters"});
  result.clusters = ClustersReader(request, limits, problems).read(request);
  problems.throw_if_any();
  return result;
}

GraspsRequest parse_grasps_request_text(std::string_view text, const Limits& limits) {
  return parse_grasps_request(parse_json_text(text, limits), limits);
}

}  // namespace pushmog::api
