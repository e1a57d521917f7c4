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

// A plan request on `client` is answered 200.
void expect_planned(httplib::Client& client) {
  const httplib::Result plan = post_scene(client);
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->status, 200) << plan->body;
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
  // Sends `bytes` one at a time, `interval` apart, until the server has something to say (or
  // closes); whether all of them went.
  bool trickle(const std::string& bytes, std::chrono::milliseconds interval) {
    for (const char byte : bytes) {
      if (!send(std::string(1, byte))) return false;
      pollfd readable{fd_, POLLIN, 0};
      if (::poll(&readable, 1, static_cast<int>(interval.count())) > 0) return false;
    }
    return true;
  }
  // One whole answer (headers, then a body of its Content-Length); nullopt when none comes
  // within `bound`.
  std::optional<std::string> read_answer(std::chrono::milliseconds bound) {
    const auto give_up = std::chrono::steady_clock::now() + bound;
    while (std::chrono::steady_clock::now() < give_up) {
      const std::size_t end = pending_.find("\r\n\r\n");
      if (end != std::string::npos) {
        const std::size_t length_at = pending_.find("Content-Length: ");
        const std::size_t length = length_at < end ? std::stoul(pending_.substr(length_at + 16)) : 0;
        if (pending_.size() >= end + 4 + length) {
          std::string answer = pending_.substr(0, end + 4 + length);
          pending_.erase(0, answer.size());
          return answer;
        }
      }
      pollfd readable{fd_, POLLIN, 0};
      if (::poll(&readable, 1, 100) <= 0) continue;
      char buffer[4096];
      const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
      if (n <= 0) return std::nullopt;
      pending_.append(buffer, static_cast<std::size_t>(n));
    }
    return std::nullopt;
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
  std::string pending_;  // read past the last whole answer
};

// The one answer the server gave before it closed the connection, which must start with
// `status` ("HTTP/1.1 401"); empty, and a failure, when the connection stayed open.
std::string only_answer(RawConnection& connection, const std::string& status) {
  const std::optional<std::string> answer = connection.read_until_closed(15s);
  if (!answer) {
    ADD_FAILURE() << "the connection is still open";
    return "";
  }
  EXPECT_EQ(answer->rfind(status, 0), 0u) << *answer;
  EXPECT_EQ(answer->find("HTTP/1.1 ", 1), std::string::npos) << "more than one answer: " << *answer;
  return *answer;
}

std::string plan_request(const std::string& body) {
  return "POST /v1/plan HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\nContent-Length: " +
         std::to_string(body.size()) + "\r\n\r\n" + body;
}

// Headers of a plan request that waits to be invited (100 Continue) to send its body.
const std::string kExpectContinuePlan =
    "POST /v1/plan HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\nContent-Length: 100\r\n"
    "Expect: 100-continue\r\n\r\n";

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
  EXPECT_THROW(read_token_file(""), TokenError);  // PUSHMOG_TOKEN_FILE set, but to nothing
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

TEST(Authentication, ARequestWithoutTheTokenIsNotInvitedToSendItsBody) {
  ServerConfig config = test_config();
  config.token = kToken;
  RunningServer running(config);
  RawConnection asking(running.port());
  ASSERT_TRUE(asking.send(kExpectContinuePlan));
  const std::string answer = only_answer(asking, "HTTP/1.1 401");
  EXPECT_NE(answer.find("WWW-Authenticate: Bearer"), std::string::npos) << answer;
  EXPECT_NE(answer.find("https://pushmog.dev/problems/unauthorized"), std::string::npos) << answer;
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
    // A client that asks before sending its body is refused without being invited to send it.
    RawConnection asking(running.port());
    ASSERT_TRUE(asking.send(kExpectContinuePlan));
    const std::string answer = only_answer(asking, "HTTP/1.1 429");
    EXPECT_NE(answer.find("Retry-After: 1"), std::string::npos) << answer;
    // Routes other than planning and perception are not limited.
    const auto live = client.Get("/livez");
    ASSERT_TRUE(live);
    EXPECT_EQ(live->status, 200);
    const auto metrics = client.Get("/metrics");
    ASSERT_TRUE(metrics);
    EXPECT_NE(metrics->body.find("pushmog_http_overloaded_total{route=\"/v1/plan\"} 2\n"), std::string::npos)
        << metrics->body;
    EXPECT_NE(metrics->body.find(R"(route="/v1/plan",method="POST",status="429"} 2)"), std::string::npos);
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
// The listener and its connections

// cpp-httplib's own socket options include SO_REUSEPORT, under which a second server binds the
// same port without an error and takes half its connections.
TEST(Listener, ASecondServerOnTheSamePortIsABindError) {
  RunningServer first;
  ServerConfig config = test_config();
  config.port = first.port();
  Server second(config);
  EXPECT_THROW(second.bind(), BindError);
  httplib::Client client = first.client();
  expect_planned(client);
}

// cpp-httplib refuses an unknown method before it reads the headers; were the connection kept,
// they would be read as the next request (and answered 400 in its place).
TEST(Listener, ARequestRefusedPartWayEndsItsConnection) {
  ServerConfig config = test_config();
  config.keep_alive_timeout = 3600s;
  RunningServer running(config);
  RawConnection connection(running.port());
  ASSERT_TRUE(connection.send("FOO /v1/plan HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n\r\n"));
  const std::string answer = only_answer(connection, "HTTP/1.1 405");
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
  expect_planned(client);
  // Generous: the timeout is 1 s.
  const std::optional<std::string> answer = stalled.read_until_closed(15s);
  ASSERT_TRUE(answer) << "the stalled connection is still open";
  // Closed, with a 400 problem for the body that did not come, or without a word.
  if (!answer->empty()) {
    EXPECT_EQ(answer->rfind("HTTP/1.1 400", 0), 0u) << *answer;
    EXPECT_NE(answer->find("https://pushmog.dev/problems/bad-request"), std::string::npos) << *answer;
  }
  expect_planned(client);
}

// Each byte comes within the read timeout, so only the limit on the whole request ends it.
TEST(Timeouts, ABodyTrickledWithinEachWaitIsCutOffAt408WhileOthersAreServed) {
  ServerConfig config = test_config();
  config.read_timeout = 5s;
  config.request_timeout = 1s;
  RunningServer running(config);
  RawConnection trickler(running.port());
  const std::string request = plan_request(kSceneText);
  const std::size_t headers = request.find("\r\n\r\n") + 4;
  ASSERT_TRUE(trickler.send(request.substr(0, headers)));
  httplib::Client client = running.client();
  expect_planned(client);
  EXPECT_FALSE(trickler.trickle(request.substr(headers), 100ms)) << "the whole body went in";
  const std::string answer = only_answer(trickler, "HTTP/1.1 408");
  EXPECT_NE(answer.find("Connection: close"), std::string::npos) << answer;
  EXPECT_NE(answer.find("https://pushmog.dev/problems/request-timeout"), std::string::npos) << answer;
  expect_planned(client);
}

// Headers too: a request line that is whole, then headers a byte at a time.
TEST(Timeouts, HeadersTrickledWithinEachWaitAreCutOffAt408) {
  ServerConfig config = test_config();
  config.read_timeout = 5s;
  config.request_timeout = 1s;
  RunningServer running(config);
  RawConnection trickler(running.port());
  ASSERT_TRUE(trickler.send("GET /livez HTTP/1.1\r\n"));
  EXPECT_FALSE(trickler.trickle(std::string(200, 'x'), 100ms)) << "every header byte went in";
  const std::string answer = only_answer(trickler, "HTTP/1.1 408");
}

// The limit is a request's, not the connection's: requests on one keep-alive connection that
// together take longer than it are each served.
TEST(Timeouts, EachRequestOnAKeepAliveConnectionHasTheWholeLimit) {
  ServerConfig config = test_config();
  config.request_timeout = 1s;
  config.keep_alive_timeout = 30s;
  RunningServer running(config);
  RawConnection connection(running.port());
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(connection.send(plan_request(kSceneText))) << "request " << k;
    const std::optional<std::string> answer = connection.read_answer(15s);
    ASSERT_TRUE(answer) << "request " << k;
    EXPECT_EQ(answer->rfind("HTTP/1.1 200", 0), 0u) << *answer;
    std::this_thread::sleep_for(600ms);
  }
}

// A refusal before the body is read says Connection: close; the server ends the connection
// itself rather than read the body as the next request (the hour's keep-alive would otherwise
// keep it open past the bound).
TEST(Timeouts, AnAnswerThatSaysConnectionCloseEndsTheConnection) {
  ServerConfig config = test_config();
  config.token = kToken;
  config.keep_alive_timeout = 3600s;
  RunningServer running(config);
  RawConnection connection(running.port());
  ASSERT_TRUE(connection.send(plan_request(kSceneText) + plan_request(kSceneText)));
  const std::string answer = only_answer(connection, "HTTP/1.1 401");
}

// With an hour's keep-alive timeout, a stop() that waited for idle connections would outlast
// the test's own timeout.
TEST(Timeouts, StopEndsAnIdleKeepAliveConnectionAtOnce) {
  ServerConfig config = test_config();
  config.keep_alive_timeout = 3600s;
  RunningServer running(config);
  RawConnection idle(running.port());
  ASSERT_TRUE(idle.send(plan_request(kSceneText)));
  const std::optional<std::string> answer = idle.read_answer(15s);
  ASSERT_TRUE(answer);
  EXPECT_EQ(answer->rfind("HTTP/1.1 200", 0), 0u) << *answer;
  running.stop();
  EXPECT_TRUE(idle.read_until_closed(15s)) << "the idle connection is still open after stop()";
}

}  // namespace
}  // namespace pushmog::server
