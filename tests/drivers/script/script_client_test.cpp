// The script client: URControl's version gates and framing, and the bytes that reach a script
// port over a real loopback socket.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

#include "pushmog/drivers/ur/script_client.hpp"

namespace pushmog::drivers::ur {
namespace {

TEST(ScriptClient, VersionGatesKeepOnlyWhatTheControllerHas) {
  const std::string program = "def p():\n  $5.4 a = 1\n  $5.10|3.15 b = 2\n  c = 3\nend\n";
  EXPECT_EQ(expand_version_gates(program, {5, 11}), "def p():\n  a = 1\n  b = 2\n  c = 3\nend\n");
  EXPECT_EQ(expand_version_gates(program, {5, 5}), "def p():\n  a = 1\n  c = 3\nend\n");
  EXPECT_EQ(expand_version_gates(program, {5, 3}), "def p():\n  c = 3\nend\n");
  EXPECT_EQ(expand_version_gates(program, {3, 15}), "def p():\n  b = 2\n  c = 3\nend\n");
  EXPECT_EQ(expand_version_gates(program, {3, 14}), "def p():\n  c = 3\nend\n");
}

TEST(ScriptClient, FramingFollowsUrControlsRules) {
  EXPECT_NO_THROW(check_program_framing("def p():\n  x = 1\nend\n"));
  EXPECT_NO_THROW(check_program_framing("sec s():\n  x = 1\nend\n"));
  EXPECT_NO_THROW(check_program_framing(control_program()));
  for (const char* bad : {"", "def p():\n  x = 1\nend", "  def p():\n  x = 1\nend\n", "def p():\nx = 1\nend\n",
                          "def p():\n  x = 1\n  end\n", "def p():\n  x = \xe9\nend\n"}) {
    EXPECT_THROW(check_program_framing(bad), ScriptError) << bad;
  }
}

TEST(ScriptClient, TheControlProgramIsCompiledInWhole) {
  const std::string_view program = control_program();
  EXPECT_EQ(program.substr(0, 22), "def pushmog_control():");
  EXPECT_NE(program.find("rtde_set_watchdog(\"input_int_register_26\""), std::string_view::npos);
  EXPECT_EQ(program.substr(program.size() - 4), "end\n");
}

// A script port on loopback that keeps what it receives.
class FakeScriptPort {
 public:
  FakeScriptPort() {
    listener_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(listener_, reinterpret_cast<sockaddr*>(&address), sizeof address);
    ::listen(listener_, 1);
    socklen_t length = sizeof address;
    ::getsockname(listener_, reinterpret_cast<sockaddr*>(&address), &length);
    port_ = ntohs(address.sin_port);
    thread_ = std::thread([this] {
      const int client = ::accept(listener_, nullptr, nullptr);
      if (client < 0) return;
      const char greeting[] = "state bytes the real controller streams";
      ::send(client, greeting, sizeof greeting, MSG_NOSIGNAL);
      char buffer[4096];
      ssize_t n = 0;
      while ((n = ::recv(client, buffer, sizeof buffer, 0)) > 0) received_.append(buffer, static_cast<std::size_t>(n));
      ::close(client);
    });
  }
  ~FakeScriptPort() {
    ::shutdown(listener_, SHUT_RDWR);
    ::close(listener_);
    if (thread_.joinable()) thread_.join();
  }
  int port() const { return port_; }
  std::string received() {
    if (thread_.joinable()) thread_.join();
    return received_;
  }

 private:
  int listener_ = -1;
  int port_ = 0;
  std::thread thread_;
  std::string received_;
};

TEST(ScriptClient, SendsTheProgramByteForByte) {
  FakeScriptPort port;
  send_program({"127.0.0.1", port.port(), std::chrono::milliseconds(2000)}, control_program());
  EXPECT_EQ(port.received(), control_program());
}

TEST(ScriptClient, AClosedPortIsAScriptError) {
  int closed_port = 0;
  {
    FakeScriptPort port;
    closed_port = port.port();
    send_program({"127.0.0.1", port.port(), std::chrono::milliseconds(2000)}, "def p():\n  x = 1\nend\n");
  }
  EXPECT_THROW(send_program({"127.0.0.1", closed_port, std::chrono::milliseconds(500)}, "def p():\n  x = 1\nend\n"),
               ScriptError);
  EXPECT_THROW(send_program({"127.0.0.1", closed_port, std::chrono::milliseconds(500)}, "x = 1\n"), ScriptError);
}

}  // namespace
}  // namespace pushmog::drivers::ur
