#include "pushmog/sim/robotiq/simulated_gripper.hpp"

#include <utility>

#include "link_control.hpp"
#include "pty_transport.hpp"
#include "tcp_transport.hpp"

namespace pushmog::sim::robotiq {

namespace {

SimClock clock_or_steady(SimClock clock) {
  if (clock) return clock;
  return [] { return std::chrono::steady_clock::now(); };
}

}  // namespace

SimulatedGripper::SimulatedGripper(SimulatedGripperOptions options)
    : clock_(clock_or_steady(std::move(options.clock))),
      model_(std::move(options.model), std::move(options.backend)),
      control_(std::make_unique<LinkControl>()) {
  try {
    if (options.serve_rtu) {
      pty_ = std::make_unique<PtyTransport>(model_, clock_, *control_, options.slave_id);
      pty_path_ = pty_->path();
    }
    if (options.serve_tcp) {
      tcp_ = std::make_unique<TcpTransport>(model_, clock_, *control_, options.slave_id, options.tcp_port);
      tcp_port_ = tcp_->port();
    }
  } catch (...) {
    // The RTU thread may already run; it must be stopped before the exception leaves.
    stop();
    throw;
  }
}

SimulatedGripper::~SimulatedGripper() { stop(); }

void SimulatedGripper::stop() {
  control_->request_stop();
  pty_.reset();
  tcp_.reset();
}

void SimulatedGripper::check_transports() const {
  if (pty_) pty_->rethrow_failure();
  if (tcp_) tcp_->rethrow_failure();
}

void SimulatedGripper::set_backend(std::shared_ptr<GripperBackend> backend) { model_.set_backend(std::move(backend)); }
void SimulatedGripper::inject_fault(FaultCode code) { model_.inject_fault(code, clock_()); }
void SimulatedGripper::clear_fault() { model_.clear_fault(clock_()); }
void SimulatedGripper::set_temperature(double celsius) { model_.set_temperature(celsius, clock_()); }
void SimulatedGripper::set_responding(bool responding) { control_->set_responding(responding); }
void SimulatedGripper::set_response_delay(std::chrono::milliseconds delay) { control_->set_response_delay(delay); }
GripperStatus SimulatedGripper::status() { return model_.status(clock_()); }
double SimulatedGripper::opening_m() { return model_.opening_m(clock_()); }

}  // namespace pushmog::sim::robotiq
