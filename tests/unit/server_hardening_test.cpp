// The service's hardening: the bearer token, the limit on planning and perception requests in
// flight, and the timeouts that keep a stalled client from holding a worker.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "pushmog/server/bearer_auth.hpp"
#include "pushmog/server/inflight_limit.hpp"
#include "pushmog/server/token_source.hpp"
#include "read_file.hpp"
#include "running_server.hpp"

namespace pushmog::server {
namespace {

using Json = nlohmann::ordered_json;
using namespace std::chrono_literals;
using testing::RunningServer;
using testing::test_config;

const std::string kSceneText = testing::read_file(std::string(PUSHMOG_EXAMPLES_DIR) + "/scene-small.json");
constexpr char kToken[] = "s3cr3t-T0ken_value";

httplib::Result post_scene(httplib::Client& client, const httplib::Headers& headers = {}) {
  return client.Post("/v1/plan", headers, kSceneText, "application/json");
}

httplib::Headers bearer(const std::string& token) { return {{"Authorization", "Bearer " + token}}; }

void expect_problem(const httplib::Result& result, int status, const std::string& type_suffix) {
  ASSERT_TRUE(result);
  EXPECT_EQ(result->status, status) << result->body;
  EXPECT_EQ(result->get_header_value("Content-Type"), "application/problem+json");
  const Json body = Json::parse(result->body);
  EXPECT_EQ(body.at("type"), "https://pushmog.dev/problems/" + type_suffix);
  EXPECT_EQ(body.at("status"), status);
  EXPECT_EQ(body.at("request_id"), result->get_header_value("X-Request-ID"));
  EXPECT_TRUE(body.at("errors").is_array());
}

// A connection that writes what it is told and reads only when asked: a client that stalls.
class RawConnection {
 public:
  explicit RawConnection(int port) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<std::uint16_t>(port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
  }
  ~RawConnection() { ::close(fd_); }
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;

  bool send(const std::string& bytes) {
    return connected_ && ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(bytes.size());
  }
  // Everything the server writes until it closes the connection; nullopt when it is still open
  // after `bound`.
  std::optional<std::string> read_until_closed(std::chrono::milliseconds bound) {
    std::string received;
    const auto give_up = std::chrono::steady_clock::now() + bound;
    while (std::chrono::steady_clock::now() < give_up) {
      pollfd readable{fd_, POLLIN, 0};
      if (::poll(&readable, 1, 100) <= 0) continue;
      char buffer[4096];
      const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
      if (n <= 0) return received;
      received.append(buffer, static_cast<std::size_t>(n));
    }
    return std::nullopt;
  }

 private:
  int fd_;
  bool connected_ = false;
};

// Headers of a plan request whose 100-byte body never comes.
const std::string kStalledPlan =
    "POST /v1/plan HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\nContent-Length: 100\r\n\r\n{\"obj";

// ---------------------------------------------------------------------------------------
// The comparison and the header

TEST(ConstantTimeEqual, EqualValuesMatch) {
  EXPECT_TRUE(constant_time_equal("abc", "abc"));
  EXPECT_TRUE(constant_time_equal("", ""));
  EXPECT_TRUE(constant_time_equal(kToken, kToken));
}

TEST(ConstantTimeEqual, AnyDifferingByteFails) {
  EXPECT_FALSE(constant_time_equal("xbc", "abc"));
  EXPECT_FALSE(constant_time_equal("abx", "abc"));
  EXPECT_FALSE(constant_time_equal("ABC", "abc"));
}

TEST(ConstantTimeEqual, DifferentLengthsFailWhateverThePrefix) {
  EXPECT_FALSE(constant_time_equal("ab", "abc"));
  EXPECT_FALSE(constant_time_equal("abcd", "abc"));
  EXPECT_FALSE(constant_time_equal("abcabc", "abc"));  // the expected value repeated, as the loop wraps
  EXPECT_FALSE(constant_time_equal("", "abc"));
  EXPECT_FALSE(constant_time_equal("abc", ""));
  EXPECT_FALSE(constant_time_equal(std::string("abc\0", 4), "abc"));
}

TEST(BearerMatches, SchemeInAnyCaseThenExactlyTheToken) {
  EXPECT_TRUE(bearer_matches("Bearer tok", "tok"));
  EXPECT_TRUE(bearer_matches("bearer tok", "tok"));
  EXPECT_TRUE(bearer_matches("BEARER   tok", "tok"));
  EXPECT_FALSE(bearer_matches("Bearer tok2", "tok"));
  EXPECT_FALSE(bearer_matches("Bearer to", "tok"));
  EXPECT_FALSE(bearer_matches("Bearertok", "tok"));
  EXPECT_FALSE(bearer_matches("Basic tok", "tok"));
  EXPECT_FALSE(bearer_matches("tok", "tok"));
  EXPECT_FALSE(bearer_matches("Bearer ", "tok"));
  EXPECT_FALSE(bearer_matches("", "tok"));
}

// ---------------------------------------------------------------------------------------
// Where the token comes from

class TokenFile : public ::testing::Test {
 protected:
  std::string write(const std::string& content) {
    std::ofstream(path_, std::ios::binary) << content;
    return path_.string();
  }
  void TearDown() override { std::filesystem::remove(path_); }

  std::filesystem::path path_ =
      std::filesystem::temp_directory_path() / ("pushmog-token-" + std::to_string(::getpid()) + ".txt");
};

TEST_F(TokenFile, ContentWithoutTrailingNewlineIsTheToken) {
  EXPECT_EQ(read_token_file(write(std::string(kToken) + "\n")), kToken);
  EXPECT_EQ(resolve_token(write(std::string(kToken) + "\r\n"), std::nullopt), kToken);
}

TEST_F(TokenFile, MissingOrEmptyFileIsAnErrorNamingIt) {
  const std::string missing = (std::filesystem::temp_directory_path() / "pushmog-no-such-token").string();
  try {
    read_token_file(missing);
    ADD_FAILURE() << "no error for a missing file";
  } catch (const TokenError& error) {
    EXPECT_NE(std::string(error.what()).find(missing), std::string::npos) << error.what();
  }
  const std::string empty = write("\n");
  try {
    read_token_file(empty);
    ADD_FAILURE() << "no error for an empty file";
  } catch (const TokenError& error) {
    EXPECT_NE(std::string(error.what()).find(empty), std::string::npos) << error.what();
  }
  EXPECT_THROW(read_token_file(std::filesystem::temp_directory_path().string()), TokenError);  // a directory
}

TEST_F(TokenFile, TokenThatNoHeaderCanCarryIsRefusedWithoutEchoingIt) {
  try {
    read_token_file(write("two words"));
    ADD_FAILURE() << "no error for a token with a space";
  } catch (const TokenError& error) {
    EXPECT_EQ(std::string(error.what()).find("two words"), std::string::npos) << error.what();
  }
  EXPECT_THROW(resolve_token(std::nullopt, std::string("")), TokenError);
}

TEST_F(TokenFile, OneSourceAtMost) {
  EXPECT_EQ(resolve_token(std::nullopt, std::nullopt), std::nullopt);
  EXPECT_EQ(resolve_token(std::nullopt, std::string(kToken)), kToken);
  EXPECT_THROW(resolve_token(write(kToken), std::string(kToken)), TokenError);
}

// ---------------------------------------------------------------------------------------
// Authentication on the wire

ServerConfig token_config() {
  ServerConfig config = test_config();
  config.token = kToken;
  return config;
}

TEST(Authentication, MissingTokenIs401WithTheBearerChallenge) {
  RunningServer running(token_config());
  httplib::Client client = running.client();
  const auto plan = post_scene(client);
  expect_problem(plan, 401, "unauthorized");
  EXPECT_EQ(plan->get_header_value("WWW-Authenticate"), "Bearer");
  // The body was left unread, so the connection must not carry another request.
  EXPECT_EQ(plan->get_header_value("Connection"), "close");
  for (const char* path : {"/metrics", "/v1/version", "/v1/openapi.json", "/no/such/route"}) {
    const auto result = client.Get(path);
    expect_problem(result, 401, "unauthorized");
  }
}

TEST(Authentication, WrongTokenIs401AndNamesTheInvalidToken) {
  RunningServer running(token_config());
  httplib::Client client = running.client();
  for (const std::string& authorization :
       {std::string("Bearer wrong"), std::string("Bearer ") + kToken + "x", std::string("Basic ") + kToken}) {
    const auto result = post_scene(client, {{"Authorization", authorization}});
    expect_problem(result, 401, "unauthorized");
    EXPECT_EQ(result->get_header_value("WWW-Authenticate"), R"(Bearer error="invalid_token")");
    EXPECT_EQ(result->body.find(kToken), std::string::npos);
  }
  EXPECT_EQ(running.log().find(kToken), std::string::npos);
}

TEST(Authentication, RightTokenIsServed) {
  RunningServer running(token_config());
  httplib::Client client = running.client();
  const auto plan = post_scene(client, bearer(kToken));
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->status, 200) << plan->body;
  // The access log and the counters are written once the answer has gone out, so the plan may
  // reach /metrics a moment after its answer reached us.
  const std::string counted = R"(route="/v1/plan",method="POST",status="200"})";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  httplib::Result metrics = client.Get("/metrics", bearer(kToken));
  while (metrics && metrics->status == 200 && metrics->body.find(counted) == std::string::npos &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    metrics = client.Get("/metrics", bearer(kToken));
  }
  ASSERT_TRUE(metrics);
  EXPECT_EQ(metrics->status, 200);
  EXPECT_NE(metrics->body.find(counted), std::string::npos);
  EXPECT_EQ(running.log().find(kToken), std::string::npos);
}

TEST(Authentication, ProbesNeedNoToken) {
  RunningServer running(token_config());
  httplib::Client client = running.client();
  for (const char* path : {"/livez", "/readyz"}) {
    const auto result = client.Get(path);
    ASSERT_TRUE(result);
    EXPECT_EQ(result->status, 200) << path;
  }
}

// ---------------------------------------------------------------------------------------
// The limit on requests in flight

TEST(InflightLimit, AdmitsUpToTheLimitThenRefusesUntilASlotIsFreed) {
  InflightLimit limit(2);
  std::optional<InflightLimit::Slot> first = limit.try_acquire();
  std::optional<InflightLimit::Slot> second = limit.try_acquire();
  ASSERT_TRUE(first && second);
  EXPECT_EQ(limit.taken(), 2u);
  EXPECT_FALSE(limit.try_acquire());
  EXPECT_EQ(limit.taken(), 2u);  // a refusal takes nothing
  first.reset();
  EXPECT_EQ(limit.taken(), 1u);
  EXPECT_TRUE(limit.try_acquire());  // released again at once
  EXPECT_EQ(limit.taken(), 1u);
}

TEST(InflightLimit, AMovedSlotIsReleasedOnce) {
  InflightLimit limit(1);
  {
    std::optional<InflightLimit::Slot> slot = limit.try_acquire();
    ASSERT_TRUE(slot);
    const InflightLimit::Slot moved = std::move(*slot);
    slot.reset();
    EXPECT_EQ(limit.taken(), 1u);
  }
  EXPECT_EQ(limit.taken(), 0u);
}

// Holds the only slot with a plan request whose body never comes (the read timeout is long).
// No other planning request is sent until the holder is in its handler (the in-flight gauge
// counts it and the /metrics request), so the holder cannot be the one refused.
TEST(Overload, RequestsBeyondMaxInflightAre429AtOnce) {
  ServerConfig config = test_config();
  config.max_inflight = 1;
  config.read_timeout = 60s;
  RunningServer running(config);
  {
    RawConnection holder(running.port());
    ASSERT_TRUE(holder.send(kStalledPlan));
    httplib::Client client = running.client();
    const auto give_up = std::chrono::steady_clock::now() + 20s;
    bool held = false;
    while (!held && std::chrono::steady_clock::now() < give_up) {
      const auto metrics = client.Get("/metrics");
      held = metrics && metrics->body.find("pushmog_http_requests_in_flight 2\n") != std::string::npos;
    }
    ASSERT_TRUE(held);
    const httplib::Result refused = post_scene(client);
    expect_problem(refused, 429, "overloaded");
    EXPECT_EQ(refused->get_header_value("Retry-After"), "1");
    // Routes other than planning and perception are not limited.
    const auto live = client.Get("/livez");
    ASSERT_TRUE(live);
    EXPECT_EQ(live->status, 200);
    const auto metrics = client.Get("/metrics");
    ASSERT_TRUE(metrics);
    EXPECT_NE(metrics->body.find("pushmog_http_overloaded_total{route=\"/v1/plan\"} 1\n"), std::string::npos)
        << metrics->body;
    EXPECT_NE(metrics->body.find(R"(route="/v1/plan",method="POST",status="429"} 1)"), std::string::npos);
  }
  // The holder closed its connection: its slot is free again.
  httplib::Client client = running.client();
  std::optional<int> status;
  const auto give_up = std::chrono::steady_clock::now() + 20s;
  while (status != 200 && std::chrono::steady_clock::now() < give_up) {
    const auto result = post_scene(client);
    ASSERT_TRUE(result);
    status = result->status;
  }
  EXPECT_EQ(status, 200);
}

// ---------------------------------------------------------------------------------------
// Timeouts

TEST(Timeouts, AStalledBodyEndsTheConnectionWhileOthersAreServed) {
  ServerConfig config = test_config();
  config.read_timeout = 1s;
  RunningServer running(config);
  RawConnection stalled(running.port());
  ASSERT_TRUE(stalled.send(kStalledPlan));
  httplib::Client client = running.client();
  const auto plan = post_scene(client);
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->status, 200);
  // Generous: the timeout is 1 s.
  const std::optional<std::string> answer = stalled.read_until_closed(15s);
  ASSERT_TRUE(answer) << "the stalled connection is still open";
  // Closed, with a 400 problem for the body that did not come, or without a word.
  if (!answer->empty()) {
    EXPECT_EQ(answer->rfind("HTTP/1.1 400", 0), 0u) << *answer;
    EXPECT_NE(answer->find("https://pushmog.dev/problems/bad-request"), std::string::npos) << *answer;
  }
  const auto after = post_scene(client);
  ASSERT_TRUE(after);
  EXPECT_EQ(after->status, 200);
}

}  // namespace
}  // namespace pushmog::server
