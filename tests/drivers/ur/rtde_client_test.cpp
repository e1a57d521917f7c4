// RtdeClient against the simulated controller over real loopback sockets: negotiation,
// versions, recipes and their refusals, the stream at 125 and 500 Hz, values both ways, text
// messages, protocol 1.
#include <gtest/gtest.h>

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "pushmog/drivers/ur/rtde_client.hpp"
#include "pushmog/drivers/ur/rtde_errors.hpp"
#include "pushmog/drivers/ur/rtde_fields.hpp"
#include "rtde_test_cell.hpp"

namespace pushmog::drivers::ur {
namespace {

using namespace std::chrono_literals;
using sim::ur::ControllerSnapshot;
using sim::ur::RtdeServerOptions;
using sim::ur::test::eventually;
using sim::ur::test::SimulatedController;

constexpr const char* kLocalhost = "127.0.0.1";

RtdeServerOptions cb3() {
  RtdeServerOptions options;
  options.version = {3, 15, 7, 106};
  return options;
}

// What a cell controller reads (UrArm's recipe, upper register range).
const std::vector<std::string> kArmOutputs{"timestamp",         "robot_mode",      "safety_mode",
                                           "safety_status_bits", "runtime_state",   "actual_TCP_pose",
                                           "actual_q",          "output_int_register_24", "output_double_register_24"};

struct Measured {
  double rate_hz;
  std::uint64_t packages;
  double controller_period_s;
};

// Counts the packages that arrive in about a second, after the first one.
Measured measure_stream(RtdeClient& client) {
  const auto first = client.wait_for_state(0, 2s);
  std::this_thread::sleep_for(1s);
  const auto last = client.wait_for_state(0, 2s);
  const double seconds = std::chrono::duration<double>(last.received_at() - first.received_at()).count();
  const auto packages = last.sequence() - first.sequence();
  const double span = last.get<double>("timestamp") - first.get<double>("timestamp");
  return {static_cast<double>(packages) / seconds, packages, span / static_cast<double>(packages)};
}

TEST(RtdeClient, ConnectsNegotiatesProtocolTwoAndReadsTheVersion) {
  SimulatedController cell;
  RtdeClient client(kLocalhost, cell.server.port());
  EXPECT_EQ(client.protocol(), RtdeProtocol::V2);
  EXPECT_EQ(client.controller_version(), (RtdeControllerVersion{5, 12, 2, 0}));
  EXPECT_EQ(client.max_frequency(), 500.0);
  EXPECT_TRUE(client.connected());
  EXPECT_FALSE(client.latest().has_value());
}

TEST(RtdeClient, TakesTheCb3LimitFromTheVersion) {
  SimulatedController cell(cb3());
  RtdeClient client(kLocalhost, cell.server.port());
  EXPECT_EQ(client.controller_version().major, 3u);
  EXPECT_EQ(client.max_frequency(), 125.0);
  EXPECT_THROW(client.setup_outputs({"timestamp"}, 500.0), std::invalid_argument);
  EXPECT_EQ(client.setup_outputs({"timestamp"})->types(), std::vector<RtdeType>{RtdeType::Double});
}

TEST(RtdeClient, FallsBackToProtocolOne) {
  RtdeServerOptions options;
  options.protocol_2 = false;
  SimulatedController cell(options);
  RtdeClient client(kLocalhost, cell.server.port());
  EXPECT_EQ(client.protocol(), RtdeProtocol::V1);
  const auto recipe = client.setup_outputs({"timestamp", "output_int_register_24"});
  EXPECT_EQ(recipe->id(), 0);
  const auto inputs = client.setup_inputs({"input_int_register_24"});
  EXPECT_EQ(inputs.id(), 1);
  cell.state->update([](ControllerSnapshot& s) { s.output_registers.int_registers[24] = 11; });
  client.start();
  EXPECT_EQ(client.wait_for_state(0, 2s).get<std::int32_t>("output_int_register_24"), 11);
  const std::vector<RtdeValue> values{std::int32_t{5}};
  client.send_inputs(inputs, values);
  EXPECT_TRUE(eventually([&] { return cell.state->snapshot().input_registers.int_registers[24] == 5; }));
  cell.server.send_text_message({"protocol one", "RTDE", RtdeTextLevel::Info});
  const auto text = client.wait_for_text_message(2s);
  ASSERT_TRUE(text.has_value());
  EXPECT_EQ(text->message, "protocol one");
  EXPECT_EQ(text->level, RtdeTextLevel::Info);
}

TEST(RtdeClient, OutputRecipeHasTheControllersTypes) {
  SimulatedController cell;
  RtdeClient client(kLocalhost, cell.server.port());
  const auto recipe = client.setup_outputs(kArmOutputs, 125.0);
  EXPECT_EQ(recipe->id(), 1);
  const std::vector<RtdeType> expected{RtdeType::Double,   RtdeType::Int32,    RtdeType::Int32,
                                       RtdeType::Uint32,   RtdeType::Uint32,   RtdeType::Vector6d,
                                       RtdeType::Vector6d, RtdeType::Int32,    RtdeType::Double};
  EXPECT_EQ(recipe->types(), expected);
}

TEST(RtdeClient, UnknownOutputNamesAreReportedByName) {
  SimulatedController cell;
  RtdeClient client(kLocalhost, cell.server.port());
  try {
    client.setup_outputs({"timestamp", "actual_tcp_pose", "robot_mode", "output_int_register_48"});
    FAIL() << "expected RtdeFieldNotFound";
  } catch (const RtdeFieldNotFound& error) {
    EXPECT_EQ(error.fields(), (std::vector<std::string>{"actual_tcp_pose", "output_int_register_48"}));
  }
  // The connection is fine after a refusal, and a refused recipe took no id.
  EXPECT_EQ(client.setup_outputs({"timestamp"})->id(), 1);
}

TEST(RtdeClient, InputRecipesAreNumberedInRequestOrder) {
  SimulatedController cell;
  RtdeClient client(kLocalhost, cell.server.port());
  EXPECT_EQ(client.setup_inputs({input_int_register(24)}).id(), 1);
  EXPECT_EQ(client.setup_inputs({input_int_register(24), input_double_register(24)}).id(), 2);
  EXPECT_EQ(client.setup_inputs({input_int_register(25)}).id(), 3);
  EXPECT_THROW(client.setup_inputs({"input_int_register_99"}), RtdeFieldNotFound);
}

TEST(RtdeClient, InputsAnotherConnectionOwnsAreInUse) {
  SimulatedController cell;
  RtdeClient owner(kLocalhost, cell.server.port());
  owner.setup_inputs({input_int_register(24), input_double_register(24)});
  RtdeClient other(kLocalhost, cell.server.port());
  try {
    other.setup_inputs({input_int_register(30), input_double_register(24)});
    FAIL() << "expected RtdeFieldInUse";
  } catch (const RtdeFieldInUse& error) {
    EXPECT_EQ(error.fields(), std::vector<std::string>{input_double_register(24)});
    EXPECT_NE(std::string(error.what()).find("fieldbus"), std::string::npos);
  }
  EXPECT_EQ(other.setup_inputs({input_int_register(30)}).id(), 1);
  // Freed when the owner goes.
  owner.disconnect();
  EXPECT_TRUE(eventually([&] {
    try {
      other.setup_inputs({input_double_register(24)});
      return true;
    } catch (const RtdeFieldInUse&) {
      return false;
    }
  }));
}

TEST(RtdeClient, AnEnabledFieldbusOwnsTheLowerRegisters) {
  SimulatedController cell;
  cell.server.set_fieldbus_enabled(true);
  RtdeClient client(kLocalhost, cell.server.port());
  try {
    client.setup_inputs({input_int_register(0), input_int_register(23), input_int_register(24)});
    FAIL() << "expected RtdeFieldInUse";
  } catch (const RtdeFieldInUse& error) {
    EXPECT_EQ(error.fields(), (std::vector<std::string>{input_int_register(0), input_int_register(23)}));
  }
  // The upper range is what the project uses, for exactly this reason.
  EXPECT_EQ(client.setup_inputs({input_int_register(24), input_double_register(47)}).id(), 1);
}

TEST(RtdeClient, StreamsAt125Hz) {
  SimulatedController cell;
  RtdeClient client(kLocalhost, cell.server.port());
  client.setup_outputs(kArmOutputs, 125.0);
  client.start();
  const auto measured = measure_stream(client);
  std::printf("RTDE stream at 125 Hz: %.1f Hz measured (%llu packages), controller period %.2f ms\n",
              measured.rate_hz, static_cast<unsigned long long>(measured.packages),
              measured.controller_period_s * 1e3);
  EXPECT_GT(measured.rate_hz, 125.0 * 0.6);
  EXPECT_LT(measured.rate_hz, 125.0 * 1.15);
  // Never faster than asked; slower only by cycles the busy machine skipped.
  EXPECT_GT(measured.controller_period_s, 0.0075);
  EXPECT_LT(measured.controller_period_s, 0.016);
}

TEST(RtdeClient, StreamsAt500Hz) {
  SimulatedController cell;
  RtdeClient client(kLocalhost, cell.server.port());
  client.setup_outputs(kArmOutputs);
  client.start();
  const auto measured = measure_stream(client);
  std::printf("RTDE stream at 500 Hz: %.1f Hz measured (%llu packages), controller period %.2f ms\n",
              measured.rate_hz, static_cast<unsigned long long>(measured.packages),
              measured.controller_period_s * 1e3);
  EXPECT_GT(measured.rate_hz, 500.0 * 0.5);
  EXPECT_LT(measured.rate_hz, 500.0 * 1.15);
}

TEST(RtdeClient, StreamsAtTheCb3Maximum) {
  SimulatedController cell(cb3());
  RtdeClient client(kLocalhost, cell.server.port());
  client.setup_outputs(kArmOutputs);
  client.start();
  const auto measured = measure_stream(client);
  std::printf("RTDE stream at CB3's 125 Hz: %.1f Hz measured\n", measured.rate_hz);
  EXPECT_GT(measured.rate_hz, 125.0 * 0.6);
  EXPECT_LT(measured.rate_hz, 125.0 * 1.15);
}

TEST(RtdeClient, TheNewestStateCarriesWhatTheControllerHolds) {
  SimulatedController cell;
  RtdeClient client(kLocalhost, cell.server.port());
  client.setup_outputs(kArmOutputs);
  client.start();
  const Vector6d pose{0.42, -0.11, 0.23, 0.0, 3.1416, 0.0};
  const Vector6d q{0.1, -1.5, 1.4, -1.4, -1.57, 0.2};
  cell.state->update([&](ControllerSnapshot& s) {
    s.actual_tcp_pose = pose;
    s.actual_q = q;
    s.robot_mode = RobotMode::Idle;
    s.safety_mode = SafetyMode::ProtectiveStop;
    s.safety_status_bits = safety_status_bits::kProtectiveStopped;
    s.runtime_state = RuntimeState::Playing;
    s.output_registers.int_registers[24] = 2;
    s.output_registers.double_registers[24] = -0.5;
  });
  ASSERT_TRUE(eventually([&] {
    const auto state = client.latest();
    return state && state->get<std::int32_t>("output_int_register_24") == 2;
  }));
  const auto state = *client.latest();
  EXPECT_EQ(state.get<Vector6d>("actual_TCP_pose"), pose);
  EXPECT_EQ(state.get<Vector6d>("actual_q"), q);
  EXPECT_EQ(static_cast<RobotMode>(state.get<std::int32_t>("robot_mode")), RobotMode::Idle);
  EXPECT_EQ(static_cast<SafetyMode>(state.get<std::int32_t>("safety_mode")), SafetyMode::ProtectiveStop);
  EXPECT_EQ(state.get<std::uint32_t>("safety_status_bits"), safety_status_bits::kProtectiveStopped);
  EXPECT_EQ(static_cast<RuntimeState>(state.get<std::uint32_t>("runtime_state")), RuntimeState::Playing);
  EXPECT_EQ(state.get<double>(output_double_register(24)), -0.5);
  EXPECT_THROW(state.get<double>("robot_mode"), std::invalid_argument);
  EXPECT_THROW(state.value("actual_qd"), std::invalid_argument);
  // Sequences only grow, and a newer state is younger.
  const auto next = client.wait_for_state(state.sequence(), 2s);
  EXPECT_GT(next.sequence(), state.sequence());
  EXPECT_GE(next.received_at(), state.received_at());
}

TEST(RtdeClient, InputWritesReachTheRegisterImage) {
  SimulatedController cell;
  RtdeClient client(kLocalhost, cell.server.port());
  const auto command = client.setup_inputs({input_int_register(24), input_double_register(24),
                                            input_double_register(25), "input_bit_register_64"});
  const std::vector<RtdeValue> values{std::int32_t{3}, 0.35, -0.05, true};
  client.send_inputs(command, values);
  ASSERT_TRUE(eventually([&] { return cell.state->snapshot().input_packages == 1; }));
  const auto s = cell.state->snapshot();
  EXPECT_EQ(s.input_registers.int_registers[24], 3);
  EXPECT_EQ(s.input_registers.double_registers[24], 0.35);
  EXPECT_EQ(s.input_registers.double_registers[25], -0.05);
  EXPECT_TRUE(s.input_registers.bits[64]);
  const std::vector<RtdeValue> wrong{3.0, 0.35, -0.05, true};
  EXPECT_THROW(client.send_inputs(command, wrong), std::invalid_argument);
}

TEST(RtdeClient, TheSpeedSliderAppearsInTheStream) {
  SimulatedController cell;
  RtdeClient client(kLocalhost, cell.server.port());
  const auto slider = client.setup_inputs({"speed_slider_mask", "speed_slider_fraction"});
  client.setup_outputs({"target_speed_fraction"}, 125.0);
  client.start();
  const std::vector<RtdeValue> values{std::uint32_t{1}, 0.3};
  client.send_inputs(slider, values);
  EXPECT_TRUE(eventually([&] {
    const auto state = client.latest();
    return state && state->get<double>("target_speed_fraction") == 0.3;
  }));
}

TEST(RtdeClient, TextMessagesBothWays) {
  SimulatedController cell;
  RtdeClient client(kLocalhost, cell.server.port());
  client.send_text_message({"cell controller ready", "pushmog", RtdeTextLevel::Info});
  EXPECT_TRUE(eventually([&] { return cell.server.received_text_messages().size() == 1; }));
  EXPECT_EQ(cell.server.received_text_messages()[0].source, "pushmog");
  cell.server.send_text_message({"watchdog armed", "RTDE", RtdeTextLevel::Warning});
  const auto text = client.wait_for_text_message(2s);
  ASSERT_TRUE(text.has_value());
  EXPECT_EQ(*text, (RtdeTextMessage{"watchdog armed", "RTDE", RtdeTextLevel::Warning}));
  EXPECT_FALSE(client.wait_for_text_message(20ms).has_value());
}

TEST(RtdeClient, TheTextInboxIsBounded) {
  SimulatedController cell;
  RtdeClientOptions options;
  options.text_message_capacity = 3;
  RtdeClient client(kLocalhost, cell.server.port(), options);
  for (int i = 0; i < 5; ++i) cell.server.send_text_message({std::to_string(i), "RTDE", RtdeTextLevel::Info});
  EXPECT_TRUE(eventually([&] { return client.dropped_text_messages() == 2; }));
  EXPECT_EQ(client.wait_for_text_message(1s)->message, "2");
}

TEST(RtdeClient, StartPauseAndReplacingTheOutputRecipe) {
  SimulatedController cell;
  RtdeClient client(kLocalhost, cell.server.port());
  client.setup_outputs({"timestamp"});
  EXPECT_THROW(client.wait_for_state(0, 50ms), RtdeTimeout);
  client.start();
  EXPECT_TRUE(client.started());
  client.wait_for_state(0, 2s);
  EXPECT_THROW(client.setup_outputs({"actual_q"}), std::logic_error);
  client.pause();
  EXPECT_FALSE(client.started());
  const auto recipe = client.setup_outputs({"actual_q", "timestamp"});
  EXPECT_EQ(recipe->id(), 2);
  client.start();
  const auto before = client.latest()->sequence();
  const auto state = client.wait_for_state(before, 2s);
  EXPECT_EQ(state.recipe().id(), 2);
  EXPECT_NO_THROW(state.get<Vector6d>("actual_q"));
}

TEST(RtdeClient, SeveralClientsAtOnce) {
  SimulatedController cell;
  std::vector<std::unique_ptr<RtdeClient>> clients;
  for (int i = 0; i < 4; ++i) {
    clients.push_back(std::make_unique<RtdeClient>(kLocalhost, cell.server.port()));
    clients.back()->setup_outputs({"timestamp", "actual_q"}, i % 2 == 0 ? 500.0 : 125.0);
    clients.back()->setup_inputs({input_int_register(24 + static_cast<std::size_t>(i))});
    clients.back()->start();
  }
  EXPECT_TRUE(eventually([&] { return cell.server.connection_count() == 4; }));
  for (const auto& client : clients) EXPECT_GT(client->wait_for_state(10, 3s).sequence(), 10u);
}

TEST(RtdeClient, ConnectingWhereNothingListensFailsTyped) {
  // A bound socket that does not listen: connecting to its port is refused at once.
  const int holder = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(holder, reinterpret_cast<const sockaddr*>(&address), sizeof(address)), 0);
  socklen_t length = sizeof(address);
  ::getsockname(holder, reinterpret_cast<sockaddr*>(&address), &length);
  const auto port = ntohs(address.sin_port);
  EXPECT_THROW(RtdeClient(kLocalhost, port), RtdeConnectFailed);
  ::close(holder);
}

TEST(RtdeClient, DisconnectIsCleanAndFinal) {
  SimulatedController cell;
  RtdeClient client(kLocalhost, cell.server.port());
  client.setup_outputs({"timestamp"});
  client.start();
  client.wait_for_state(0, 2s);
  client.disconnect();
  EXPECT_FALSE(client.connected());
  EXPECT_THROW(client.latest(), RtdeConnectionLost);
  EXPECT_THROW(client.start(), RtdeConnectionLost);
  EXPECT_TRUE(eventually([&] { return cell.server.connection_count() == 0; }));
  client.disconnect();
}

}  // namespace
}  // namespace pushmog::drivers::ur
