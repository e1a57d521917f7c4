// How the simulated controller's RTDE fields map onto ControllerState: a reader for every
// output field of the catalogue (fields the simulation does not model read as nominal
// constants, so that a client asking for them, as ur_rtde's receive interface does, never
// gets NOT_FOUND), a writer for every input field, and what the controller does with the
// standard inputs once a package is applied.
#pragma once

#include <functional>
#include <optional>
#include <string_view>

#include "pushmog/drivers/ur/rtde_types.hpp"
#include "pushmog/sim/ur/controller_state.hpp"

namespace pushmog::sim::ur {

using OutputReader = std::function<drivers::ur::RtdeValue(const ControllerSnapshot&)>;
using InputWriter = std::function<void(ControllerSnapshot&, const drivers::ur::RtdeValue&)>;

// Nothing for a name outside the output catalogue (the controller answers NOT_FOUND).
const OutputReader* rtde_output_reader(std::string_view name);
const InputWriter* rtde_input_writer(std::string_view name);

// The speed slider, digital and analog outputs as their masks say, after every input package.
void apply_standard_inputs(ControllerSnapshot& state);

}  // namespace pushmog::sim::ur
