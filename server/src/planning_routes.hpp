// The planning routes as functions from a request body to an answer body, independent of HTTP:
// they throw the api's request errors, the planner's errors and DeadlineExceeded, which the
// server maps to problem answers.
#pragma once

#include <chrono>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "deadline.hpp"
#include "pushmog/api/limits.hpp"
#include "pushmog/api/scene_request.hpp"

namespace pushmog::server {

using Received = std::chrono::steady_clock::time_point;

std::string answer_plan(std::string_view body, const api::Limits& limits, Received received);
std::string answer_clusters(std::string_view body, const api::Limits& limits, Received received);
std::string answer_pushes(std::string_view body, const api::Limits& limits, Received received);
std::string answer_grasps(std::string_view body, const api::Limits& limits, Received received);

// The plan answer of a scene already read, planned under `deadline` (checked before and after):
// what answer_plan writes, and what an image request's plan is made of.
nlohmann::ordered_json plan_answer(const api::SceneRequest& request, const Deadline& deadline);

// A JSON route's body read under the limits: throws the api's MalformedJson and NestingTooDeep,
// and BodyNotAnObject for JSON that is not an object.
nlohmann::json parse_object(std::string_view body, const api::Limits& limits);

// An answer as the body's text: bytes that are not UTF-8 (from a client's ids) are replaced.
std::string answer_text(const nlohmann::ordered_json& answer);

}  // namespace pushmog::server
