// Sending a URScript program to the controller's script port (30002 secondary, 30003
// real-time): plain TCP text, which URControl runs when it is a whole `def ... end` program.
#pragma once

#include <chrono>
#include <stdexcept>
#include <string>
#include <string_view>

namespace pushmog::drivers::ur {

// A program that breaks URControl's framing rules, or a script port that cannot be reached
// or written to.
class ScriptError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The controller software version, for the program's version-gated lines.
struct ControllerVersion {
  int major = 0;
  int minor = 0;
};

// URControl's version gates: a line starting with `$M.m` is kept (the marker blanked out) only
// on version M.m or later; `$E.e|C.c` gives the e-Series (major 5 and up) and the CB3 minimum.
// Other lines are unchanged.
std::string expand_version_gates(std::string_view program, ControllerVersion version);

// Throws ScriptError unless the program follows URControl's framing: `def` or `sec` in column 1
// on the first line, every other line indented but a final `end` in column 1, ASCII, lines
// ending in '\n'.
void check_program_framing(std::string_view program);

struct ScriptPort {
  std::string host;
  int port = 30003;
  std::chrono::milliseconds timeout{2000};  // connecting and writing, each
};

// Connects, sends the program, reads what the controller sends back for a moment (URControl
// may discard a program whose sender closes before reading), and closes. Throws ScriptError.
void send_program(const ScriptPort& port, std::string_view program);

// The project's control program (drivers/ur/scripts/pushmog_control.script), compiled in.
std::string_view control_program();

}  // namespace pushmog::drivers::ur
