#include <thread>

#include "pushmog/cell/hardware.hpp"
#include "pushmog/drivers/robotiq/faults.hpp"
#include "pushmog/drivers/robotiq/gripper.hpp"

namespace pushmog::cell {

namespace {

namespace robotiq = drivers::robotiq;

constexpr std::chrono::milliseconds kSettlePoll{10};

robotiq::GripperLink link_for(const std::string& device) {
  constexpr std::string_view tcp = "tcp://";
  if (device.starts_with(tcp)) {
    const std::string rest = device.substr(tcp.size());
    const std::size_t colon = rest.rfind(':');
    if (colon == std::string::npos) return robotiq::TcpLink{rest, 502};
    return robotiq::TcpLink{rest.substr(0, colon), std::stoi(rest.substr(colon + 1))};
  }
  return robotiq::SerialLink{device};
}

template <typename Call>
auto typed(const char* what, Call&& call) {
  try {
    return call();
  } catch (const robotiq::GripperError& e) {
    throw CellFault(FaultKind::gripper, std::string(what) + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw CellFault(FaultKind::gripper, std::string(what) + ": " + e.what());
  }
}

class RobotiqCellGripper final : public Gripper {
 public:
  explicit RobotiqCellGripper(const GripperConfig& config)
      : config_(config),
        gripper_(typed("open link", [&] {
          robotiq::GripperOptions options;
          options.slave_id = config.slave_id;
          options.response_timeout = config.response_timeout;
          options.calibration = robotiq::OpeningCalibration(config.open_position, config.open_opening,
                                                            config.closed_position, config.closed_opening);
          return robotiq::RobotiqGripper(link_for(config.device), options);
        })) {}

  void activate() override {
    typed("activate", [&] { gripper_.activate(config_.motion_timeout); });
  }
  GripOutcome move_to(double opening) override {
    return typed("open", [&] {
      gripper_.move_to_opening(opening, config_.speed, config_.force);
      return outcome(gripper_.wait_for_motion(config_.motion_timeout));
    });
  }
  GripOutcome close() override {
    return typed("close", [&] { return outcome(gripper_.close(config_.speed, config_.force, config_.motion_timeout)); });
  }
  bool holding() override {
    return typed("object detection", [&] {
      // Fingers that moved on after a contact (the object shifted, or slipped out) report gOBJ 0
      // until they stop again: the answer is where they stop.
      const auto deadline = std::chrono::steady_clock::now() + config_.motion_timeout;
      for (;;) {
        const robotiq::GripperStatus status = gripper_.status();
        if (status.fault != robotiq::FaultCode::none) throw robotiq::GripperFault(status.fault, status.controller_fault);
        if (status.state.object != robotiq::ObjectStatus::moving) {
          return status.state.object == robotiq::ObjectStatus::contact_while_closing ||
                 status.state.object == robotiq::ObjectStatus::contact_while_opening;
        }
        if (std::chrono::steady_clock::now() >= deadline) {
          throw robotiq::WaitTimeout("the fingers to stop", config_.motion_timeout, status);
        }
        std::this_thread::sleep_for(kSettlePoll);
      }
    });
  }

 private:
  static GripOutcome outcome(const robotiq::MotionOutcome& o) { return {o.object_detected(), o.opening_m}; }

  GripperConfig config_;
  robotiq::RobotiqGripper gripper_;
};

}  // namespace

std::unique_ptr<Gripper> make_robotiq_gripper(const CellConfig& config) {
  return std::make_unique<RobotiqCellGripper>(config.gripper);
}

}  // namespace pushmog::cell
