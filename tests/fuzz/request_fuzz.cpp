// libFuzzer over the service's request path, in-process: the first byte picks a route (README.md
// has which), the rest is its JSON body (for the image routes, the JSON part of a request whose
// image is a small rendered table), answered by the functions the HTTP handlers call
// (planning_routes.hpp, render_route.hpp, perception_routes.hpp) under the server's default limits, and a refusal
// turned into its problem body as the handlers turn it. What no input may cause aborts: a 500, a
// 503 other than the deadline the request set itself, a body that is not JSON, a problem that
// contradicts its status. Sanitizer findings abort by themselves.
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "perception_routes.hpp"
#include "planning_routes.hpp"
#include "render_route.hpp"
#include "pushmog/planner/perception.hpp"
#include "pushmog/planner/scene_generator.hpp"
#include "pushmog/server/config.hpp"
#include "pushmog/server/problem.hpp"
#include "pushmog/sim/scene_renderer.hpp"

namespace {

using namespace pushmog;
using Clock = std::chrono::steady_clock;

// What pushmog-server runs with unless told otherwise.
const server::ServerConfig& config() {
  static const server::ServerConfig defaults;
  return defaults;
}

// A table of four objects with its markers, as small as perception still finds them all in, so
// that an image request costs milliseconds.
const std::string& table_png() {
  static const std::string png = [] {
    planner::SceneGeneratorParams params;
    params.objects = 4;
    params.workspace = planner::Workspace{};
    sim::RenderSettings settings;
    settings.width = 160;
    settings.height = 120;
    settings.mm_per_pixel = 5.0;
    settings.supersampling = 1;
    const std::vector<std::uint8_t> bytes =
        perception::encode_png(sim::render_scene(planner::generate_scene(params), settings).colour);
    return std::string(bytes.begin(), bytes.end());
  }();
  return png;
}

std::string json_route(std::string (*answer)(std::string_view, const api::Limits&, server::Received),
                       std::string_view body) {
  return answer(body, config().limits, Clock::now());
}

std::string image_route(server::ImageAnswer (*answer)(const server::ImageParts&, const server::ImageLimitsConfig&,
                                                      server::Received),
                        std::string_view body) {
  const server::ImageParts parts{table_png(), std::nullopt, std::string(body)};
  return answer(parts, {config().limits, config().image_limits}, Clock::now()).body;
}

[[noreturn]] void fail(std::string_view path, std::string_view what, std::string_view detail) {
  std::fprintf(stderr, "request_fuzz: %.*s: %.*s\n%.*s\n", static_cast<int>(path.size()), path.data(),
               static_cast<int>(what.size()), what.data(), static_cast<int>(detail.size()), detail.data());
  std::abort();
}

// A drawing is not JSON: its bytes are checked here, and the JSON check after it passes.
std::string render_route(server::RenderFormat format, std::string_view body) {
  const server::RenderQuery query{format, format == server::RenderFormat::png ? 200.0 : 1000.0};
  const server::Picture picture = server::answer_render(body, query, config().limits, Clock::now());
  const bool drawn = format == server::RenderFormat::svg ? picture.bytes.starts_with("<svg ")
                                                         : picture.bytes.starts_with("\x89PNG\r\n\x1a\n");
  if (!drawn) fail("/v1/render", "the answer is not the drawing asked for", picture.bytes.substr(0, 200));
  return "{}";
}

struct Route {
  std::string_view path;
  std::string (*answer)(std::string_view body);
  std::uint8_t share;  // of the sixteen values of the first byte's low four bits
};

// The routes that differ in what they read or answer, /v1/plan's JSON and image forms apart. An
// image request costs as much as ten JSON ones: the image routes get a value each, so that the
// fuzzer's time goes mostly to the JSON routes.
constexpr std::array<Route, 8> kRoutes{{
    {"/v1/plan", [](std::string_view body) { return json_route(server::answer_plan, body); }, 3},
    {"/v1/render", [](std::string_view body) { return render_route(server::RenderFormat::svg, body); }, 1},
    {"/v1/clusters", [](std::string_view body) { return json_route(server::answer_clusters, body); }, 3},
    {"/v1/pushes", [](std::string_view body) { return json_route(server::answer_pushes, body); }, 3},
    {"/v1/grasps", [](std::string_view body) { return json_route(server::answer_grasps, body); }, 3},
    {"/v1/render", [](std::string_view body) { return render_route(server::RenderFormat::png, body); }, 1},
    {"/v1/perceive", [](std::string_view body) { return image_route(server::answer_perceive, body); }, 1},
    {"/v1/plan", [](std::string_view body) { return image_route(server::answer_plan_image, body); }, 1},
}};
static_assert([] {
  int shares = 0;
  for (const Route& route : kRoutes) shares += route.share;
  return shares == 16;
}());

const Route& route_of(std::uint8_t first) {
  int slot = first % 16;
  for (const Route& route : kRoutes) {
    if (slot < route.share) return route;
    slot -= route.share;
  }
  return kRoutes.back();
}

nlohmann::json parse_answer(std::string_view path, const std::string& body) {
  nlohmann::json json = nlohmann::json::parse(body, nullptr, false);
  if (json.is_discarded() || !json.is_object()) fail(path, "the answer is not a JSON object", body);
  return json;
}

// A refusal is the client's (4xx), or the deadline it set passing (503); the problem body
// says so in RFC 9457's members, and a 422 names what is wrong.
void check_problem(std::string_view path, const server::Problem& problem) {
  const bool client_error = problem.status >= 400 && problem.status < 500;
  if (!client_error && problem.kind != server::ProblemKind::deadline_exceeded) {
    fail(path, "answered " + std::to_string(problem.status), problem.log_detail + " / " + problem.detail);
  }
  const std::string text = server::problem_body(problem, path, "fuzz");
  const nlohmann::json body = parse_answer(path, text);
  const bool well_formed = body.value("status", 0) == problem.status && body.contains("type") &&
                           body.contains("title") && body.contains("errors") && body["errors"].is_array();
  if (!well_formed) fail(path, "malformed problem body", text);
  if (problem.status == 422 && body["errors"].empty()) fail(path, "a 422 that names no field", text);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view body(reinterpret_cast<const char*>(data) + 1, size - 1);
  // The server answers a larger body 413 before it reaches a route.
  if (body.size() > config().max_body_bytes) return -1;
  const Route& route = route_of(data[0]);
  try {
    parse_answer(route.path, route.answer(body));
  } catch (...) {
    check_problem(route.path, server::problem_from_exception(std::current_exception()));
  }
  return 0;
}
