// Every route the service answers, in one table: the HTTP layer registers handlers for them,
// and the hooks read it to tell an unknown path (404) from a wrong method (405, with the Allow
// header), to know which routes need the bearer token, and to name routes in metrics without
// one time series per client-made path.
#pragma once

#include <array>
#include <string_view>

namespace pushmog::server {

// Whether a route needs the bearer token (when the server has one).
enum class Access {
  token,
  open,  // the probes: an orchestrator checks them without a secret, and they tell nothing
};

struct RouteSpec {
  std::string_view path;
  std::string_view allow;  // the Allow header: httplib answers HEAD with the GET handler
  Access access = Access::token;
};

inline constexpr std::string_view kPost = "POST";
inline constexpr std::string_view kGet = "GET, HEAD";

inline constexpr auto kRoutes = std::to_array<RouteSpec>({
    {"/v1/plan", kPost},
    {"/v1/render", kPost},
    {"/v1/perceive", kPost},
    {"/v1/clusters", kPost},
    {"/v1/pushes", kPost},
    {"/v1/grasps", kPost},
    {"/livez", kGet, Access::open},
    {"/readyz", kGet, Access::open},
    {"/metrics", kGet},
    {"/v1/openapi.json", kGet},
    {"/v1/version", kGet},
    // The page is static and tells nothing the OpenAPI document does not; its calls need the token.
    {"/", kGet, Access::open},
});

// The route label of requests to no known path.
inline constexpr std::string_view kUnmatchedRoute = "unmatched";

const RouteSpec* find_route(std::string_view path);
bool allows(const RouteSpec& route, std::string_view method);

// The method as a metrics label: one of the methods the HTTP layer knows, else "other".
std::string_view method_label(std::string_view method);
// A method token for which cpp-httplib has no handlers (all but GET, HEAD, POST, PUT, DELETE,
// OPTIONS and PATCH): it answers those 400 rather than 404 or 405.
bool has_no_handlers(std::string_view method);

}  // namespace pushmog::server
