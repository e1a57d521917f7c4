// The bench's table on stdout: one row per policy, beside the paper's Table I.
#pragma once

#include <ostream>
#include <utility>
#include <vector>

#include "pushmog/bench/metrics.hpp"
#include "pushmog/planner/params.hpp"

namespace pushmog::bench {

void write_table(std::ostream& out, const std::vector<std::pair<planner::Policy, PolicySummary>>& rows,
                 const CycleTimeModel& model);

}  // namespace pushmog::bench
