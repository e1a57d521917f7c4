// The planning routes as functions from a request body to an answer body, independent of HTTP:
// they throw the api's request errors, the planner's errors and DeadlineExceeded, which the
// server maps to problem answers.
#pragma once

#include <chrono>
#include <string>
#include <string_view>

#include "pushmog/api/limits.hpp"

namespace pushmog::server {

using Received = std::chrono::steady_clock::time_point;

std::string answer_plan(std::string_view body, const api::Limits& limits, Received received);
std::string answer_clusters(std::string_view body, const api::Limits& limits, Received received);
std::string answer_pushes(std::string_view body, const api::Limits& limits, Received received);
std::string answer_grasps(std::string_view body, const api::Limits& limits, Received received);

}  // namespace pushmog::server
