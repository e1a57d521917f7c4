// The service in-process: a real listener on a free loopback port, real HTTP clients.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "pushmog/api/errors.hpp"
#include "pushmog/api/openapi.hpp"
#include "pushmog/api/plan_json.hpp"
#include "pushmog/api/scene_json.hpp"
#include "pushmog/api/scene_request.hpp"
#include "pushmog/planner/perception.hpp"
#include "pushmog/planner/policy.hpp"
#include "pushmog/planner/scene.hpp"
#include "pushmog/planner/scene_generator.hpp"
#include "pushmog/server/metrics_registry.hpp"
#include "pushmog/server/problem.hpp"
#include "pushmog/server/request_id.hpp"
#include "pushmog/server/server.hpp"
#include "read_file.hpp"
#include "running_server.hpp"

namespace pushmog::server {
namespace {

using Json = nlohmann::ordered_json;
using namespace std::chrono_literals;

constexpr std::string_view kJsonType = "application/json";
constexpr std::string_view kProblemType = "application/problem+json";

using testing::read_file;

const std::string kSceneText = read_file(std::string(PUSHMOG_EXAMPLES_DIR) + "/scene-small.json");

using testing::RunningServer;
using testing::test_config;

httplib::Result post(httplib::Client& client, const std::string& path, const std::string& body,
                     const std::string& content_type = std::string(kJsonType), const httplib::Headers& headers = {}) {
  return client.Post(path.c_str(), headers, body, content_type.c_str());
}

Json parse(const std::string& text) { return Json::parse(text); }

// A plan, clusters or pushes answer without its timing, the only field that differs between
// two answers to the same request.
Json untimed(Json answer) {
  answer["metrics"].erase("planning_ms");
  return answer;
}

std::string generated_scene(int objects, std::uint64_t seed = 1) {
  planner::SceneGeneratorParams params;
  params.objects = objects;
  params.seed = seed;
  api::SceneRequest request;
  request.scene = planner::generate_scene(params);
  return api::scene_request_to_json(request).dump();
}

Json expected_plan(const std::string& request_text) {
  const api::SceneRequest request = api::parse_scene_request_text(request_text);
  const planner::Plan plan = planner::make_plan(request.scene, request.options);
  return untimed(api::plan_to_json(request.scene, plan, {0.0, request.predicted_scenes}));
}

// Checks the problem answer's status, type, headers and the fields every problem has; returns
// its body for the caller's own checks.
Json expect_problem(const httplib::Result& result, int status, const std::string& type_suffix,
                    const std::string& instance) {
  EXPECT_TRUE(result);
  if (!result) return Json::object();
  EXPECT_EQ(result->status, status);
  EXPECT_EQ(result->get_header_value("Content-Type"), kProblemType);
  const Json body = parse(result->body);
  EXPECT_EQ(body.at("type"), "https://pushmog.dev/problems/" + type_suffix);
  EXPECT_EQ(body.at("status"), status);
  EXPECT_FALSE(body.at("title").get<std::string>().empty());
  EXPECT_EQ(body.at("instance"), instance);
  EXPECT_EQ(body.at("request_id"), result->get_header_value("X-Request-ID"));
  EXPECT_TRUE(body.at("errors").is_array());
  return body;
}

std::vector<std::pair<std::string, std::string>> pointers(const Json& problem) {
  std::vector<std::pair<std::string, std::string>> list;
  for (const Json& error : problem.at("errors")) list.emplace_back(error.at("pointer"), error.at("message"));
  return list;
}

// ---------------------------------------------------------------------------------------
// Planning routes

TEST(PlanRoute, AnswersThePlanThePlannerMakes) {
  RunningServer running;
  httplib::Client client = running.client();
  const auto result = post(client, "/v1/plan", kSceneText);
  ASSERT_TRUE(result);
  EXPECT_EQ(result->status, 200);
  EXPECT_EQ(result->get_header_value("Content-Type"), kJsonType);
  const Json answer = parse(result->body);
  EXPECT_GE(answer.at("metrics").at("planning_ms").get<double>(), 0.0);
  EXPECT_EQ(untimed(answer).dump(), expected_plan(kSceneText).dump());
  EXPECT_EQ(answer.at("steps").size(), 3u);  // the example: one push, two grasps
}

TEST(PlanRoute, ContentTypeParametersAreAccepted) {
  RunningServer running;
  httplib::Client client = running.client();
  const auto result = post(client, "/v1/plan", kSceneText, "Application/JSON; charset=utf-8");
  ASSERT_TRUE(result);
  EXPECT_EQ(result->status, 200);
}

TEST(PlanRoute, PredictedScenesAreWritten) {
  RunningServer running;
  httplib::Client client = running.client();
  Json request = parse(kSceneText);
  request["options"]["predicted_scenes"] = true;
  const auto result = post(client, "/v1/plan", request.dump());
  ASSERT_TRUE(result);
  ASSERT_EQ(result->status, 200);
  const Json answer = parse(result->body);
  EXPECT_EQ(untimed(answer).dump(), expected_plan(request.dump()).dump());
  EXPECT_TRUE(answer.at("steps").at(0).contains("scene_after"));
}

TEST(ClustersRoute, AnswersThePlannersClusters) {
  RunningServer running;
  httplib::Client client = running.client();
  const auto result = post(client, "/v1/clusters", kSceneText);
  ASSERT_TRUE(result);
  ASSERT_EQ(result->status, 200);
  EXPECT_EQ(result->get_header_value("Content-Type"), kJsonType);
  const api::SceneRequest request = api::parse_scene_request_text(kSceneText);
  const Json expected = api::clusters_to_json(request.scene, request.options.policy,
                                              planner::plan_clusters(request.scene, request.options), 0.0);
  const Json answer = parse(result->body);
  EXPECT_EQ(untimed(answer).dump(), untimed(expected).dump());
  EXPECT_EQ(answer.at("clusters").at(0).at("objects"), Json::parse(R"(["a", "b"])"));
  EXPECT_FALSE(answer.contains("steps"));
}

TEST(PushesRoute, AnswersThePushStepsOfThePushMogPlan) {
  RunningServer running;
  httplib::Client client = running.client();
  Json request = parse(kSceneText);
  request["policy"] = "mog";  // pushes are push-mog's whatever the policy; the policy is echoed
  const auto result = post(client, "/v1/pushes", request.dump());
  ASSERT_TRUE(result);
  ASSERT_EQ(result->status, 200);
  const Json answer = parse(result->body);
  const Json plan = expected_plan(kSceneText);  // the example's policy is push-mog
  EXPECT_EQ(answer.at("policy"), "mog");
  EXPECT_EQ(answer.at("clusters"), plan.at("clusters"));
  ASSERT_EQ(answer.at("pushes").size(), 1u);
  EXPECT_EQ(answer.at("pushes").at(0), plan.at("steps").at(0));
  EXPECT_EQ(answer.at("metrics").at("pushes"), 1);
  EXPECT_EQ(answer.at("metrics").at("clusters"), 2);
}

TEST(PushesRoute, SingleObjectClustersHaveNoPushes) {
  RunningServer running;
  httplib::Client client = running.client();
  Json request = parse(kSceneText);
  request["policy"] = "sog";
  const auto result = post(client, "/v1/pushes", request.dump());
  ASSERT_TRUE(result);
  ASSERT_EQ(result->status, 200);
  const Json answer = parse(result->body);
  EXPECT_EQ(answer.at("policy"), "sog");
  EXPECT_EQ(answer.at("clusters").size(), 3u);
  EXPECT_TRUE(answer.at("pushes").empty());
}

TEST(GraspsRoute, AnswersGraspsForTheGivenClusters) {
  RunningServer running;
  httplib::Client client = running.client();
  Json request = parse(kSceneText);
  request["clusters"] = Json::parse(R"([["c"], ["a", "b"]])");
  const auto result = post(client, "/v1/grasps", request.dump());
  ASSERT_TRUE(result);
  ASSERT_EQ(result->status, 200);
  const api::SceneRequest scene = api::parse_scene_request_text(kSceneText);
  const planner::Plan plan = planner::plan_grasps(scene.scene, {{2}, {0, 1}}, scene.options);
  const Json answer = parse(result->body);
  EXPECT_EQ(untimed(answer).dump(), untimed(api::plan_to_json(scene.scene, plan, {})).dump());
  for (const Json& step : answer.at("steps")) EXPECT_EQ(step.at("kind"), "grasp");
  EXPECT_EQ(answer.at("clusters").at(0).at("objects"), Json::parse(R"(["c"])"));
}

TEST(GraspsRoute, BadClustersAreNamedByPointer) {
  RunningServer running;
  httplib::Client client = running.client();
  Json request = parse(kSceneText);
  request["clusters"] = Json::parse(R"([["a"], ["zz"], ["b", "a"], []])");
  const Json problem = expect_problem(post(client, "/v1/grasps", request.dump()), 422, "invalid-request", "/v1/grasps");
  EXPECT_EQ(pointers(problem), (std::vector<std::pair<std::string, std::string>>{
                                   {"/clusters/1/0", "unknown object id \"zz\""},
                                   {"/clusters/2/1", "object \"a\" is already at /clusters/0/0"},
                                   {"/clusters/3", "must name at least one object"}}));
  EXPECT_EQ(problem.at("detail"), "3 problems in the request");
}

TEST(PlanningRoutes, DeadlineTooShortForTheSceneIs503) {
  RunningServer running;
  httplib::Client client = running.client();
  Json request = parse(generated_scene(2000));
  request["deadline_ms"] = 1;
  for (const char* path : {"/v1/plan", "/v1/pushes", "/v1/clusters"}) {
    const Json problem = expect_problem(post(client, path, request.dump()), 503, "deadline-exceeded", path);
    EXPECT_NE(problem.at("detail").get<std::string>().find("deadline_ms"), std::string::npos);
  }
}

TEST(PlanningRoutes, GenerousDeadlineStillPlans) {
  RunningServer running;
  httplib::Client client = running.client();
  Json request = parse(kSceneText);
  request["deadline_ms"] = 60'000;
  const auto result = post(client, "/v1/plan", request.dump());
  ASSERT_TRUE(result);
  ASSERT_EQ(result->status, 200);
  EXPECT_EQ(untimed(parse(result->body)).dump(), expected_plan(kSceneText).dump());
}

TEST(PlanningRoutes, ConcurrentClientsGetTheirOwnPlans) {
  RunningServer running;
  constexpr int kClients = 8;
  std::vector<std::string> scenes;
  std::vector<std::string> alone;  // each scene's answer with no other request running
  for (int k = 0; k < kClients; ++k) {
    scenes.push_back(generated_scene(34, static_cast<std::uint64_t>(k % 4 + 1)));
    httplib::Client client = running.client();
    const auto result = post(client, "/v1/plan", scenes.back());
    ASSERT_TRUE(result);
    ASSERT_EQ(result->status, 200);
    alone.push_back(untimed(parse(result->body)).dump());
  }
  std::vector<std::string> together(kClients);
  std::vector<std::thread> clients;
  for (int k = 0; k < kClients; ++k) {
    clients.emplace_back([&, k] {
      httplib::Client client = running.client();
      for (int round = 0; round < 3; ++round) {
        const auto result = post(client, "/v1/plan", scenes[k]);
        together[k] += result && result->status == 200 ? untimed(parse(result->body)).dump() : "failed";
      }
    });
  }
  for (std::thread& client : clients) client.join();
  for (int k = 0; k < kClients; ++k) EXPECT_EQ(together[k], alone[k] + alone[k] + alone[k]) << "client " << k;
  EXPECT_NE(alone[0], alone[1]);  // the scenes differ, so a mixed-up answer would show
}

// ---------------------------------------------------------------------------------------
// Errors

TEST(Errors, MalformedAndTruncatedJsonIs400) {
  RunningServer running;
  httplib::Client client = running.client();
  const Json truncated = expect_problem(post(client, "/v1/plan", kSceneText.substr(0, 40)), 400, "malformed-json", "/v1/plan");
  EXPECT_NE(pointers(truncated).at(0).second.find("malformed JSON at byte"), std::string::npos);
  expect_problem(post(client, "/v1/clusters", "{\"objects\": [}"), 400, "malformed-json", "/v1/clusters");
  expect_problem(post(client, "/v1/plan", ""), 400, "malformed-json", "/v1/plan");
  const Json deep = expect_problem(post(client, "/v1/plan", std::string(10'000, '[')), 400, "malformed-json", "/v1/plan");
  EXPECT_NE(deep.at("detail").get<std::string>().find("deeper than"), std::string::npos);
  const Json array = expect_problem(post(client, "/v1/pushes", "[1, 2]"), 400, "malformed-json", "/v1/pushes");
  EXPECT_EQ(pointers(array).at(0).first, "");
}

TEST(Errors, InvalidRequestIs422WithEveryPointer) {
  RunningServer running;
  httplib::Client client = running.client();
  const std::string request = R"({"objects": [
      {"id": "a", "polygon": [[0.1, 0.1], [0.2, 0.1], [0.2, "x"]], "height": 0.03},
      {"id": "b", "polygon": [[0.3, 0.1], [0.35, 0.1], [0.35, 0.15]], "height": -1}],
      "colour": "red", "deadline_ms": 0})";
  const Json problem = expect_problem(post(client, "/v1/plan", request), 422, "invalid-request", "/v1/plan");
  EXPECT_EQ(pointers(problem), (std::vector<std::pair<std::string, std::string>>{
                                   {"/colour", "unknown field"},
                                   {"/objects/0/polygon/2/1", "must be a number"},
                                   {"/objects/1/height", "must be a positive number (metres)"},
                                   {"/deadline_ms", "must be an integer in [1, 600000] (milliseconds)"}}));
  EXPECT_EQ(problem.at("detail"), "4 problems in the request");
}

TEST(Errors, ClustersFieldOnlyOnTheGraspsRoute) {
  RunningServer running;
  httplib::Client client = running.client();
  Json request = parse(kSceneText);
  request["clusters"] = Json::parse(R"([["a"]])");
  const Json problem = expect_problem(post(client, "/v1/plan", request.dump()), 422, "invalid-request", "/v1/plan");
  EXPECT_EQ(pointers(problem), (std::vector<std::pair<std::string, std::string>>{{"/clusters", "unknown field"}}));
}

TEST(Errors, LimitsFromTheConfigApply) {
  ServerConfig config = test_config();
  config.limits.max_objects = 2;
  RunningServer running(config);
  httplib::Client client = running.client();
  const Json problem = expect_problem(post(client, "/v1/plan", kSceneText), 422, "invalid-request", "/v1/plan");
  EXPECT_EQ(pointers(problem).at(0), (std::pair<std::string, std::string>{"/objects", "too many objects (3, limit 2)"}));
}

TEST(Errors, WrongOrMissingContentTypeIs415) {
  RunningServer running;
  httplib::Client client = running.client();
  const Json wrong = expect_problem(post(client, "/v1/plan", kSceneText, "text/plain"), 415, "unsupported-media-type", "/v1/plan");
  EXPECT_NE(pointers(wrong).at(0).second.find("text/plain"), std::string::npos);
  expect_problem(client.Post("/v1/plan", kSceneText, ""), 415, "unsupported-media-type", "/v1/plan");
  expect_problem(post(client, "/v1/grasps", kSceneText, "application/jsonl"), 415, "unsupported-media-type", "/v1/grasps");
  expect_problem(post(client, "/v1/plan", kSceneText, std::string(kJsonType), {{"Content-Encoding", "zstd"}}), 415,
                 "unsupported-media-type", "/v1/plan");
}

TEST(Errors, BodyOverTheLimitIs413HoweverItIsSent) {
  ServerConfig config = test_config();
  config.max_body_bytes = 1000;
  RunningServer running(config);
  const std::string body = "{\"objects\": []" + std::string(2000, ' ') + "}";
  {
    httplib::Client client = running.client();
    expect_problem(post(client, "/v1/plan", body), 413, "payload-too-large", "/v1/plan");
    // Also for a body that would not be used.
    expect_problem(post(client, "/nowhere", body), 413, "payload-too-large", "/nowhere");
  }
  {
    httplib::Client client = running.client();  // chunked: no Content-Length to check
    const auto result = client.Post(
        "/v1/plan",
        [&](std::size_t offset, httplib::DataSink& sink) {
          if (offset < body.size()) {
            sink.write(body.data() + offset, body.size() - offset);
          } else {
            sink.done();
          }
          return true;
        },
        std::string(kJsonType).c_str());
    expect_problem(result, 413, "payload-too-large", "/v1/plan");
    // The rest of the body is still in the stream: the connection must not be reused.
    ASSERT_TRUE(result);
    EXPECT_EQ(result->get_header_value("Connection"), "close");
  }
  {
    httplib::Client client = running.client();  // gzip: the spaces shrink below the limit on the wire
    client.set_compress(true);
    expect_problem(post(client, "/v1/plan", body), 413, "payload-too-large", "/v1/plan");
  }
  httplib::Client client = running.client();
  const auto small = post(client, "/v1/plan", "{\"objects\": []}");
  ASSERT_TRUE(small);
  EXPECT_EQ(small->status, 200);
}

// Writes each of `requests` on one new connection, the next once the server has answered and
// gone quiet for a moment; returns everything the server wrote.
std::string raw_exchange(int port, const std::vector<std::string>& requests) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string answer;
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0) {
    for (const std::string& request : requests) {
      if (::send(fd, request.data(), request.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(request.size())) break;
      pollfd readable{fd, POLLIN, 0};
      char buffer[4096];
      for (int wait_ms = 2000; ::poll(&readable, 1, wait_ms) > 0; wait_ms = 200) {
        const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
        if (n <= 0) break;
        answer.append(buffer, static_cast<std::size_t>(n));
      }
    }
  }
  ::close(fd);
  return answer;
}

TEST(Errors, AnOversizedBodyIsRefusedAndItsConnectionEndsBeforeItsRestIsReadAsARequest) {
  // Under cpp-httplib's own limit (the image limit) but over the JSON one: the 413 says
  // Connection: close and the server closes it, so the rest of the body is never read as the
  // connection's next request, and the request after it is not answered on it.
  ServerConfig config = test_config();
  config.max_body_bytes = 1000;
  RunningServer running(config);
  const std::string body = "{\"objects\": []" + std::string(5000, ' ') + "}";
  std::string chunked;
  for (std::size_t at = 0; at < body.size(); at += 700) {
    const std::string chunk = body.substr(at, 700);
    std::ostringstream size;
    size << std::hex << chunk.size();
    chunked += size.str() + "\r\n" + chunk + "\r\n";
  }
  chunked += "0\r\n\r\n";
  const std::string head = "POST /v1/plan HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n";
  for (const std::string& request : {head + "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body,
                                     head + "Transfer-Encoding: chunked\r\n\r\n" + chunked}) {
    const std::string answers = raw_exchange(running.port(), {request, "GET /readyz HTTP/1.1\r\nHost: t\r\n\r\n"});
    EXPECT_EQ(answers.rfind("HTTP/1.1 413", 0), 0u) << answers;
    EXPECT_NE(answers.find("Connection: close"), std::string::npos) << answers;
    EXPECT_EQ(answers.find("HTTP/1.1", 1), std::string::npos) << answers;
  }
}

TEST(Errors, BodyOnAGetClosesTheConnectionAndIsLimitedToo) {
  ServerConfig config = test_config();
  config.max_body_bytes = 1000;
  RunningServer running(config);
  httplib::Client client = running.client();
  client.set_keep_alive(true);
  httplib::Request get;
  get.method = "GET";
  get.path = "/livez";
  get.body = "{}";
  get.set_header("Content-Type", "application/json");
  const auto small = client.send(get);
  ASSERT_TRUE(small);
  EXPECT_EQ(small->status, 200);
  // cpp-httplib does not read a GET's body: left in the stream, it would be the next request.
  EXPECT_EQ(small->get_header_value("Connection"), "close");
  get.body = std::string(2000, ' ');
  expect_problem(client.send(get), 413, "payload-too-large", "/livez");
  const auto after = client.Get("/readyz");
  ASSERT_TRUE(after);
  EXPECT_EQ(after->status, 200);
}

TEST(Errors, GzipBodyUnderTheLimitIsPlanned) {
  RunningServer running;
  httplib::Client client = running.client();
  client.set_compress(true);
  const auto result = post(client, "/v1/plan", kSceneText);
  ASSERT_TRUE(result);
  ASSERT_EQ(result->status, 200);
  EXPECT_EQ(untimed(parse(result->body)).dump(), expected_plan(kSceneText).dump());
}

TEST(Errors, UnknownPathIs404) {
  RunningServer running;
  httplib::Client client = running.client();
  expect_problem(client.Get("/v2/plan"), 404, "not-found", "/v2/plan");
  expect_problem(post(client, "/plan", kSceneText), 404, "not-found", "/plan");
  expect_problem(client.Get("/index.html"), 404, "not-found", "/index.html");
}

TEST(Errors, WrongMethodIs405WithAllow) {
  RunningServer running;
  httplib::Client client = running.client();
  const auto get = client.Get("/v1/plan");
  expect_problem(get, 405, "method-not-allowed", "/v1/plan");
  EXPECT_EQ(get->get_header_value("Allow"), "POST");
  const auto post_health = post(client, "/livez", "{}");
  expect_problem(post_health, 405, "method-not-allowed", "/livez");
  EXPECT_EQ(post_health->get_header_value("Allow"), "GET, HEAD");
  const auto del = client.Delete("/v1/grasps");
  expect_problem(del, 405, "method-not-allowed", "/v1/grasps");
  EXPECT_EQ(del->get_header_value("Allow"), "POST");
}

TEST(Errors, ABadRequestDoesNotSpoilTheConnectionOrTheServer) {
  RunningServer running;
  httplib::Client client = running.client();
  client.set_keep_alive(true);  // the next request reuses the connection the bad one used
  expect_problem(post(client, "/v1/plan", kSceneText, "text/plain"), 415, "unsupported-media-type", "/v1/plan");
  expect_problem(post(client, "/v1/plan", "{\"objects\": [{]"), 400, "malformed-json", "/v1/plan");
  expect_problem(post(client, "/v1/plan", std::string(100'000, '{')), 400, "malformed-json", "/v1/plan");
  const auto good = post(client, "/v1/plan", kSceneText);
  ASSERT_TRUE(good);
  ASSERT_EQ(good->status, 200);
  EXPECT_EQ(untimed(parse(good->body)).dump(), expected_plan(kSceneText).dump());
  const auto ready = client.Get("/readyz");
  ASSERT_TRUE(ready);
  EXPECT_EQ(ready->status, 200);
}

// ---------------------------------------------------------------------------------------
// Image routes: tests/data/scene-small.png is the example scene as the simulated camera sees it
// (default markers around the default workspace), table-20 a 20-object table with depth.

const std::string kScenePng = read_file(std::string(PUSHMOG_EXAMPLES_DIR) + "/scene-small.png");
const std::string kTablePng = read_file(std::string(PUSHMOG_EXAMPLES_DIR) + "/table-20.png");
const std::string kTableDepth = read_file(std::string(PUSHMOG_EXAMPLES_DIR) + "/table-20-depth.png");

std::string as_text(const std::vector<std::uint8_t>& bytes) { return {bytes.begin(), bytes.end()}; }

// A uniform grey image: decodable, but nothing on it to calibrate by.
std::string grey_png(int width, int height) {
  perception::ColourImage image{width, height, {}};
  image.bgr.assign(static_cast<std::size_t>(width * height * 3), 128);
  return as_text(perception::encode_png(image));
}

std::string depth_png(int width, int height) {
  perception::DepthImage image{width, height, {}};
  image.depth.assign(static_cast<std::size_t>(width * height), 900);
  return as_text(perception::encode_png(image));
}

httplib::MultipartFormData part(const std::string& name, const std::string& content, const std::string& type) {
  return {name, content, name + (type == "application/json" ? ".json" : ".png"), type};
}

httplib::Result post_parts(httplib::Client& client, const std::string& path,
                           const httplib::MultipartFormDataItems& items) {
  return client.Post(path.c_str(), items);
}

planner::Vec2 centroid_of(const Json& polygon) {
  std::vector<planner::Vec2> points;
  for (const Json& p : polygon) points.push_back({p.at(0).get<double>(), p.at(1).get<double>()});
  return planner::ConvexPolygon::from_points(points).centroid();
}

TEST(PerceiveRoute, APngBodyGivesTheObjectMapAndTheCalibration) {
  RunningServer running;
  httplib::Client client = running.client();
  const auto result = post(client, "/v1/perceive", kScenePng, "image/png");
  ASSERT_TRUE(result);
  ASSERT_EQ(result->status, 200) << result->body;
  EXPECT_EQ(result->get_header_value("Content-Type"), kJsonType);
  const Json answer = parse(result->body);
  const api::SceneRequest example = api::parse_scene_request_text(kSceneText);
  ASSERT_EQ(answer.at("objects").size(), example.scene.objects.size()) << result->body;
  for (const planner::Object& truth : example.scene.objects) {
    double nearest = 1.0;
    for (const Json& object : answer.at("objects")) {
      const planner::Vec2 d = centroid_of(object.at("polygon")) - truth.polygon.centroid();
      nearest = std::min(nearest, std::hypot(d.x, d.y));
    }
    EXPECT_LT(nearest, 0.003) << truth.id;
  }
  for (const Json& object : answer.at("objects")) {
    EXPECT_GT(object.at("confidence").get<double>(), 0.5);
    EXPECT_FALSE(object.at("contour_px").empty());
  }
  const Json& calibration = answer.at("calibration");
  EXPECT_EQ(calibration.at("source"), "markers");
  EXPECT_EQ(calibration.at("marker_ids"), Json::parse("[0, 1, 2, 3]"));
  EXPECT_FALSE(calibration.at("intrinsics_given").get<bool>());
  EXPECT_LT(calibration.at("reprojection_error_px").get<double>(), 1.0);
  EXPECT_EQ(answer.at("image"), Json::parse(R"({"width": 1280, "height": 720})"));
  EXPECT_GT(answer.at("perception_ms").get<double>(), 0.0);
  EXPECT_TRUE(answer.at("rejected").empty());
  EXPECT_EQ(answer.at("workspace"), Json::parse(R"({"min": [0.0, 0.0], "max": [0.6, 0.4]})"));
}

TEST(PerceiveRoute, MultipartWithDepthAndTheJsonPart) {
  RunningServer running;
  httplib::Client client = running.client();
  const auto result = post_parts(client, "/v1/perceive",
                                 {part("image", kTablePng, "image/png"), part("depth", kTableDepth, "image/png"),
                                  part("request", R"({"policy": "mog", "perception": {"depth_scale": 0.001}})",
                                       "application/json")});
  ASSERT_TRUE(result);
  ASSERT_EQ(result->status, 200) << result->body;
  const Json answer = parse(result->body);
  // How well perception separates 20 objects is perception's own tests' business; the route
  // must hand it the depth and the JSON part.
  EXPECT_GE(answer.at("objects").size(), 15u) << result->body;
  for (const Json& object : answer.at("objects")) EXPECT_EQ(object.at("height_source"), "depth") << object.dump();
  EXPECT_EQ(answer.at("policy"), "mog");
}

TEST(PlanRoute, AnImageIsPerceivedThenPlannedAsItsSceneWouldBe) {
  RunningServer running;
  httplib::Client client = running.client();
  const auto perceived = post(client, "/v1/perceive", kScenePng, "image/png");
  ASSERT_TRUE(perceived);
  ASSERT_EQ(perceived->status, 200) << perceived->body;
  const auto planned = post_parts(client, "/v1/plan", {part("image", kScenePng, "image/png")});
  ASSERT_TRUE(planned);
  ASSERT_EQ(planned->status, 200) << planned->body;
  Json plan = parse(planned->body);
  ASSERT_TRUE(plan.contains("perceived_scene"));
  Json scene = plan.at("perceived_scene");
  Json alone = parse(perceived->body);
  scene.erase("perception_ms");
  alone.erase("perception_ms");
  EXPECT_EQ(scene.dump(), alone.dump());
  plan.erase("perceived_scene");
  // The /v1/perceive answer, posted as it is: the same plan.
  const auto reposted = post(client, "/v1/plan", perceived->body);
  ASSERT_TRUE(reposted);
  ASSERT_EQ(reposted->status, 200) << reposted->body;
  EXPECT_EQ(untimed(parse(reposted->body)).dump(), untimed(plan).dump());
  EXPECT_EQ(untimed(plan).dump(), expected_plan(perceived->body).dump());
  EXPECT_EQ(plan.at("metrics").at("trips"), 2);  // the example's plan: {a, b} after a push, then {c}
}

TEST(ImageErrors, EachBadImageIsNamedWithItsStatus) {
  RunningServer running;
  httplib::Client client = running.client();
  const std::string grey = grey_png(64, 48);
  // The first error's pointer names the part (or the field of the JSON part) to blame.
  const auto expect = [](const std::string& name, const httplib::Result& result, const std::string& path, int status,
                         const std::string& type, const std::string& pointer) {
    const Json problem = expect_problem(result, status, type, path);
    ASSERT_FALSE(problem.at("errors").empty()) << name;
    EXPECT_EQ(problem.at("errors").at(0).at("pointer"), pointer) << name << ": " << problem.dump();
    EXPECT_FALSE(problem.at("errors").at(0).at("message").get<std::string>().empty()) << name;
  };
  expect("not an image", post(client, "/v1/perceive", "hello", "image/png"), "/v1/perceive", 400, "invalid-image",
         "/image");
  expect("truncated PNG", post(client, "/v1/perceive", kScenePng.substr(0, 4000), "image/png"), "/v1/perceive", 400,
         "invalid-image", "/image");
  expect("empty", post(client, "/v1/plan", "", "image/jpeg"), "/v1/plan", 400, "invalid-image", "/image");
  expect("no markers", post(client, "/v1/perceive", grey, "image/png"), "/v1/perceive", 422, "invalid-request",
         "/calibration");
  expect("depth of another size",
         post_parts(client, "/v1/perceive",
                    {part("image", kScenePng, "image/png"), part("depth", depth_png(64, 48), "image/png")}),
         "/v1/perceive", 422, "invalid-request", "/depth");
  expect("8-bit depth",
         post_parts(client, "/v1/perceive", {part("image", kScenePng, "image/png"), part("depth", grey, "image/png")}),
         "/v1/perceive", 422, "invalid-request", "/depth");
  expect("unknown part",
         post_parts(client, "/v1/plan", {part("image", grey, "image/png"), part("colour", "red", "text/plain")}),
         "/v1/plan", 422, "invalid-request", "/colour");
  expect("no image part", post_parts(client, "/v1/perceive", {part("request", "{}", "application/json")}),
         "/v1/perceive", 422, "invalid-request", "/image");
  expect("image part of another type", post_parts(client, "/v1/perceive", {part("image", grey, "image/gif")}),
         "/v1/perceive", 415, "unsupported-media-type", "/image");
  expect("JSON to perceive", post(client, "/v1/perceive", "{}"), "/v1/perceive", 415, "unsupported-media-type", "");
  expect("malformed JSON part",
         post_parts(client, "/v1/perceive",
                    {part("image", grey, "image/png"), part("request", "{\"calibration\":", "application/json")}),
         "/v1/perceive", 400, "malformed-json", "");
  expect("bad calibration field",
         post_parts(client, "/v1/perceive",
                    {part("image", grey, "image/png"),
                     part("request", R"({"calibration": {"markers": {"size": -1}}})", "application/json")}),
         "/v1/perceive", 422, "invalid-request", "/calibration/markers/size");
  expect("multipart without a boundary", post(client, "/v1/perceive", "x", "multipart/form-data"), "/v1/perceive", 400,
         "bad-request", "");
  const auto still = post(client, "/v1/plan", kSceneText);
  ASSERT_TRUE(still);
  EXPECT_EQ(still->status, 200);
}

TEST(ImageErrors, TheImageLimitsComeFromTheConfig) {
  ServerConfig config = test_config();
  config.max_image_bytes = 100'000;
  config.image_limits.max_side = 640;
  RunningServer running(config);
  httplib::Client client = running.client();
  const auto large = post(client, "/v1/perceive", kScenePng, "image/png");
  expect_problem(large, 413, "payload-too-large", "/v1/perceive");
  ASSERT_TRUE(large);
  EXPECT_EQ(large->get_header_value("Connection"), "close");
  const Json wide = expect_problem(post(client, "/v1/perceive", grey_png(641, 10), "image/png"), 413,
                                   "payload-too-large", "/v1/perceive");
  EXPECT_EQ(pointers(wide).at(0).first, "/image");
  EXPECT_NE(pointers(wide).at(0).second.find("641x10"), std::string::npos) << wide.dump();
  // The JSON body keeps its own, smaller limit.
  config.max_body_bytes = 1000;
  RunningServer json_limited(config);
  httplib::Client other = json_limited.client();
  expect_problem(post(other, "/v1/plan", "{\"objects\": []" + std::string(2000, ' ') + "}"), 413, "payload-too-large",
                 "/v1/plan");
  const Json part_too_large = expect_problem(
      post_parts(other, "/v1/perceive",
                 {part("image", grey_png(8, 8), "image/png"),
                  part("request", std::string(2000, ' ') + "{}", "application/json")}),
      413, "payload-too-large", "/v1/perceive");
  EXPECT_EQ(pointers(part_too_large).at(0).first, "/request");
}

TEST(ImageErrors, TheDeadlineCoversPerception) {
  RunningServer running;
  httplib::Client client = running.client();
  for (const char* path : {"/v1/perceive", "/v1/plan"}) {
    const auto result = post_parts(client, path, {part("image", kScenePng, "image/png"),
                                                  part("request", R"({"deadline_ms": 1})", "application/json")});
    expect_problem(result, 503, "deadline-exceeded", path);
  }
}

TEST(ImageErrors, MediaTypesAreCaseInsensitiveForMultipartToo) {
  RunningServer running;
  httplib::Client client = running.client();
  const std::string boundary = "pushmogTestBoundary";
  const std::string body = "--" + boundary + "\r\nContent-Disposition: form-data; name=\"image\"\r\n" +
                           "Content-Type: IMAGE/PNG\r\n\r\n" + kScenePng + "\r\n--" + boundary + "--\r\n";
  const auto result = post(client, "/v1/perceive", body, "Multipart/Form-Data; boundary=" + boundary);
  ASSERT_TRUE(result);
  EXPECT_EQ(result->status, 200) << result->body;
}

// ---------------------------------------------------------------------------------------
// Operation routes

TEST(OperationRoutes, LivezAndReadyz) {
  RunningServer running;
  httplib::Client client = running.client();
  const auto live = client.Get("/livez");
  ASSERT_TRUE(live);
  EXPECT_EQ(live->status, 200);
  EXPECT_EQ(live->get_header_value("Content-Type"), kJsonType);
  EXPECT_EQ(parse(live->body), Json::parse(R"({"status": "alive"})"));
  const auto ready = client.Get("/readyz");
  ASSERT_TRUE(ready);
  EXPECT_EQ(ready->status, 200);
  EXPECT_EQ(parse(ready->body), Json::parse(R"({"status": "ready"})"));
}

TEST(OperationRoutes, ShutdownTurnsReadyzAndPlanningTo503) {
  RunningServer running;
  running.server().begin_shutdown();
  httplib::Client client = running.client();
  const auto ready = client.Get("/readyz");
  ASSERT_TRUE(ready);
  EXPECT_EQ(ready->status, 503);
  EXPECT_EQ(parse(ready->body), Json::parse(R"({"status": "stopping"})"));
  expect_problem(post(client, "/v1/plan", kSceneText), 503, "unavailable", "/v1/plan");
  const auto live = client.Get("/livez");
  ASSERT_TRUE(live);
  EXPECT_EQ(live->status, 200);
}

TEST(OperationRoutes, StopLetsTheRequestInFlightFinish) {
  RunningServer running;
  const std::string scene = generated_scene(2000);
  std::optional<int> status;
  std::thread in_flight([&] {
    httplib::Client client = running.client();
    const auto result = post(client, "/v1/plan", scene);
    if (result) status = result->status;
  });
  // Stopped once the plan request is being handled: in flight besides the /metrics request.
  httplib::Client watcher = running.client();
  const auto give_up = std::chrono::steady_clock::now() + 5s;
  bool started = false;
  while (!started && std::chrono::steady_clock::now() < give_up) {
    const auto metrics = watcher.Get("/metrics");
    started = metrics && metrics->body.find("pushmog_http_requests_in_flight 2\n") != std::string::npos;
  }
  ASSERT_TRUE(started);
  running.stop();
  in_flight.join();
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(*status, 200);
  httplib::Client late = running.client();
  EXPECT_FALSE(late.Get("/livez"));  // the listener is closed
}

TEST(OperationRoutes, Version) {
  RunningServer running;
  httplib::Client client = running.client();
  const auto result = client.Get("/v1/version");
  ASSERT_TRUE(result);
  EXPECT_EQ(result->status, 200);
  EXPECT_EQ(result->get_header_value("Content-Type"), kJsonType);
  const Json version = parse(result->body);
  EXPECT_EQ(version.at("name"), "pushmog");
  EXPECT_EQ(version.at("version"), PUSHMOG_VERSION);
  EXPECT_EQ(version.at("api"), "v1");
  EXPECT_EQ(version.at("build").at("cpp_httplib"), CPPHTTPLIB_VERSION);
}

TEST(OperationRoutes, ThePageIsServedOpenlyWithItsSecurityPolicy) {
  server::ServerConfig config = test_config();
  config.token = "s3cret";
  RunningServer running(config);
  httplib::Client client = running.client();
  const auto page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_EQ(page->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_EQ(page->get_header_value("X-Content-Type-Options"), "nosniff");
  EXPECT_NE(page->get_header_value("Content-Security-Policy").find("default-src 'none'"), std::string::npos);
  EXPECT_NE(page->body.find("v1/render"), std::string::npos);
  const auto posted = post(client, "/", "{}", std::string(kJsonType), {{"Authorization", "Bearer s3cret"}});
  expect_problem(posted, 405, "method-not-allowed", "/");
  EXPECT_EQ(posted->get_header_value("Allow"), "GET, HEAD");
}

TEST(OperationRoutes, OpenApiDocument) {
  RunningServer running;
  httplib::Client client = running.client();
  const auto result = client.Get("/v1/openapi.json");
  ASSERT_TRUE(result);
  EXPECT_EQ(result->status, 200);
  EXPECT_EQ(result->get_header_value("Content-Type"), kJsonType);
  EXPECT_EQ(result->body, api::openapi_json());
  const Json document = parse(result->body);
  EXPECT_EQ(document.at("openapi"), "3.1.0");
  EXPECT_TRUE(document.at("paths").contains("/v1/plan"));
}

TEST(OperationRoutes, MetricsCountRequestsByRouteMethodAndStatus) {
  RunningServer running;
  httplib::Client client = running.client();
  ASSERT_TRUE(post(client, "/v1/plan", kSceneText));
  ASSERT_TRUE(post(client, "/v1/plan", kSceneText));
  ASSERT_TRUE(post(client, "/v1/plan", "{\"objects\": 3}"));
  ASSERT_TRUE(client.Get("/no/such/path"));
  const std::vector<std::string> counted{
      R"(pushmog_http_requests_total{route="/v1/plan",method="POST",status="200"} 2)",
      R"(pushmog_http_requests_total{route="/v1/plan",method="POST",status="422"} 1)",
      R"(pushmog_http_requests_total{route="unmatched",method="GET",status="404"} 1)",
      R"(pushmog_http_request_duration_seconds_bucket{route="/v1/plan",le="+Inf"} 3)",
      R"(pushmog_http_request_duration_seconds_count{route="/v1/plan"} 3)",
  };
  std::string text;
  const auto has = [&](const std::string& line) { return text.find(line + "\n") != std::string::npos; };
  // A request is counted by the logger, after its answer is sent: wait until all of them are.
  const auto give_up = std::chrono::steady_clock::now() + 5s;
  do {
    const auto result = client.Get("/metrics");
    ASSERT_TRUE(result);
    EXPECT_EQ(result->get_header_value("Content-Type"), "text/plain; version=0.0.4; charset=utf-8");
    text = result->body;
  } while (!std::all_of(counted.begin(), counted.end(), has) && std::chrono::steady_clock::now() < give_up);
  for (const std::string& line : counted) EXPECT_TRUE(has(line)) << line << "\n" << text;
  EXPECT_NE(text.find(R"(pushmog_http_request_duration_seconds_sum{route="/v1/plan"} )"), std::string::npos);
  EXPECT_TRUE(has("# TYPE pushmog_http_request_duration_seconds histogram")) << text;
  EXPECT_TRUE(has("pushmog_http_requests_in_flight 1")) << text;  // the /metrics request itself
  EXPECT_TRUE(has(std::string(R"(pushmog_build_info{version=")") + PUSHMOG_VERSION + "\"} 1")) << text;
}

TEST(OperationRoutes, MetricsHavePerceptionTimeByRoute) {
  RunningServer running;
  httplib::Client client = running.client();
  ASSERT_TRUE(post(client, "/v1/perceive", kScenePng, "image/png"));
  ASSERT_TRUE(post_parts(client, "/v1/plan", {part("image", kScenePng, "image/png")}));
  ASSERT_TRUE(post(client, "/v1/plan", kSceneText));  // no image: no perception time
  const auto result = client.Get("/metrics");
  ASSERT_TRUE(result);
  const std::string& text = result->body;
  EXPECT_NE(text.find("# TYPE pushmog_perception_duration_seconds histogram\n"), std::string::npos) << text;
  EXPECT_NE(text.find("pushmog_perception_duration_seconds_count{route=\"/v1/perceive\"} 1\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find("pushmog_perception_duration_seconds_count{route=\"/v1/plan\"} 1\n"), std::string::npos)
      << text;
}

// ---------------------------------------------------------------------------------------
// Request ids and the access log

TEST(RequestIds, ValidIdIsEchoedOnAnswersAndProblems) {
  RunningServer running;
  httplib::Client client = running.client();
  const auto live = client.Get("/livez", {{"X-Request-ID", "order-17/pick:3"}});
  ASSERT_TRUE(live);
  EXPECT_EQ(live->get_header_value("X-Request-ID"), "order-17/pick:3");
  const auto bad = post(client, "/v1/plan", "{", std::string(kJsonType), {{"X-Request-ID", "req-9"}});
  const Json problem = expect_problem(bad, 400, "malformed-json", "/v1/plan");
  EXPECT_EQ(problem.at("request_id"), "req-9");
}

TEST(RequestIds, MissingOrInvalidIdIsGenerated) {
  RunningServer running;
  httplib::Client client = running.client();
  std::vector<std::string> ids;
  for (const httplib::Headers& headers : {httplib::Headers{}, httplib::Headers{{"X-Request-ID", "has space"}},
                                          httplib::Headers{{"X-Request-ID", std::string(129, 'x')}}}) {
    const auto result = client.Get("/livez", headers);
    ASSERT_TRUE(result);
    ids.push_back(result->get_header_value("X-Request-ID"));
    EXPECT_EQ(ids.back().size(), 32u);
    EXPECT_EQ(ids.back().find_first_not_of("0123456789abcdef"), std::string::npos) << ids.back();
  }
  EXPECT_NE(ids[0], ids[1]);
  EXPECT_NE(ids[1], ids[2]);
}

TEST(AccessLog, OneLinePerRequestWithIdRouteStatusBytesLatency) {
  RunningServer running;
  std::string body;
  {
    httplib::Client client = running.client();
    const auto result = post(client, "/v1/plan", kSceneText, std::string(kJsonType), {{"X-Request-ID", "trace-1"}});
    ASSERT_TRUE(result);
    body = result->body;
    ASSERT_TRUE(client.Get("/livez", {{"X-Request-ID", "trace-2"}}));
  }
  const std::string log = running.log();
  const std::string expected = "request_id=trace-1 method=POST route=/v1/plan status=200 bytes=" +
                               std::to_string(body.size()) + " latency_ms=";
  EXPECT_NE(log.find(expected), std::string::npos) << log;
  EXPECT_NE(log.find("request_id=trace-2 method=GET route=/livez status=200"), std::string::npos) << log;
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 2) << log;
}

TEST(AccessLog, LogLevelWarnKeepsOnlyServerFailures) {
  ServerConfig config = test_config();
  config.log_level = LogLevel::warn;
  RunningServer running(config);
  {
    httplib::Client client = running.client();
    ASSERT_TRUE(client.Get("/livez"));
    ASSERT_TRUE(post(client, "/v1/plan", "{"));
    running.server().begin_shutdown();
    ASSERT_TRUE(post(client, "/v1/plan", kSceneText, std::string(kJsonType), {{"X-Request-ID", "late"}}));
  }
  const std::string log = running.log();
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
  EXPECT_NE(log.find("level=warn msg=request request_id=late method=POST route=/v1/plan status=503"), std::string::npos)
      << log;
}

// ---------------------------------------------------------------------------------------
// The parts, without HTTP

TEST(RequestIdRules, VisibleAsciiUpTo128) {
  EXPECT_TRUE(is_valid_request_id("a"));
  EXPECT_TRUE(is_valid_request_id(std::string(128, '~')));
  EXPECT_FALSE(is_valid_request_id(""));
  EXPECT_FALSE(is_valid_request_id(std::string(129, 'a')));
  EXPECT_FALSE(is_valid_request_id("a b"));
  EXPECT_FALSE(is_valid_request_id("line\nbreak"));
  EXPECT_FALSE(is_valid_request_id("caf\xc3\xa9"));
}

TEST(RequestIdGenerator, DistinctHexIds) {
  RequestIdGenerator ids;
  const std::string first = ids.next();
  const std::string second = ids.next();
  EXPECT_EQ(first.size(), 32u);
  EXPECT_NE(first, second);
  EXPECT_TRUE(is_valid_request_id(first));
}

TEST(MetricsRegistry, HistogramBucketsAreCumulative) {
  MetricsRegistry metrics("1.2.3", {0.01, 0.1});
  metrics.observe_duration("/r", 0.005);
  metrics.observe_duration("/r", 0.01);  // "le": a bound includes itself
  metrics.observe_duration("/r", 0.05);
  metrics.observe_duration("/r", 3.0);
  metrics.count_request("/r", "GET", 200);
  metrics.count_request("/r", "GET", 200);
  const std::string text = metrics.render();
  EXPECT_NE(text.find("pushmog_http_request_duration_seconds_bucket{route=\"/r\",le=\"0.01\"} 2\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find("pushmog_http_request_duration_seconds_bucket{route=\"/r\",le=\"0.1\"} 3\n"), std::string::npos);
  EXPECT_NE(text.find("pushmog_http_request_duration_seconds_bucket{route=\"/r\",le=\"+Inf\"} 4\n"), std::string::npos);
  EXPECT_NE(text.find("pushmog_http_request_duration_seconds_sum{route=\"/r\"} 3.065\n"), std::string::npos) << text;
  EXPECT_NE(text.find("pushmog_http_requests_total{route=\"/r\",method=\"GET\",status=\"200\"} 2\n"), std::string::npos);
  EXPECT_NE(text.find("pushmog_build_info{version=\"1.2.3\"} 1\n"), std::string::npos);
}

TEST(MetricsRegistry, PerceptionHasAHistogramOfItsOwn) {
  MetricsRegistry metrics("1", {0.1});
  metrics.observe_perception("/v1/perceive", 0.05);
  metrics.observe_perception("/v1/perceive", 0.5);
  const std::string text = metrics.render();
  EXPECT_NE(text.find("pushmog_perception_duration_seconds_bucket{route=\"/v1/perceive\",le=\"0.1\"} 1\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("pushmog_perception_duration_seconds_count{route=\"/v1/perceive\"} 2\n"), std::string::npos);
  EXPECT_EQ(text.find("pushmog_http_request_duration_seconds_count"), std::string::npos) << text;
}

TEST(MetricsRegistry, InFlightGuardCountsWhileAlive) {
  MetricsRegistry metrics("1");
  {
    const InFlight one(metrics);
    const InFlight two(metrics);
    EXPECT_NE(metrics.render().find("pushmog_http_requests_in_flight 2\n"), std::string::npos);
  }
  EXPECT_NE(metrics.render().find("pushmog_http_requests_in_flight 0\n"), std::string::npos);
}

TEST(ProblemMapping, ExceptionsMapToStatuses) {
  const auto mapped = [](auto error) { return problem_from_exception(std::make_exception_ptr(error)); };
  EXPECT_EQ(mapped(api::ValidationError({{"/objects", "must be an array"}}, 0)).status, 422);
  EXPECT_EQ(mapped(api::MalformedJson(3, "syntax error")).status, 400);
  EXPECT_EQ(mapped(api::NestingTooDeep(32)).status, 400);
  EXPECT_EQ(mapped(BodyNotAnObject()).status, 400);
  EXPECT_EQ(mapped(planner::PlanningInterrupted()).kind, ProblemKind::deadline_exceeded);
  EXPECT_EQ(mapped(DeadlineExceeded()).status, 503);
  EXPECT_EQ(mapped(std::invalid_argument("clusters[0]: bad")).status, 422);
  const Problem scene = mapped(planner::InvalidScene({{1, "b", "polygon", "overlaps /objects/0"}}));
  EXPECT_EQ(scene.status, 422);
  ASSERT_EQ(scene.errors.size(), 1u);
  EXPECT_EQ(scene.errors[0].pointer, "/objects/1/polygon");
  using Reason = perception::PerceptionError::Reason;
  const Problem unreadable = mapped(perception::PerceptionError("image", Reason::unreadable, "PNG is truncated"));
  EXPECT_EQ(unreadable.status, 400);
  EXPECT_EQ(unreadable.kind, ProblemKind::invalid_image);
  EXPECT_EQ(unreadable.errors, (std::vector<api::FieldError>{{"/image", "PNG is truncated"}}));
  const Problem too_large = mapped(perception::PerceptionError("image", Reason::too_large, "image is 100000x100000"));
  EXPECT_EQ(too_large.status, 413);
  EXPECT_EQ(too_large.errors, (std::vector<api::FieldError>{{"/image", "image is 100000x100000"}}));
  const Problem unusable = mapped(perception::PerceptionError("calibration", Reason::unusable, "markers 2 and 3 not found"));
  EXPECT_EQ(unusable.status, 422);
  EXPECT_EQ(unusable.errors, (std::vector<api::FieldError>{{"/calibration", "markers 2 and 3 not found"}}));
}

TEST(ProblemMapping, InternalErrorsKeepTheirTextOutOfTheBody) {
  const Problem problem = problem_from_exception(std::make_exception_ptr(std::runtime_error("vector::at out of range")));
  EXPECT_EQ(problem.status, 500);
  EXPECT_EQ(problem.log_detail, "vector::at out of range");
  const std::string body = problem_body(problem, "/v1/plan", "id-1");
  EXPECT_EQ(body.find("vector::at"), std::string::npos) << body;
  const Json json = parse(body);
  EXPECT_EQ(json.at("type"), "https://pushmog.dev/problems/internal");
  EXPECT_EQ(json.at("request_id"), "id-1");
}

TEST(ProblemMapping, BodyStaysValidJsonForNonUtf8Paths) {
  const std::string body = problem_body(make_problem(ProblemKind::not_found, "no route"), "/\xff\xfe", "id");
  EXPECT_NO_THROW(static_cast<void>(parse(body)));
}

}  // namespace
}  // namespace pushmog::server
