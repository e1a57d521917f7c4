// The driver against the simulated gripper over its pty (RTU) and its TCP port, on real time:
// activation, closing on an object, opening, every injected fault ending in the typed error the
// manual names, a gripper that stops answering or answers late, and recovery once the fault
// clears. Nothing here may hang: every call has a timeout and ctest one more.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <thread>

#include "pushmog/drivers/robotiq/gripper.hpp"
#include "pushmog/sim/robotiq/simulated_gripper.hpp"

namespace rq = pushmog::drivers::robotiq;
namespace sim = pushmog::sim::robotiq;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

enum class Transport { rtu, tcp };

// Names the parameter in test names and messages.
void PrintTo(Transport transport, std::ostream* out) { *out << (transport == Transport::rtu ? "RTU" : "TCP"); }

sim::SimulatedGripperOptions fast_unit() {
  sim::SimulatedGripperOptions o;
  o.model.activation_time = 150ms;
  o.model.release_speed_m_s = 0.150;
  return o;
}

class ClientSim : public ::testing::TestWithParam<Transport> {
 protected:
  explicit ClientSim(sim::SimulatedGripperOptions options = fast_unit()) : sim_(std::move(options)) {}

  rq::RobotiqGripper connect(rq::GripperOptions options = {}) {
    if (GetParam() == Transport::rtu) return rq::RobotiqGripper(rq::SerialLink{sim_.pty_path()}, options);
    return rq::RobotiqGripper(rq::TcpLink{"127.0.0.1", sim_.tcp_port()}, options);
  }

  void TearDown() override { sim_.check_transports(); }

  sim::SimulatedGripper sim_;
};

// Runs `call`, which must throw GripperFault with `code`; returns it for further checks.
template <typename Call>
std::optional<rq::GripperFault> fault_from(Call call) {
  try {
    call();
  } catch (const rq::GripperFault& fault) {
    return fault;
  }
  return std::nullopt;
}

}  // namespace

TEST_P(ClientSim, ActivatesClosesOnAnObjectAndOpens) {
  sim_.set_backend(std::make_shared<sim::FixedObjectBackend>(0.030));
  auto gripper = connect();
  const auto started = Clock::now();
  gripper.activate(2s);
  EXPECT_GE(Clock::now() - started, 150ms);
  const rq::GripperStatus active = gripper.status();
  EXPECT_EQ(rq::encode_state(active.state), 0x3100);

  const rq::MotionOutcome closed = gripper.close(255, 255, 2s);
  EXPECT_EQ(closed.result, rq::MotionResult::object_while_closing);
  EXPECT_EQ(closed.status.state.object, rq::ObjectStatus::contact_while_closing);
  EXPECT_NEAR(closed.opening_m, 0.030, gripper.calibration().metres_per_step() / 2 + 1e-9);
  EXPECT_TRUE(gripper.object_detected());
  EXPECT_NEAR(gripper.opening(), 0.030, 0.0005);

  const rq::MotionOutcome opened = gripper.open(255, 255, 2s);
  EXPECT_EQ(opened.result, rq::MotionResult::reached);
  EXPECT_EQ(opened.status.state.object, rq::ObjectStatus::at_position);
  EXPECT_EQ(opened.status.position, 3);
  EXPECT_NEAR(opened.opening_m, 0.085, 1e-9);
  EXPECT_FALSE(gripper.object_detected());
}

TEST_P(ClientSim, MovesToAnOpeningInMetres) {
  auto gripper = connect();
  gripper.activate(2s);
  gripper.move_to_opening(0.040, 128, 64);
  const rq::MotionOutcome outcome = gripper.wait_for_motion(3s);
  EXPECT_EQ(outcome.result, rq::MotionResult::reached);
  EXPECT_NEAR(outcome.opening_m, 0.040, gripper.calibration().metres_per_step() / 2 + 1e-9);
  EXPECT_NEAR(sim_.opening_m(), 0.040, gripper.calibration().metres_per_step() / 2 + 1e-9);
}

TEST_P(ClientSim, OpeningIntoABoreStopsOnIt) {
  auto gripper = connect();
  gripper.activate(2s);
  EXPECT_EQ(gripper.close(255, 255, 2s).result, rq::MotionResult::reached);
  sim_.set_backend(std::make_shared<sim::FixedObjectBackend>(std::nullopt, 0.050));
  const rq::MotionOutcome opened = gripper.open(255, 255, 2s);
  EXPECT_EQ(opened.result, rq::MotionResult::object_while_opening);
  EXPECT_NEAR(opened.opening_m, 0.050, 0.0005);
}

TEST_P(ClientSim, FC03StatusReadsWorkToo) {
  rq::GripperOptions options;
  options.status_function = rq::StatusFunction::read_holding_registers;
  auto gripper = connect(options);
  gripper.activate(2s);
  EXPECT_EQ(gripper.close(255, 255, 2s).result, rq::MotionResult::reached);
}

TEST_P(ClientSim, AMoveBeforeActivationIsDelayedThenPerformed) {
  auto gripper = connect();
  // rACT and rGTO together on an unactivated gripper: action delayed (0x05) until activation
  // completes, then performed.
  gripper.move_to_position(100);
  EXPECT_EQ(gripper.status().fault, rq::FaultCode::action_delayed);
  const rq::MotionOutcome outcome = gripper.wait_for_motion(2s);
  EXPECT_EQ(outcome.result, rq::MotionResult::reached);
  EXPECT_EQ(outcome.status.position, 100);
}

TEST_P(ClientSim, WaitWithoutAMoveIsALogicError) {
  auto gripper = connect();
  gripper.activate(2s);
  EXPECT_THROW((void)gripper.wait_for_motion(100ms), std::logic_error);
}

TEST_P(ClientSim, EveryInjectedFaultEndsInTheTypedErrorTheManualNames) {
  struct Case {
    rq::FaultCode code;
    rq::FaultClass fault_class;
    const char* manual_text;
  };
  const Case cases[] = {
      {rq::FaultCode::action_delayed, rq::FaultClass::priority, "Action delayed"},
      {rq::FaultCode::activation_bit_not_set, rq::FaultClass::priority, "activation bit must be set"},
      {rq::FaultCode::over_temperature, rq::FaultClass::minor, "Maximum operating temperature"},
      {rq::FaultCode::no_communication, rq::FaultClass::minor, "No communication"},
      {rq::FaultCode::under_voltage, rq::FaultClass::major, "Under minimum operating voltage"},
      {rq::FaultCode::automatic_release_in_progress, rq::FaultClass::major, "Automatic release in progress"},
      {rq::FaultCode::internal_fault, rq::FaultClass::major, "Internal fault"},
      {rq::FaultCode::activation_fault, rq::FaultClass::major, "Activation fault"},
      {rq::FaultCode::over_current, rq::FaultClass::major, "Overcurrent"},
      {rq::FaultCode::automatic_release_completed, rq::FaultClass::major, "Automatic release completed"},
  };
  auto gripper = connect();
  for (const Case& c : cases) {
    SCOPED_TRACE(rq::describe_fault(c.code));
    gripper.activate(2s);
    sim_.inject_fault(c.code);
    const auto started = Clock::now();
    const auto fault = fault_from([&] {
      gripper.move_to_position(200);
      (void)gripper.wait_for_motion(400ms);
    });
    ASSERT_TRUE(fault.has_value());
    EXPECT_EQ(fault->code(), c.code);
    EXPECT_EQ(fault->fault_class(), c.fault_class);
    EXPECT_EQ(fault->needs_reset(), c.fault_class == rq::FaultClass::major);
    EXPECT_NE(std::string(fault->what()).find(c.manual_text), std::string::npos) << fault->what();
    // Only "action delayed" is waited out, since the gripper would resolve it itself.
    EXPECT_LT(Clock::now() - started, c.code == rq::FaultCode::action_delayed ? 1s : 200ms);
    sim_.clear_fault();
    gripper.activate(2s);
    EXPECT_EQ(gripper.open(255, 255, 2s).result, rq::MotionResult::reached);
  }
}

TEST_P(ClientSim, OverTemperatureStopsMotionUntilTheGripperCools) {
  auto gripper = connect();
  gripper.activate(2s);
  sim_.set_temperature(90.0);
  const auto fault = fault_from([&] { (void)gripper.close(255, 255, 1s); });
  ASSERT_TRUE(fault.has_value());
  EXPECT_EQ(fault->code(), rq::FaultCode::over_temperature);
  EXPECT_FALSE(fault->needs_reset());
  sim_.set_temperature(75.0);
  // A minor fault clears with its cause: no reset needed.
  EXPECT_EQ(gripper.close(255, 255, 2s).result, rq::MotionResult::reached);
}

TEST_P(ClientSim, AnActivationFaultEndsActivateAndAResetRecovers) {
  auto gripper = connect();
  sim_.inject_fault(rq::FaultCode::activation_fault);
  const auto fault = fault_from([&] { gripper.activate(500ms); });
  ASSERT_TRUE(fault.has_value());
  EXPECT_EQ(fault->code(), rq::FaultCode::activation_fault);
  sim_.clear_fault();
  // Still latched: the device needs the reset that activate() begins with.
  EXPECT_EQ(gripper.status().fault, rq::FaultCode::activation_fault);
  gripper.activate(2s);
  EXPECT_EQ(gripper.status().fault, rq::FaultCode::none);
}

TEST_P(ClientSim, ActivationThatNeverCompletesIsAWaitTimeout) {
  sim_.stop();
  auto options = fast_unit();
  options.model.activation_time = 5s;
  sim::SimulatedGripper slow_sim(options);
  auto gripper = GetParam() == Transport::rtu
                     ? rq::RobotiqGripper(rq::SerialLink{slow_sim.pty_path()})
                     : rq::RobotiqGripper(rq::TcpLink{"127.0.0.1", slow_sim.tcp_port()});
  const auto started = Clock::now();
  try {
    gripper.activate(300ms);
    FAIL() << "activation completed";
  } catch (const rq::WaitTimeout& timeout) {
    EXPECT_EQ(timeout.awaited(), "activation");
    EXPECT_EQ(timeout.last_status().state.activation, rq::ActivationStatus::activating);
  }
  EXPECT_LT(Clock::now() - started, 600ms);
}

TEST_P(ClientSim, AGripperThatStopsAnsweringIsAResponseTimeoutAndRecovers) {
  rq::GripperOptions options;
  options.response_timeout = 100ms;
  auto gripper = connect(options);
  gripper.activate(2s);
  gripper.move_to_position(255);
  sim_.set_responding(false);
  auto started = Clock::now();
  EXPECT_THROW((void)gripper.wait_for_motion(2s), rq::ResponseTimeout);
  EXPECT_LT(Clock::now() - started, 400ms);
  started = Clock::now();
  EXPECT_THROW(gripper.activate(2s), rq::ResponseTimeout);
  EXPECT_LT(Clock::now() - started, 400ms);
  try {
    (void)gripper.status();
    FAIL() << "answered";
  } catch (const rq::ResponseTimeout& e) {
    EXPECT_EQ(e.error_number(), ETIMEDOUT);
    EXPECT_NE(std::string(e.what()).find("timed out"), std::string::npos) << e.what();
  }
  sim_.set_responding(true);
  gripper.activate(2s);
  EXPECT_EQ(gripper.open(255, 255, 2s).result, rq::MotionResult::reached);
}

TEST_P(ClientSim, SlowAnswersWithinTheTimeoutWorkAndLaterOnesTimeOut) {
  rq::GripperOptions options;
  options.response_timeout = 150ms;
  auto gripper = connect(options);
  gripper.activate(2s);
  sim_.set_response_delay(60ms);
  auto started = Clock::now();
  EXPECT_EQ(rq::encode_state(gripper.status().state), 0x3100);
  EXPECT_GE(Clock::now() - started, 60ms);

  sim_.set_response_delay(300ms);
  started = Clock::now();
  EXPECT_THROW((void)gripper.status(), rq::ResponseTimeout);
  EXPECT_LT(Clock::now() - started, 400ms);
  sim_.set_response_delay(0ms);
  // The late answer arrives after the timeout; it must not be taken for the next one's.
  std::this_thread::sleep_for(300ms);
  gripper.activate(2s);
  EXPECT_EQ(gripper.close(255, 255, 2s).result, rq::MotionResult::reached);
}

TEST_P(ClientSim, AutomaticReleaseOpensThroughTheObjectAndNeedsActivation) {
  sim_.set_backend(std::make_shared<sim::FixedObjectBackend>(0.030));
  auto gripper = connect();
  gripper.activate(2s);
  EXPECT_EQ(gripper.close(255, 255, 2s).result, rq::MotionResult::object_while_closing);
  gripper.automatic_release(rq::ReleaseDirection::opening, 3s);
  const rq::GripperStatus released = gripper.status();
  EXPECT_EQ(released.fault, rq::FaultCode::automatic_release_completed);
  EXPECT_EQ(released.position, 3);
  const auto fault = fault_from([&] { (void)gripper.close(255, 255, 1s); });
  ASSERT_TRUE(fault.has_value());
  EXPECT_EQ(fault->code(), rq::FaultCode::automatic_release_completed);
  gripper.activate(2s);
  EXPECT_EQ(gripper.close(255, 255, 2s).result, rq::MotionResult::object_while_closing);
}

TEST_P(ClientSim, StoppingTheSimulatorWhileAClientWaitsNeverHangs) {
  rq::GripperOptions options;
  options.response_timeout = 100ms;
  auto gripper = connect(options);
  gripper.activate(2s);
  sim_.set_response_delay(10s);
  std::thread waiter([&] { EXPECT_THROW((void)gripper.status(), rq::CommunicationError); });
  std::this_thread::sleep_for(30ms);
  const auto started = Clock::now();
  sim_.stop();
  EXPECT_LT(Clock::now() - started, 500ms);
  waiter.join();
}

INSTANTIATE_TEST_SUITE_P(Transports, ClientSim, ::testing::Values(Transport::rtu, Transport::tcp),
                         [](const auto& test_param) { return test_param.param == Transport::rtu ? "Rtu" : "Tcp"; });

TEST(ClientConnect, UnopenableDeviceAndRefusedPortAreCommunicationErrors) {
  try {
    rq::RobotiqGripper gripper(rq::SerialLink{"/nonexistent/ttyUSB9"});
    FAIL() << "opened";
  } catch (const rq::CommunicationError& e) {
    EXPECT_EQ(e.error_number(), ENOENT);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ttyUSB9"), std::string::npos) << e.what();
  }
  sim::SimulatedGripperOptions tcp_only;
  tcp_only.serve_rtu = false;
  std::uint16_t port = 0;
  {
    sim::SimulatedGripper briefly(tcp_only);
    port = briefly.tcp_port();
  }
  EXPECT_THROW(rq::RobotiqGripper(rq::TcpLink{"127.0.0.1", port}), rq::CommunicationError);
}

TEST(ClientConnect, BadOptionsAreRefused) {
  rq::GripperOptions options;
  options.poll_interval = 0ms;
  EXPECT_THROW(rq::RobotiqGripper(rq::SerialLink{"/dev/null"}, options), std::invalid_argument);
}
