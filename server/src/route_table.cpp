#include "route_table.hpp"

#include <algorithm>

namespace pushmog::server {
namespace {

// cpp-httplib 0.11.4's request-line whitelist: any other method is refused before routing.
constexpr std::array<std::string_view, 10> kHttplibMethods{"GET",     "HEAD",    "POST",  "PUT",   "DELETE",
                                                           "CONNECT", "OPTIONS", "TRACE", "PATCH", "PRI"};

}  // namespace

const RouteSpec* find_route(std::string_view path) {
  const auto found = std::find_if(kRoutes.begin(), kRoutes.end(), [&](const RouteSpec& r) { return r.path == path; });
  return found == kRoutes.end() ? nullptr : &*found;
}

bool allows(const RouteSpec& route, std::string_view method) {
  std::string_view allow = route.allow;
  while (!allow.empty()) {
    const std::size_t comma = allow.find(", ");
    if (allow.substr(0, comma) == method) return true;
    if (comma == std::string_view::npos) break;
    allow.remove_prefix(comma + 2);
  }
  return false;
}

std::string_view method_label(std::string_view method) {
  const auto found = std::find(kHttplibMethods.begin(), kHttplibMethods.end(), method);
  return found == kHttplibMethods.end() ? "other" : *found;
}

bool has_no_handlers(std::string_view method) {
  constexpr std::array<std::string_view, 7> kRoutable{"GET", "HEAD", "POST", "PUT", "DELETE", "OPTIONS", "PATCH"};
  // Method tokens of upper-case letters only, as every registered method is: anything else is
  // a request line that is simply malformed.
  const bool token = !method.empty() && method.size() <= 32 &&
                     std::all_of(method.begin(), method.end(), [](char c) { return c >= 'A' && c <= 'Z'; });
  return token && std::find(kRoutable.begin(), kRoutable.end(), method) == kRoutable.end();
}

}  // namespace pushmog::server
