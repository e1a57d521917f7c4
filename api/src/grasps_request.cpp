// `clusters` names objects by id, read against the ids of the request's objects as sent
// (object_ids.hpp).
#include "pushmog/api/grasps_request.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <unordered_map>

#include "object_ids.hpp"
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
      : ids_(request, limits), problems_(problems) {}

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
      if (const auto index = ids_.index(cluster[j], member_pointer, problems_)) {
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

  const detail::ObjectIds ids_;
  Problems& problems_;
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
