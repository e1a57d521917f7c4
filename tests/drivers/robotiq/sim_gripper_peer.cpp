// Runs a simulated gripper for an outside Modbus peer (the pymodbus test): prints
// "pty <path>" and "tcp <port>" on stdout, then takes commands on stdin, one a line:
//   fault <code>   inject a gFLT code (decimal or 0x..)
//   clear          clear the injected fault
//   object <m>     an object of that width between the fingers
// and exits 0 at end of input. Options: --activation-ms N.
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "pushmog/sim/robotiq/simulated_gripper.hpp"

namespace rq = pushmog::drivers::robotiq;
namespace sim = pushmog::sim::robotiq;

namespace {

sim::SimulatedGripperOptions parse_options(int argc, char** argv) {
  sim::SimulatedGripperOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--activation-ms" && i + 1 < argc) {
      options.model.activation_time = std::chrono::milliseconds(std::stoi(argv[++i]));
    } else {
      throw std::invalid_argument("unknown argument: " + arg);
    }
  }
  return options;
}

void run_command(sim::SimulatedGripper& gripper, const std::string& line) {
  std::istringstream words(line);
  std::string verb;
  words >> verb;
  if (verb == "fault") {
    std::string code;
    words >> code;
    gripper.inject_fault(static_cast<rq::FaultCode>(std::stoi(code, nullptr, 0)));
  } else if (verb == "clear") {
    gripper.clear_fault();
  } else if (verb == "object") {
    double width = 0.0;
    words >> width;
    gripper.set_backend(std::make_shared<sim::FixedObjectBackend>(width));
  } else if (!verb.empty()) {
    throw std::invalid_argument("unknown command: " + line);
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    sim::SimulatedGripper gripper(parse_options(argc, argv));
    std::cout << "pty " << gripper.pty_path() << "\ntcp " << gripper.tcp_port() << std::endl;
    for (std::string line; std::getline(std::cin, line);) {
      run_command(gripper, line);
      std::cout << "ok" << std::endl;
    }
    gripper.stop();
    gripper.check_transports();
    return EXIT_SUCCESS;
  } catch (const std::exception& e) {
    std::cerr << "sim_gripper_peer: " << e.what() << "\n";
    return EXIT_FAILURE;
  }
}
