// The Dashboard client against the simulated Dashboard server over loopback: the power-on
// sequence, programs, protective and emergency stops with their unlocking rules, refusals as
// typed errors carrying command and reply, and a server that fails mid-command.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "pushmog/drivers/ur/dashboard_client.hpp"
#include "pushmog/sim/cell/dashboard_server.hpp"

namespace pushmog {
namespace {

using drivers::ur::DashboardClient;
using drivers::ur::DashboardConfig;
using drivers::ur::DashboardError;
using drivers::ur::ProgramState;
using drivers::ur::RobotMode;
using drivers::ur::SafetyMode;
using sim::cell::ControllerModes;
using sim::cell::DashboardFault;
using sim::cell::DashboardServer;
using sim::cell::DashboardServerConfig;
using Reason = DashboardError::Reason;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

constexpr milliseconds kHold{300};  // the protective stop's hold, 5 s on a real controller

template <typename Action>
DashboardError dashboard_error(Action&& action) {
  try {
    action();
  } catch (const DashboardError& e) {
    return e;
  }
  ADD_FAILURE() << "no DashboardError was thrown";
  return DashboardError(Reason::connection, "none", "", "none");
}

class Dashboard : public ::testing::Test {
 protected:
  explicit Dashboard(DashboardServerConfig config = {})
      : modes(std::make_shared<ControllerModes>(kHold)), server(modes, std::move(config)), client(config_for(server)) {
    client.connect();
  }

  static DashboardConfig config_for(const DashboardServer& s) {
    DashboardConfig config;
    config.host = "127.0.0.1";
    config.port = s.port();
    config.connect_timeout = milliseconds(500);
    config.reply_timeout = milliseconds(500);
    return config;
  }

  void power_up() {
    client.power_on();
    client.wait_for_robot_mode(RobotMode::Idle, milliseconds(2000));
    client.brake_release();
    client.wait_for_robot_mode(RobotMode::Running, milliseconds(2000));
  }

  std::shared_ptr<ControllerModes> modes;
  DashboardServer server;
  DashboardClient client;
};

TEST_F(Dashboard, GreetsAndIdentifies) {
  EXPECT_TRUE(client.is_connected());
  const auto version = client.polyscope_version();
  EXPECT_EQ(version.major, 5);
  EXPECT_EQ(version.minor, 11);
  EXPECT_EQ(version.bugfix, 1);
  EXPECT_EQ(version.build, 108318);
  EXPECT_TRUE(version.at_least(5, 6));
  EXPECT_TRUE(client.is_in_remote_control());
  EXPECT_EQ(client.request("get robot model"), "UR5");
  EXPECT_EQ(client.robot_mode(), RobotMode::PowerOff);
  EXPECT_EQ(client.safety_mode(), SafetyMode::Normal);
  EXPECT_EQ(client.safety_status(), SafetyMode::Normal);
}

TEST_F(Dashboard, PowerOnSequence) {
  const DashboardError early = dashboard_error([&] { client.brake_release(); });
  EXPECT_EQ(early.reason(), Reason::unexpected_reply);
  EXPECT_EQ(early.command(), "brake release");
  EXPECT_EQ(early.reply(), "Failed to execute: brake release");

  power_up();
  EXPECT_EQ(server.modes()->robot_mode(), RobotMode::Running);  // both sides agree
  client.power_off();
  EXPECT_EQ(client.robot_mode(), RobotMode::PowerOff);

  const auto started = Clock::now();
  const DashboardError waited =
      dashboard_error([&] { client.wait_for_robot_mode(RobotMode::Running, milliseconds(300), milliseconds(50)); });
  EXPECT_EQ(waited.reason(), Reason::timeout);
  EXPECT_EQ(waited.reply(), "Robotmode: POWER_OFF");
  EXPECT_LT(Clock::now() - started, milliseconds(1000));
}

TEST_F(Dashboard, ProgramsPlayPauseAndStop) {
  power_up();
  EXPECT_EQ(client.loaded_program(), std::nullopt);
  EXPECT_EQ(client.program_state().program, "<unnamed>");
  EXPECT_EQ(dashboard_error([&] { client.play(); }).reply(), "Failed to execute: play");  // nothing loaded

  const DashboardError not_urp = dashboard_error([&] { client.load_program("notes.txt"); });
  EXPECT_EQ(not_urp.reason(), Reason::unexpected_reply);
  EXPECT_EQ(not_urp.reply(), "File not found: notes.txt");
  EXPECT_THROW(client.load_program("a.urp\nplay"), std::invalid_argument);

  client.load_program("pushmog.urp");
  EXPECT_EQ(client.loaded_program(), "pushmog.urp");
  auto status = client.program_state();
  EXPECT_EQ(status.state, ProgramState::Stopped);
  EXPECT_EQ(status.program, "pushmog.urp");
  EXPECT_FALSE(client.running());

  client.play();
  EXPECT_EQ(client.program_state().state, ProgramState::Playing);
  EXPECT_TRUE(client.running());
  client.pause();
  EXPECT_EQ(client.program_state().state, ProgramState::Paused);
  EXPECT_FALSE(client.running());
  EXPECT_EQ(dashboard_error([&] { client.pause(); }).reason(), Reason::unexpected_reply);
  client.play();
  client.stop();
  EXPECT_EQ(client.program_state().state, ProgramState::Stopped);
  client.close_popup();
  client.close_safety_popup();
}

TEST_F(Dashboard, ProtectiveStopUnlocksOnlyAfterTheHold) {
  power_up();
  client.load_program("pushmog.urp");
  client.play();
  modes->protective_stop();
  EXPECT_EQ(client.safety_mode(), SafetyMode::ProtectiveStop);
  EXPECT_EQ(client.safety_status(), SafetyMode::ProtectiveStop);
  EXPECT_EQ(client.program_state().state, ProgramState::Paused);
  EXPECT_EQ(dashboard_error([&] { client.play(); }).reason(), Reason::unexpected_reply);

  const DashboardError early = dashboard_error([&] { client.unlock_protective_stop(); });
  EXPECT_EQ(early.reason(), Reason::unexpected_reply);
  EXPECT_EQ(early.command(), "unlock protective stop");
  EXPECT_EQ(early.reply().rfind("Cannot unlock protective stop until 300ms after occurrence", 0), 0u) << early.reply();
  EXPECT_EQ(client.safety_mode(), SafetyMode::ProtectiveStop);

  std::this_thread::sleep_for(kHold);
  client.unlock_protective_stop();
  client.close_safety_popup();
  EXPECT_EQ(client.safety_mode(), SafetyMode::Normal);
  EXPECT_EQ(client.robot_mode(), RobotMode::Running);
  client.play();
  EXPECT_TRUE(client.running());
  // Nothing left to unlock.
  EXPECT_EQ(dashboard_error([&] { client.unlock_protective_stop(); }).reason(), Reason::unexpected_reply);
}

TEST_F(Dashboard, EmergencyStopIsNotUnlockable) {
  power_up();
  modes->emergency_stop();
  EXPECT_EQ(client.safety_mode(), SafetyMode::RobotEmergencyStop);
  EXPECT_EQ(client.robot_mode(), RobotMode::PowerOff);
  std::this_thread::sleep_for(kHold);
  const DashboardError unlock = dashboard_error([&] { client.unlock_protective_stop(); });
  EXPECT_EQ(unlock.reason(), Reason::unexpected_reply);
  EXPECT_EQ(unlock.reply(), "Failed to execute: unlock protective stop");
  EXPECT_EQ(dashboard_error([&] { client.power_on(); }).reason(), Reason::unexpected_reply);
  EXPECT_EQ(dashboard_error([&] { client.restart_safety(); }).reason(), Reason::unexpected_reply);

  modes->release_emergency_stop();  // the operator pulls the button out
  EXPECT_EQ(client.safety_mode(), SafetyMode::Normal);
  power_up();

  modes->emergency_stop(true);
  EXPECT_EQ(client.safety_status(), SafetyMode::SystemEmergencyStop);
}

TEST_F(Dashboard, RestartSafetyClearsAFault) {
  power_up();
  modes->set_safety_mode(SafetyMode::Fault);
  EXPECT_EQ(client.safety_mode(), SafetyMode::Fault);
  client.restart_safety();
  EXPECT_EQ(client.safety_mode(), SafetyMode::Normal);
  EXPECT_EQ(client.robot_mode(), RobotMode::PowerOff);
}

TEST_F(Dashboard, UnknownCommandIsNotUnderstood) {
  EXPECT_EQ(client.request("fly to the moon"), "could not understand: 'fly to the moon'");
  EXPECT_THROW(client.request("robotmode\npower on"), std::invalid_argument);
  EXPECT_TRUE(client.is_connected());  // the exchange stays in step
  EXPECT_EQ(client.robot_mode(), RobotMode::PowerOff);
}

TEST_F(Dashboard, LocalControlRefusesStateChangesOnly) {
  modes->set_remote_control(false);
  EXPECT_FALSE(client.is_in_remote_control());
  const DashboardError refused = dashboard_error([&] { client.power_on(); });
  EXPECT_EQ(refused.reason(), Reason::unexpected_reply);
  EXPECT_EQ(refused.reply(), "Failed to execute: power on (robot in local control)");
  EXPECT_EQ(client.robot_mode(), RobotMode::PowerOff);
  modes->set_remote_control(true);
  client.power_on();
}

TEST_F(Dashboard, ServerClosingMidCommandIsAConnectionErrorAndReconnectWorks) {
  server.set_fault(DashboardFault::close_on_command);
  const auto started = Clock::now();
  const DashboardError closed = dashboard_error([&] { client.robot_mode(); });
  EXPECT_EQ(closed.reason(), Reason::connection) << closed.what();
  EXPECT_EQ(closed.command(), "robotmode");
  EXPECT_EQ(closed.reply(), "");
  EXPECT_LT(Clock::now() - started, milliseconds(1000));
  EXPECT_FALSE(client.is_connected());
  EXPECT_EQ(dashboard_error([&] { client.robot_mode(); }).reason(), Reason::connection);  // not connected

  server.set_fault(DashboardFault::none);
  client.connect();
  EXPECT_EQ(client.robot_mode(), RobotMode::PowerOff);
}

TEST_F(Dashboard, StalledServerTimesOutAndTheClientDisconnects) {
  server.set_fault(DashboardFault::stall);
  const auto started = Clock::now();
  const DashboardError stalled = dashboard_error([&] { client.safety_mode(); });
  EXPECT_EQ(stalled.reason(), Reason::timeout) << stalled.what();
  EXPECT_LT(Clock::now() - started, milliseconds(1500));
  // A late reply must not be taken for the next command's.
  EXPECT_FALSE(client.is_connected());
  server.set_fault(DashboardFault::none);
  client.connect();
  EXPECT_EQ(client.safety_mode(), SafetyMode::Normal);
}

TEST_F(Dashboard, DroppedConnectionIsAConnectionError) {
  server.drop_connections();
  std::this_thread::sleep_for(milliseconds(50));
  EXPECT_EQ(dashboard_error([&] { client.robot_mode(); }).reason(), Reason::connection);
  client.connect();
  EXPECT_EQ(client.robot_mode(), RobotMode::PowerOff);
}

TEST_F(Dashboard, QuitSaysGoodbyeAndOthersStayConnected) {
  DashboardClient second(config_for(server));
  second.connect();
  client.quit();
  EXPECT_FALSE(client.is_connected());
  EXPECT_EQ(second.robot_mode(), RobotMode::PowerOff);
  client.connect();
  EXPECT_EQ(client.robot_mode(), RobotMode::PowerOff);
}

TEST_F(Dashboard, NoServerIsAConnectionErrorAfterTheRetries) {
  server.stop();
  DashboardConfig config = config_for(server);
  config.connect_attempts = 3;
  config.retry_delay = milliseconds(100);
  DashboardClient late(config);
  const auto started = Clock::now();
  const DashboardError refused = dashboard_error([&] { late.connect(); });
  EXPECT_EQ(refused.reason(), Reason::connection) << refused.what();
  EXPECT_EQ(refused.command(), "connect");
  EXPECT_NE(std::string(refused.what()).find("attempt 3 of 3"), std::string::npos) << refused.what();
  EXPECT_GE(Clock::now() - started, milliseconds(200));
  EXPECT_LT(Clock::now() - started, milliseconds(2000));
}

class OldController : public Dashboard {
 protected:
  static DashboardServerConfig version_5_3() {
    DashboardServerConfig config;
    config.identity.polyscope_version = "5.3.1.64192";
    return config;
  }
  OldController() : Dashboard(version_5_3()) {}
};

TEST_F(OldController, NewerCommandsAreNotUnderstood) {
  EXPECT_FALSE(client.polyscope_version().at_least(5, 4));
  const DashboardError status = dashboard_error([&] { client.safety_status(); });
  EXPECT_EQ(status.reason(), Reason::unexpected_reply);
  EXPECT_EQ(status.reply(), "could not understand: 'safetystatus'");
  EXPECT_EQ(dashboard_error([&] { client.is_in_remote_control(); }).reply(),
            "could not understand: 'is in remote control'");
  // Without the remote switch there is no local mode to refuse in.
  modes->set_remote_control(false);
  client.power_on();
  EXPECT_EQ(client.safety_mode(), SafetyMode::Normal);
}

// Something listening that is not a Dashboard server: it greets with another line.
TEST(DashboardClient, AnotherServiceIsAnUnexpectedGreeting) {
  const int listener = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(listener, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(::listen(listener, 1), 0);
  socklen_t length = sizeof address;
  ::getsockname(listener, reinterpret_cast<sockaddr*>(&address), &length);
  std::thread greeter([listener] {
    const int peer = ::accept(listener, nullptr, nullptr);
    const std::string banner = "SSH-2.0-OpenSSH_9.2\r\n";
    [[maybe_unused]] const ssize_t n = ::write(peer, banner.data(), banner.size());
    std::this_thread::sleep_for(milliseconds(200));
    ::close(peer);
  });
  DashboardConfig config;
  config.host = "127.0.0.1";
  config.port = ntohs(address.sin_port);
  DashboardClient client(config);
  const DashboardError error = dashboard_error([&] { client.connect(); });
  EXPECT_EQ(error.reason(), Reason::unexpected_reply);
  EXPECT_EQ(error.reply(), "SSH-2.0-OpenSSH_9.2");
  EXPECT_FALSE(client.is_connected());
  greeter.join();
  ::close(listener);
}

}  // namespace
}  // namespace pushmog
