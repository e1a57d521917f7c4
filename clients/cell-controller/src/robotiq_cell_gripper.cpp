#include "pushmog/cell/hardware.hpp"
#include "pushmog/drivers/robotiq/faults.hpp"
#include "pushmog/drivers/robotiq/gripper.hpp"

namespace pushmog::cell {

namespace {

namespace robotiq = drivers::robotiq;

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
    return typed("object detection", [&] { return gripper_.object_detected(); });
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
